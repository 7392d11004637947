//! `wgsl/centroid_aabb.wgsl`: centroids + level-0 layout; per-node centroid bounds.

use super::{b, Access::*, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("centroid_aabb");

pub const CENTROIDS: Entry = Entry {
    shader: &SHADER,
    function: "centroids_main",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(2, Positions, Read),
        b(3, Triangles, Read),
        b(4, Centroids, ReadWrite),
        b(5, Keys, ReadWrite),
        b(6, NodeRange, ReadWrite),
        b(7, LeafTri, ReadWrite),
    ],
};

pub const BOUNDS: Entry = Entry {
    shader: &SHADER,
    function: "bounds",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(4, Centroids, ReadWrite),
        b(5, Keys, ReadWrite),
        b(8, NodeBounds, ReadWrite),
    ],
};
