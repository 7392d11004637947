//! Rust twins of the WGSL structs in `wgsl/shared/types.wgsl` (keep in sync; `tests/shaders.rs`
//! checks the sizes against naga's layout).

use bytemuck::{Pod, Zeroable};

/// Frame-wide parameters (`Params` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Params {
    pub num_tris: u32,
    pub num_verts: u32,
    pub levels: u32,
    pub virtual_len: u32,
    pub pos_offset: u32,
    pub pos_stride: u32,
    pub ownership: u32,
    /// 1: `canonical_order` also orders the triangle pairs (the caller reads them).
    pub sort_pairs: u32,
    pub half_h: f32,
    pub h2: f32,
    pub pad_rel: f32,
    /// First end-of-step position, in f32 words (CCD; same stride as the start positions).
    pub end_offset: u32,
    pub cap_pairs: u32,
    pub cap_vf: u32,
    pub cap_ee: u32,
    /// Records each CCD list holds; 0: no continuous collision detection (no swept boxes, no
    /// `ccd` stage).
    pub cap_ccd: u32,
    /// Unique edges of the mesh (`canonical_order`'s edge-edge buckets).
    pub num_edges: u32,
    pub _pad: [u32; 3],
}
const _: () = assert!(std::mem::size_of::<Params>() == 80);

/// Per-dispatch values (`PassParams` in WGSL), one [`PASS_SLOT`]-byte slot each.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct PassParams {
    pub level: u32,
    pub seg: u32,
    pub kk: u32,
    pub j: u32,
    pub mode: u32,
    pub first_node: u32,
    pub node_count: u32,
    /// Levels a refit chunk climbs, `level` down to `level + 1 - span`; steps one
    /// `merge_global` dispatch takes.
    pub span: u32,
}
const _: () = assert!(std::mem::size_of::<PassParams>() == 32);

/// Distance between per-dispatch parameter slots: WebGPU's default
/// `minUniformBufferOffsetAlignment`.
pub const PASS_SLOT: u64 = 256;

/// A BVH node (`Node` in WGSL): inflated box, largest leaf rank below, leaf triangle or [`NONE`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Node {
    pub lo: [f32; 3],
    pub rank: u32,
    pub hi: [f32; 3],
    pub tri: u32,
}
const _: () = assert!(std::mem::size_of::<Node>() == 32);

/// A vertex–face contact as the GPU writes it (`VertexFace` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuVertexFace {
    pub v: u32,
    pub f: u32,
    pub dist: f32,
    pub bary: [f32; 3],
}
const _: () = assert!(std::mem::size_of::<GpuVertexFace>() == 24);

/// An edge–edge contact as the GPU writes it (`EdgeEdge` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuEdgeEdge {
    pub a: [u32; 2],
    pub b: [u32; 2],
    pub dist: f32,
    pub s: f32,
    pub t: f32,
    /// Id of edge `a` in [`Topology::edges`](crate::Topology::edges): `canonical_order`'s
    /// major key (ids order as the edges do).
    pub edge: u32,
}
const _: () = assert!(std::mem::size_of::<GpuEdgeEdge>() == 32);

/// A vertex–face impact as `ccd` writes it (`VertexFaceCcd` in WGSL): earliest time t and
/// the face's barycentric weights at t.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuVertexFaceCcd {
    pub v: u32,
    pub f: u32,
    pub t: f32,
    pub bary: [f32; 3],
}
const _: () = assert!(std::mem::size_of::<GpuVertexFaceCcd>() == 24);

/// An edge–edge impact as `ccd` writes it (`EdgeEdgeCcd` in WGSL): edges as in
/// [`GpuEdgeEdge`], earliest time t, closest-point parameters s (on a) and u (on b) at t.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuEdgeEdgeCcd {
    pub a: [u32; 2],
    pub b: [u32; 2],
    pub t: f32,
    pub s: f32,
    pub u: f32,
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<GpuEdgeEdgeCcd>() == 32);
/// Per-obstacle values of the cloth_object stage (`ObjectParams` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct ObjectParams {
    pub obstacle: u32,
    pub num_tris: u32,
    pub pos_offset: u32,
    pub pos_stride: u32,
    pub cap_pairs: u32,
    pub cap_vf: u32,
    pub cap_fv: u32,
    pub cap_ee: u32,
    /// First end-of-step position of the obstacle, in f32 words (stride `pos_stride`; CCD).
    pub end_offset: u32,
    /// Records each cloth–object CCD list holds; 0: no continuous cloth–object tests.
    pub cap_ccd: u32,
    /// The first of the three counter slots `cloth_object_order` orders by ([`C_OVF`] for
    /// the contacts; [`C_OVF_CCD`] for the impacts, with `cap_vf` = `cap_fv` = `cap_ee` =
    /// `cap_ccd`).
    pub order_counters: u32,
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<ObjectParams>() == 48);

/// A (cloth triangle, obstacle triangle) candidate (`ObjectPair` in WGSL): `tris` = (cloth
/// triangle, obstacle triangle, cloth mask | obstacle mask << 8, 0), then both triangles' vertices.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct ObjectPair {
    pub tris: [u32; 4],
    pub cloth: [u32; 4],
    pub obstacle: [u32; 4],
}
const _: () = assert!(std::mem::size_of::<ObjectPair>() == 48);

/// Cloth vertex `v` within h of face `f` of obstacle `obstacle` (`ObstacleVertexFace` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuObstacleVertexFace {
    pub v: u32,
    pub obstacle: u32,
    pub f: u32,
    pub dist: f32,
    pub bary: [f32; 3],
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<GpuObstacleVertexFace>() == 32);

/// Obstacle vertex `v` within h of cloth face `f` (`ObstacleFaceVertex` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuObstacleFaceVertex {
    pub f: u32,
    pub obstacle: u32,
    pub v: u32,
    pub dist: f32,
    pub bary: [f32; 3],
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<GpuObstacleFaceVertex>() == 32);

/// Cloth edge `a` and obstacle edge `b`, each (low, high) (`ObstacleEdgeEdge` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuObstacleEdgeEdge {
    pub a: [u32; 2],
    pub obstacle: u32,
    pub b: [u32; 2],
    pub dist: f32,
    pub s: f32,
    pub t: f32,
}
const _: () = assert!(std::mem::size_of::<GpuObstacleEdgeEdge>() == 32);

/// Cloth vertex `v` reaching face `f` of obstacle `obstacle` at time `t` of the step
/// (`ObstacleVertexFaceCcd` in WGSL; weights of that face's vertices at t).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuObstacleVertexFaceCcd {
    pub v: u32,
    pub obstacle: u32,
    pub f: u32,
    pub t: f32,
    pub bary: [f32; 3],
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<GpuObstacleVertexFaceCcd>() == 32);

/// Obstacle vertex `v` reaching cloth face `f` at time `t` (`ObstacleFaceVertexCcd` in WGSL;
/// weights of the cloth face's vertices at t).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuObstacleFaceVertexCcd {
    pub f: u32,
    pub obstacle: u32,
    pub v: u32,
    pub t: f32,
    pub bary: [f32; 3],
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<GpuObstacleFaceVertexCcd>() == 32);

/// Cloth edge `a` and obstacle edge `b` (each (low, high)) at time `t`, closest points at
/// parameters `s` and `u` (`ObstacleEdgeEdgeCcd` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuObstacleEdgeEdgeCcd {
    pub a: [u32; 2],
    pub obstacle: u32,
    pub b: [u32; 2],
    pub t: f32,
    pub s: f32,
    pub u: f32,
}
const _: () = assert!(std::mem::size_of::<GpuObstacleEdgeEdgeCcd>() == 32);

/// "No triangle" / sort sentinel.
pub const NONE: u32 = u32::MAX;
/// Bit of a pair's second index: the two triangles share a vertex (set by the narrow phase,
/// which reads both triangles; `traverse` writes the pair without it).
pub const ADJACENT_BIT: u32 = 0x8000_0000;
/// Counter slots (`C_*` in WGSL).
pub const C_PAIRS: usize = 0;
pub const C_VF: usize = 1;
pub const C_EE: usize = 2;
pub const C_FLAGS: usize = 3;
pub const C_VISITS: usize = 4;
/// Cloth–object contacts: cloth vertex–obstacle face, cloth face–obstacle vertex, edge–edge.
pub const C_OVF: usize = 5;
pub const C_OFV: usize = 6;
pub const C_OEE: usize = 7;
/// Continuous impacts (the `ccd` stage): vertex–face, edge–edge.
pub const C_VF_CCD: usize = 8;
pub const C_EE_CCD: usize = 9;
/// (cloth triangle, obstacle triangle) candidates of every obstacle.
pub const C_OPAIRS: usize = 10;
/// Continuous cloth–object impacts (`cloth_object_ccd`): vertex–face, face–vertex, edge–edge.
pub const C_OVF_CCD: usize = 11;
pub const C_OFV_CCD: usize = 12;
pub const C_OEE_CCD: usize = 13;
/// Slots 14 and 15 are free (keeps the counters 16-byte sized).
pub const NUM_COUNTERS: usize = 16;
/// Bits of the flags counter.
pub const FLAG_NONFINITE: u32 = 1;
/// A record counter passed 2^32 - 1 (its count is wrong).
pub const FLAG_WRAPPED: u32 = 2;
/// The visit counter passed 2^32 - 1.
pub const FLAG_VISITS_WRAPPED: u32 = 4;
/// `canonical_order` left a list out of order (an adapter ended its loops early): the host
/// sorts what it read.
pub const FLAG_UNORDERED: u32 = 8;
/// A traversal ended before its stack emptied: the adapter cut the loop short (lavapipe stops
/// an invocation's loops after 65,535 iterations in all). The frame's pairs are incomplete.
pub const FLAG_LOOP_CUT: u32 = 16;

/// Box pad relative to |coordinate| + h/2: 16 f32 ulps, so rounding in the box and in the
/// narrow phase's distances never drops a pair the exact test would keep.
pub const PAD_REL: f32 = 1.0 / (1 << 19) as f32;

/// CCD margin relative to |coordinate| + h (`CCD_REL` in WGSL): 64 f32 ulps, which covers the
/// rounding of the interpolated positions and of the projections (README, "CCD").
pub const CCD_REL: f32 = 1.0 / (1 << 18) as f32;

/// f32 -> u32 preserving order (`ordered_bits` in WGSL).
pub fn ordered_bits(x: f32) -> u32 {
    let b = x.to_bits();
    if b & 0x8000_0000 != 0 {
        !b
    } else {
        b | 0x8000_0000
    }
}

/// Inverse of [`ordered_bits`].
pub fn from_ordered_bits(u: u32) -> f32 {
    f32::from_bits(if u & 0x8000_0000 != 0 {
        u & 0x7fff_ffff
    } else {
        !u
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordered_bits_preserve_order() {
        let xs = [-f32::MAX, -1.5, -1e-30, -0.0, 0.0, 1e-30, 1.0, f32::MAX];
        for w in xs.windows(2) {
            assert!(ordered_bits(w[0]) < ordered_bits(w[1]), "{w:?}");
        }
        for x in xs {
            assert_eq!(from_ordered_bits(ordered_bits(x)).to_bits(), x.to_bits());
        }
    }
}
