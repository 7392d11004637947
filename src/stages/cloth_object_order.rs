//! `wgsl/cloth_object_order.wgsl`: the cloth–object lists into canonical order on the GPU (a
//! counting sort by the cloth index over the cloth's buckets into the scratch lists, then each
//! record ranked within its segment and written back over the narrow phase's lists; the
//! prefix sum is `canonical_order`'s scan over the same buckets).

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("cloth_object_order");

pub const PREPARE: Entry = Entry {
    shader: &SHADER,
    function: "prepare",
    workgroup_size: 1,
    bindings: &[
        b(1, ObjectParams, Uniform),
        b(2, Counters, ReadWrite),
        b(10, ObjectArgs, ReadWrite),
    ],
};

pub const COUNT: Entry = Entry {
    shader: &SHADER,
    function: "count",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, ObjectParams, Uniform),
        b(2, Counters, ReadWrite),
        b(3, ObjectVertexFace, ReadWrite),
        b(4, ObjectFaceVertex, ReadWrite),
        b(5, ObjectEdgeEdge, ReadWrite),
        b(6, Buckets, ReadWrite),
    ],
};

pub const SCATTER: Entry = Entry {
    shader: &SHADER,
    function: "scatter",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, ObjectParams, Uniform),
        b(2, Counters, ReadWrite),
        b(3, ObjectVertexFace, ReadWrite),
        b(4, ObjectFaceVertex, ReadWrite),
        b(5, ObjectEdgeEdge, ReadWrite),
        b(6, Buckets, ReadWrite),
        b(7, ObjectVertexFaceSorted, ReadWrite),
        b(8, ObjectFaceVertexSorted, ReadWrite),
        b(9, ObjectEdgeEdgeSorted, ReadWrite),
    ],
};

pub const RANK: Entry = Entry {
    shader: &SHADER,
    function: "rank",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(3, ObjectVertexFace, ReadWrite),
        b(4, ObjectFaceVertex, ReadWrite),
        b(5, ObjectEdgeEdge, ReadWrite),
        b(6, Buckets, ReadWrite),
        b(7, ObjectVertexFaceSorted, ReadWrite),
        b(8, ObjectFaceVertexSorted, ReadWrite),
        b(9, ObjectEdgeEdgeSorted, ReadWrite),
    ],
};

pub const CHECK_ORDER: Entry = Entry {
    shader: &SHADER,
    function: "check_order",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, ObjectParams, Uniform),
        b(2, Counters, ReadWrite),
        b(3, ObjectVertexFace, ReadWrite),
        b(4, ObjectFaceVertex, ReadWrite),
        b(5, ObjectEdgeEdge, ReadWrite),
    ],
};
