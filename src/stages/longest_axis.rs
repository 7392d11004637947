//! `wgsl/longest_axis.wgsl`: split axis per internal node of a level.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("longest_axis");

pub const MAIN: Entry = Entry {
    shader: &SHADER,
    function: "main",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(2, NodeBounds, Read),
        b(3, NodeAxis, ReadWrite),
    ],
};
