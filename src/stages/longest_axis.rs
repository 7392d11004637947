//! `wgsl/longest_axis.wgsl`: split axis per internal node of a level.

use super::{b, Access::*, Entry, Res::*, StageDesc};
use crate::sizes::WG_WIDE;

pub const DESC: StageDesc = StageDesc {
    name: "longest_axis",
    entries: &[Entry {
        name: "main",
        function: "main",
        workgroup_size: WG_WIDE,
        bindings: &[
            b(0, Params, Uniform),
            b(1, PassTable, UniformDynamic),
            b(2, NodeBounds, Read),
            b(3, NodeAxis, ReadWrite),
        ],
    }],
};
