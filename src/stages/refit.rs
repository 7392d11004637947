//! `wgsl/refit.wgsl`: node boxes bottom-up, up to nine levels per dispatch.

use super::{b, Access::*, Binding, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("refit");

// Both entry points bind the same buffers (the static one leaves the end positions unread).
const BINDINGS: &[Binding] = &[
    b(0, Params, Uniform),
    b(1, PassTable, UniformDynamic),
    b(2, Positions, Read),
    b(3, Triangles, Read),
    b(4, LeafTri, Read),
    b(5, NodeRange, Read),
    b(6, Nodes, ReadWrite),
    b(7, Counters, ReadWrite),
    b(8, EndPositions, Read),
];

/// Static boxes (the step's start positions only).
pub const CHUNK: Entry = Entry {
    shader: &SHADER,
    function: "chunk",
    workgroup_size: WG_WIDE,
    bindings: BINDINGS,
};

/// Swept boxes: each leaf over its triangle at the step's start and end (CCD).
pub const CHUNK_SWEPT: Entry = Entry {
    shader: &SHADER,
    function: "chunk_swept",
    workgroup_size: WG_WIDE,
    bindings: BINDINGS,
};
