//! `wgsl/traverse.wgsl`: per-leaf DFS emitting overlapping triangle pairs.

use super::{b, Access::*, Entry, Res::*, StageDesc};
use crate::sizes::WG_TRAVERSE;

pub const DESC: StageDesc = StageDesc {
    name: "traverse",
    entries: &[Entry {
        name: "main",
        function: "main",
        workgroup_size: WG_TRAVERSE,
        bindings: &[
            b(0, Params, Uniform),
            b(1, Nodes, Read),
            b(2, Triangles, Read),
            b(3, Pairs, ReadWrite),
            b(4, Counters, ReadWrite),
        ],
    }],
};
