//! `wgsl/cloth_object.wgsl`: per obstacle, the two-tree traversal, its pair range, and the
//! narrow phase of cloth–object contacts.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::{WG_OBJECT, WG_TRAVERSE};

pub const SHADER: Shader = stage_shader!("cloth_object");

pub const TRAVERSE: Entry = Entry {
    shader: &SHADER,
    function: "traverse",
    workgroup_size: WG_TRAVERSE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, ObjectParams, Uniform),
        b(2, Nodes, Read),
        b(3, ObstacleNodes, Read),
        b(4, Triangles, Read),
        b(5, ObstacleTriangles, Read),
        b(6, Owned, Read),
        b(7, ObstacleOwned, Read),
        b(8, ObjectPairs, ReadWrite),
        b(9, Counters, ReadWrite),
    ],
};

pub const PREPARE: Entry = Entry {
    shader: &SHADER,
    function: "prepare",
    workgroup_size: 1,
    bindings: &[
        b(1, ObjectParams, Uniform),
        b(9, Counters, ReadWrite),
        b(10, ObjectArgs, ReadWrite),
        b(11, ObjectRanges, ReadWrite),
    ],
};

pub const NARROW_PHASE: Entry = Entry {
    shader: &SHADER,
    function: "narrow_phase",
    workgroup_size: WG_OBJECT,
    bindings: &[
        b(0, Params, Uniform),
        b(1, ObjectParams, Uniform),
        b(9, Counters, ReadWrite),
        b(12, Positions, Read),
        b(13, ObstaclePositions, Read),
        b(14, ObjectPairs, Read),
        b(15, ObjectRanges, Read),
        b(16, ObjectVertexFace, ReadWrite),
        b(17, ObjectFaceVertex, ReadWrite),
        b(18, ObjectEdgeEdge, ReadWrite),
    ],
};
