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

const COUNT_BINDINGS: [Binding; 6] = [
    b(0, Params, Uniform),
    b(1, Counters, ReadWrite),
    b(2, Pairs, ReadWrite),
    b(3, VertexFace, ReadWrite),
    b(4, EdgeEdge, ReadWrite),
    b(5, Buckets, ReadWrite),
];

pub const COUNT: Entry = Entry {
    shader: &SHADER,
    function: "count",
    workgroup_size: WG_WIDE,
    bindings: &COUNT_BINDINGS,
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

const SCATTER_BINDINGS: [Binding; 9] = [
    b(0, Params, Uniform),
    b(1, Counters, ReadWrite),
    b(2, Pairs, ReadWrite),
    b(3, VertexFace, ReadWrite),
    b(4, EdgeEdge, ReadWrite),
    b(5, Buckets, ReadWrite),
    b(7, PairsSorted, ReadWrite),
    b(8, VertexFaceSorted, ReadWrite),
    b(9, EdgeEdgeSorted, ReadWrite),
];

pub const SCATTER: Entry = Entry {
    shader: &SHADER,
    function: "scatter",
    workgroup_size: WG_WIDE,
    bindings: &SCATTER_BINDINGS,
};

const RANK_BINDINGS: [Binding; 9] = [
    b(0, Params, Uniform),
    b(1, Counters, ReadWrite),
    b(2, Pairs, ReadWrite),
    b(3, VertexFace, ReadWrite),
    b(4, EdgeEdge, ReadWrite),
    b(5, Buckets, ReadWrite),
    b(7, PairsSorted, ReadWrite),
    b(8, VertexFaceSorted, ReadWrite),
    b(9, EdgeEdgeSorted, ReadWrite),
];

/// Reads the scratch lists `scatter` grouped by segment, writes the outputs in order, and flags
/// the frame unordered where it could not order a segment.
pub const RANK: Entry = Entry {
    shader: &SHADER,
    function: "rank",
    workgroup_size: WG_WIDE,
    bindings: &RANK_BINDINGS,
};

// The same steps over the CCD impact lists, bound where the contact lists are (see the WGSL;
// the pair lists stay bound, as the shader names them, and are not touched: no pairs there).

/// `bindings` with the impact lists in the contact lists' places.
const fn impacts<const N: usize>(mut bindings: [Binding; N]) -> [Binding; N] {
    let mut i = 0;
    while i < N {
        bindings[i].res = match bindings[i].res {
            VertexFace => VertexFaceCcd,
            EdgeEdge => EdgeEdgeCcd,
            other => other,
        };
        i += 1;
    }
    bindings
}

pub const PREPARE_CCD: Entry = Entry {
    function: "prepare_ccd",
    ..PREPARE
};

pub const COUNT_CCD: Entry = Entry {
    function: "count_ccd",
    bindings: &impacts(COUNT_BINDINGS),
    ..COUNT
};

pub const SCATTER_CCD: Entry = Entry {
    function: "scatter_ccd",
    bindings: &impacts(SCATTER_BINDINGS),
    ..SCATTER
};

pub const RANK_CCD: Entry = Entry {
    function: "rank_ccd",
    bindings: &impacts(RANK_BINDINGS),
    ..RANK
};

/// With `Config::order_on_gpu` off, in place of the ordering: flags the frame unordered.
pub const MARK_UNORDERED: Entry = Entry {
    shader: &SHADER,
    function: "mark_unordered",
    workgroup_size: 1,
    bindings: &[b(1, Counters, ReadWrite)],
};
