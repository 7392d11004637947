//! `wgsl/canonical_order.wgsl`: the frame's records reordered on the GPU into canonical order
//! (a counting sort by the major key into scratch lists, then each record ranked within its
//! key's segment and written back in order), so the host sorts nothing.

use super::{b, Access::*, Binding, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("canonical_order");

const SCAN: &[Binding] = &[
    b(0, Params, Uniform),
    b(5, Buckets, ReadWrite),
    b(6, BlockSums, ReadWrite),
];

pub const PREPARE: Entry = Entry {
    shader: &SHADER,
    function: "prepare",
    workgroup_size: 1,
    bindings: &[
        b(0, Params, Uniform),
        b(1, Counters, ReadWrite),
        b(10, Args, ReadWrite),
    ],
};

pub const COUNT: Entry = Entry {
    shader: &SHADER,
    function: "count",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, Counters, ReadWrite),
        b(2, Pairs, ReadWrite),
        b(3, VertexFace, ReadWrite),
        b(4, EdgeEdge, ReadWrite),
        b(5, Buckets, ReadWrite),
    ],
};

pub const SCAN_BLOCKS: Entry = Entry {
    shader: &SHADER,
    function: "scan_blocks",
    workgroup_size: WG_WIDE,
    bindings: SCAN,
};

pub const SCAN_SUMS: Entry = Entry {
    shader: &SHADER,
    function: "scan_sums",
    workgroup_size: WG_WIDE,
    bindings: &[b(0, Params, Uniform), b(6, BlockSums, ReadWrite)],
};

pub const SCAN_ADD: Entry = Entry {
    shader: &SHADER,
    function: "scan_add",
    workgroup_size: WG_WIDE,
    bindings: SCAN,
};

pub const SCATTER: Entry = Entry {
    shader: &SHADER,
    function: "scatter",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, Counters, ReadWrite),
        b(2, Pairs, ReadWrite),
        b(3, VertexFace, ReadWrite),
        b(4, EdgeEdge, ReadWrite),
        b(5, Buckets, ReadWrite),
        b(7, PairsSorted, ReadWrite),
        b(8, VertexFaceSorted, ReadWrite),
        b(9, EdgeEdgeSorted, ReadWrite),
    ],
};

pub const CHECK_ORDER: Entry = Entry {
    shader: &SHADER,
    function: "check_order",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, Counters, ReadWrite),
        b(2, Pairs, ReadWrite),
        b(3, VertexFace, ReadWrite),
        b(4, EdgeEdge, ReadWrite),
    ],
};

/// Reads the scratch lists `scatter` grouped by segment, writes the outputs in order.
pub const RANK: Entry = Entry {
    shader: &SHADER,
    function: "rank",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(2, Pairs, ReadWrite),
        b(3, VertexFace, ReadWrite),
        b(4, EdgeEdge, ReadWrite),
        b(5, Buckets, ReadWrite),
        b(7, PairsSorted, ReadWrite),
        b(8, VertexFaceSorted, ReadWrite),
        b(9, EdgeEdgeSorted, ReadWrite),
    ],
};

// The same steps over the CCD impact lists, bound where the contact lists are (see the WGSL;
// the pair lists stay bound, as the shader names them, and are not touched: no pairs there).

pub const PREPARE_CCD: Entry = Entry {
    function: "prepare_ccd",
    ..PREPARE
};

pub const COUNT_CCD: Entry = Entry {
    function: "count_ccd",
    bindings: &[
        b(0, Params, Uniform),
        b(1, Counters, ReadWrite),
        b(2, Pairs, ReadWrite),
        b(3, VertexFaceCcd, ReadWrite),
        b(4, EdgeEdgeCcd, ReadWrite),
        b(5, Buckets, ReadWrite),
    ],
    ..COUNT
};

pub const SCATTER_CCD: Entry = Entry {
    function: "scatter_ccd",
    bindings: &[
        b(0, Params, Uniform),
        b(1, Counters, ReadWrite),
        b(2, Pairs, ReadWrite),
        b(3, VertexFaceCcd, ReadWrite),
        b(4, EdgeEdgeCcd, ReadWrite),
        b(5, Buckets, ReadWrite),
        b(7, PairsSorted, ReadWrite),
        b(8, VertexFaceSorted, ReadWrite),
        b(9, EdgeEdgeSorted, ReadWrite),
    ],
    ..SCATTER
};

pub const RANK_CCD: Entry = Entry {
    bindings: &[
        b(0, Params, Uniform),
        b(2, Pairs, ReadWrite),
        b(3, VertexFaceCcd, ReadWrite),
        b(4, EdgeEdgeCcd, ReadWrite),
        b(5, Buckets, ReadWrite),
        b(7, PairsSorted, ReadWrite),
        b(8, VertexFaceSorted, ReadWrite),
        b(9, EdgeEdgeSorted, ReadWrite),
    ],
    ..RANK
};

pub const CHECK_ORDER_CCD: Entry = Entry {
    function: "check_order_ccd",
    bindings: &[
        b(0, Params, Uniform),
        b(1, Counters, ReadWrite),
        b(2, Pairs, ReadWrite),
        b(3, VertexFaceCcd, ReadWrite),
        b(4, EdgeEdgeCcd, ReadWrite),
    ],
    ..CHECK_ORDER
};
