//! `wgsl/cloth_object_ccd.wgsl`: per obstacle, the continuous cloth–object tests over its pairs
//! (one entry per list, on `cloth_object`'s narrow-phase grid).

use super::{b, Access::*, Binding, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_OBJECT;

pub const SHADER: Shader = stage_shader!("cloth_object_ccd");

/// What every entry reads: both meshes at both ends of the step and the obstacle's pairs.
macro_rules! inputs {
    ($($out:expr),*) => {
        &[
            b(0, Params, Uniform),
            b(1, ObjectParams, Uniform),
            b(2, Counters, ReadWrite),
            b(3, Positions, Read),
            b(4, EndPositions, Read),
            b(5, ObstaclePositions, Read),
            b(6, ObstacleEndPositions, Read),
            b(7, ObjectPairs, Read),
            b(8, ObjectRanges, Read),
            $($out),*
        ]
    };
}

const VERTEX_FACE_BINDINGS: &[Binding] = inputs!(b(9, ObjectVertexFaceCcd, ReadWrite));
const FACE_VERTEX_BINDINGS: &[Binding] = inputs!(b(10, ObjectFaceVertexCcd, ReadWrite));
const EDGE_EDGE_BINDINGS: &[Binding] = inputs!(b(11, ObjectEdgeEdgeCcd, ReadWrite));

/// Cloth vertices against obstacle faces.
pub const VERTEX_FACE: Entry = Entry {
    shader: &SHADER,
    function: "vertex_face",
    workgroup_size: WG_OBJECT,
    bindings: VERTEX_FACE_BINDINGS,
};

/// Obstacle vertices against cloth faces.
pub const FACE_VERTEX: Entry = Entry {
    shader: &SHADER,
    function: "face_vertex",
    workgroup_size: WG_OBJECT,
    bindings: FACE_VERTEX_BINDINGS,
};

/// Cloth edges against obstacle edges.
pub const EDGE_EDGE: Entry = Entry {
    shader: &SHADER,
    function: "edge_edge",
    workgroup_size: WG_OBJECT,
    bindings: EDGE_EDGE_BINDINGS,
};
