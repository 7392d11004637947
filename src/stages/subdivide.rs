//! `wgsl/subdivide.wgsl`: Eq. 1 split of a level into the next level's layout.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("subdivide");

pub const MAIN: Entry = Entry {
    shader: &SHADER,
    function: "main",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(2, Keys, Read),
        b(3, NextKeys, ReadWrite),
        b(4, NodeRange, ReadWrite),
        b(5, LeafTri, ReadWrite),
    ],
};
