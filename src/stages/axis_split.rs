//! `wgsl/axis_split.wgsl`: the levels above `subtree` from one sort per axis (`radix_sort`):
//! per level the split flags with a block scan, then a stable partition of
//! every node's segment in all three arrays.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("axis_split");

pub const FLAGS: Entry = Entry {
    shader: &SHADER,
    function: "flags",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(2, Centroids, Read),
        b(3, AxisKeys, Read),
        b(4, SplitScan, ReadWrite),
        b(5, SplitSums, ReadWrite),
        b(6, NodeBounds, ReadWrite),
        b(7, NodeAxis, ReadWrite),
        b(8, NodeRange, ReadWrite),
        b(9, LeafTri, ReadWrite),
    ],
};

pub const SCATTER: Entry = Entry {
    shader: &SHADER,
    function: "scatter",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(3, AxisKeys, Read),
        b(4, SplitScan, ReadWrite),
        b(5, SplitSums, ReadWrite),
        b(10, NextAxisKeys, ReadWrite),
    ],
};
