//! `wgsl/refit.wgsl`: leaf boxes, then one dispatch per level, deepest first.

use super::{b, Access::*, Entry, Res::*, StageDesc};
use crate::sizes::WG_WIDE;

pub const DESC: StageDesc = StageDesc {
    name: "refit",
    entries: &[
        Entry {
            name: "leaves",
            function: "leaves",
            workgroup_size: WG_WIDE,
            bindings: &[
                b(0, Params, Uniform),
                b(2, Positions, Read),
                b(3, Triangles, Read),
                b(4, LeafTri, Read),
                b(5, NodeRange, Read),
                b(6, Nodes, ReadWrite),
                b(7, Counters, ReadWrite),
            ],
        },
        Entry {
            name: "internal",
            function: "internal",
            workgroup_size: WG_WIDE,
            bindings: &[
                b(0, Params, Uniform),
                b(1, PassTable, UniformDynamic),
                b(6, Nodes, ReadWrite),
            ],
        },
    ],
};
