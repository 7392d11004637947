//! `wgsl/traverse.wgsl`: per-leaf DFS emitting overlapping triangle pairs, two or four nodes
//! per iteration.

use super::{b, Access::*, Binding, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_TRAVERSE;

pub const SHADER: Shader = stage_shader!("traverse");

const BINDINGS: [Binding; 4] = [
    b(0, Params, Uniform),
    b(1, Nodes, Read),
    b(3, Pairs, ReadWrite),
    b(4, Counters, ReadWrite),
];

/// Both children of a node per iteration.
pub const MAIN: Entry = Entry {
    shader: &SHADER,
    function: "main",
    workgroup_size: WG_TRAVERSE,
    bindings: &BINDINGS,
};

/// A node's four grandchildren per iteration ([`crate::Schedule::traverse_wide_max_triangles`]).
pub const WIDE: Entry = Entry {
    shader: &SHADER,
    function: "wide",
    workgroup_size: WG_TRAVERSE,
    bindings: &BINDINGS,
};
