//! `wgsl/ccd.wgsl`: continuous VF/EE tests per pair, on narrow_phase's indirect grid.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_NARROW;

pub const SHADER: Shader = stage_shader!("ccd");

pub const MAIN: Entry = Entry {
    shader: &SHADER,
    function: "main",
    workgroup_size: WG_NARROW,
    bindings: &[
        b(0, Params, Uniform),
        b(1, Positions, Read),
        b(2, EndPositions, Read),
        b(3, Triangles, Read),
        b(4, Owned, Read),
        b(5, Pairs, Read),
        b(6, Counters, ReadWrite),
        b(7, VertexFaceCcd, ReadWrite),
        b(8, EdgeEdgeCcd, ReadWrite),
    ],
};
