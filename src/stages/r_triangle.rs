//! `wgsl/r_triangle.wgsl`: min-index ownership of vertices and edges.

use super::{b, Access::*, Binding, Entry, Res::*, StageDesc};
use crate::sizes::WG_WIDE;

const BINDINGS: &[Binding] = &[
    b(0, Params, Uniform),
    b(1, Triangles, Read),
    b(2, TriEdges, Read),
    b(3, VertexOwner, ReadWrite),
    b(4, EdgeOwner, ReadWrite),
    b(5, Owned, ReadWrite),
];

pub const DESC: StageDesc = StageDesc {
    name: "r_triangle",
    entries: &[
        Entry {
            name: "claim",
            function: "claim",
            workgroup_size: WG_WIDE,
            bindings: BINDINGS.split_at(5).0,
        },
        Entry {
            name: "mark",
            function: "mark",
            workgroup_size: WG_WIDE,
            bindings: BINDINGS,
        },
    ],
};
