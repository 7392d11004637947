//! `wgsl/traverse.wgsl`: per-leaf DFS emitting overlapping triangle pairs.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_TRAVERSE;

pub const SHADER: Shader = stage_shader!("traverse");

pub const MAIN: Entry = Entry {
    shader: &SHADER,
    function: "main",
    workgroup_size: WG_TRAVERSE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, Nodes, Read),
        b(2, Triangles, Read),
        b(3, Pairs, ReadWrite),
        b(4, Counters, ReadWrite),
    ],
};
