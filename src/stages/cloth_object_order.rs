//! `wgsl/cloth_object_order.wgsl`: the cloth–object lists into canonical order on the GPU (a
//! counting sort by the cloth index over the cloth's buckets, then a heap sort per segment;
//! the prefix sum is `canonical_order`'s scan over the same buckets).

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
        b(3, ObjectVertexFace, Read),
        b(4, ObjectFaceVertex, Read),
        b(5, ObjectEdgeEdge, Read),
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
        b(3, ObjectVertexFace, Read),
        b(4, ObjectFaceVertex, Read),
        b(5, ObjectEdgeEdge, Read),
        b(6, Buckets, ReadWrite),
        b(7, ObjectVertexFaceSorted, ReadWrite),
        b(8, ObjectFaceVertexSorted, ReadWrite),
        b(9, ObjectEdgeEdgeSorted, ReadWrite),
    ],
};

pub const SORT_SEGMENTS: Entry = Entry {
    shader: &SHADER,
    function: "sort_segments",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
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
        b(7, ObjectVertexFaceSorted, ReadWrite),
        b(8, ObjectFaceVertexSorted, ReadWrite),
        b(9, ObjectEdgeEdgeSorted, ReadWrite),
    ],
};
