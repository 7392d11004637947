//! `wgsl/narrow_phase.wgsl`: indirect-args preparation, then VF/EE tests per pair.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_NARROW;

pub const SHADER: Shader = stage_shader!("narrow_phase");

pub const PREPARE: Entry = Entry {
    shader: &SHADER,
    function: "prepare",
    workgroup_size: 1,
    bindings: &[
        b(0, Params, Uniform),
        b(5, Counters, ReadWrite),
        b(8, Args, ReadWrite),
    ],
};

pub const MAIN: Entry = Entry {
    shader: &SHADER,
    function: "main",
    workgroup_size: WG_NARROW,
    bindings: &[
        b(0, Params, Uniform),
        b(1, Positions, Read),
        b(2, Triangles, Read),
        b(3, Owned, Read),
        b(4, Pairs, ReadWrite),
        b(5, Counters, ReadWrite),
        b(6, VertexFace, ReadWrite),
        b(7, EdgeEdge, ReadWrite),
        b(9, TriEdges, Read),
    ],
};
