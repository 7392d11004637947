//! `wgsl/r_triangle.wgsl`: min-index ownership of vertices and edges.

use super::{b, Access::*, Binding, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

const BINDINGS: &[Binding] = &[
    b(0, Params, Uniform),
    b(1, Triangles, Read),
    b(2, TriEdges, Read),
    b(3, VertexOwner, ReadWrite),
    b(4, EdgeOwner, ReadWrite),
    b(5, Owned, ReadWrite),
];

pub const SHADER: Shader = stage_shader!("r_triangle");

pub const CLAIM: Entry = Entry {
    shader: &SHADER,
    function: "claim",
    workgroup_size: WG_WIDE,
    bindings: BINDINGS.split_at(5).0,
};

pub const MARK: Entry = Entry {
    shader: &SHADER,
    function: "mark",
    workgroup_size: WG_WIDE,
    bindings: BINDINGS,
};
