//! `wgsl/subtree.wgsl`: the levels whose nodes own at most
//! [`SUBTREE_SLOTS`](crate::sizes::SUBTREE_SLOTS) slots, one workgroup per block, in a single
//! dispatch: [`MAIN`] after the per-level sort (a sort per level in workgroup memory),
//! [`FROM_AXES`] after `axis_split` (its three sorted arrays partitioned per level, no sort).

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("subtree");

pub const MAIN: Entry = Entry {
    shader: &SHADER,
    function: "main",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(2, Centroids, Read),
        b(3, Keys, Read),
        b(4, NodeBounds, ReadWrite),
        b(5, NodeAxis, ReadWrite),
        b(6, NodeRange, ReadWrite),
        b(7, LeafTri, ReadWrite),
    ],
};

pub const FROM_AXES: Entry = Entry {
    shader: &SHADER,
    function: "from_axes",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(2, Centroids, Read),
        b(4, NodeBounds, ReadWrite),
        b(5, NodeAxis, ReadWrite),
        b(6, NodeRange, ReadWrite),
        b(7, LeafTri, ReadWrite),
        b(8, AxisKeys, Read),
    ],
};
