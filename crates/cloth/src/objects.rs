//! Cloth-object contacts for the response: the GPU records of the obstacle API
//! (/work/notes/OBSTACLE_API.md; `Obstacle*` in respond.wgsl), the buffers the three
//! `respond_o*` passes read, and the CPU mirror of those passes. Obstacles do not move in the
//! response; only cloth vertices take corrections.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use crate::cpu::{add_correction, ee_direction, face_normal, mix, vf_direction, xyz, OBJECT_UNIT};
use crate::params::StepParams;

/// Cloth vertex `v` within h of face `f` of obstacle `obstacle`; `b` weights of that face.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObstacleVertexFace {
    pub v: u32,
    pub obstacle: u32,
    pub f: u32,
    pub dist: f32,
    pub b: [f32; 3],
    pub _pad: u32,
}

/// Obstacle vertex `v` within h of cloth face `f`; `b` weights of the cloth face.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObstacleFaceVertex {
    pub f: u32,
    pub obstacle: u32,
    pub v: u32,
    pub dist: f32,
    pub b: [f32; 3],
    pub _pad: u32,
}

/// Cloth edge (a0 < a1) and obstacle edge (b0 < b1); closest points a0 + s (a1 - a0),
/// b0 + t (b1 - b0).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObstacleEdgeEdge {
    pub a0: u32,
    pub a1: u32,
    pub obstacle: u32,
    pub b0: u32,
    pub b1: u32,
    pub dist: f32,
    pub s: f32,
    pub t: f32,
}
const _: () = assert!(std::mem::size_of::<ObstacleVertexFace>() == 32);
const _: () = assert!(std::mem::size_of::<ObstacleFaceVertex>() == 32);
const _: () = assert!(std::mem::size_of::<ObstacleEdgeEdge>() == 32);

/// Counter slots of the three lists in the detector's counters buffer.
pub const C_OVF: usize = 5;
pub const C_OFV: usize = 6;
pub const C_OEE: usize = 7;

/// The buffers the `respond_o*` passes read: one obstacle (its positions as f32 words at
/// `offset_words + i * stride_words`, its triangles u32 x3) and the three lists with their
/// counters (slots [`C_OVF`], [`C_OFV`], [`C_OEE`]) and capacities.
#[derive(Clone, Copy, Debug)]
pub struct ObjectLists<'a> {
    pub counters: &'a wgpu::Buffer,
    pub vertex_face: &'a wgpu::Buffer,
    pub face_vertex: &'a wgpu::Buffer,
    pub edge_edge: &'a wgpu::Buffer,
    pub capacities: [u32; 3],
    pub positions: &'a wgpu::Buffer,
    pub offset_words: u32,
    pub stride_words: u32,
    pub triangles: &'a wgpu::Buffer,
}

/// The three lists on the host, for the CPU mirror.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjectContacts {
    pub vertex_face: Vec<ObstacleVertexFace>,
    pub face_vertex: Vec<ObstacleFaceVertex>,
    pub edge_edge: Vec<ObstacleEdgeEdge>,
}

/// respond.wgsl's respond_ovf, respond_ofv and respond_oee, into `accum`.
pub fn respond_objects(
    p: &StepParams,
    pos: &[[f32; 4]],
    prev: &[[f32; 4]],
    tris: &[[u32; 3]],
    lists: &ObjectContacts,
    (obstacle, obstacle_tris): (&[[f32; 3]], &[[u32; 3]]),
    accum: &mut [i32],
) {
    let o = |i: u32| Vec3::from(obstacle[i as usize]);
    for r in &lists.vertex_face {
        let t = obstacle_tris[r.f as usize];
        let x = pos[r.v as usize];
        let (a, b, c) = (o(t[0]), o(t[1]), o(t[2]));
        let q = a * r.b[0] + b * r.b[1] + c * r.b[2];
        let n = vf_direction(
            p,
            xyz(x),
            q,
            xyz(prev[r.v as usize]),
            q,
            face_normal(a, b, c),
        );
        let cv = p.h - (xyz(x) - q).dot(n);
        if cv <= 0.0 || n.dot(n) == 0.0 {
            continue;
        }
        add_correction(p, accum, r.v, x[3], n * cv, OBJECT_UNIT);
    }
    for r in &lists.face_vertex {
        let t = tris[r.f as usize];
        let (a, b, c) = (pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
        let v = o(r.v);
        let [b0, b1, b2] = r.b;
        let q = xyz(a) * b0 + xyz(b) * b1 + xyz(c) * b2;
        let before = |i: u32| xyz(prev[i as usize]);
        let pq = before(t[0]) * b0 + before(t[1]) * b1 + before(t[2]) * b2;
        let n = vf_direction(p, v, q, v, pq, face_normal(xyz(a), xyz(b), xyz(c)));
        let cv = p.h - (v - q).dot(n);
        let wsum = b0 * b0 * a[3] + b1 * b1 * b[3] + b2 * b2 * c[3];
        if cv <= 0.0 || wsum <= 0.0 || n.dot(n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(p, accum, t[0], a[3], n * (-lam * b0 * a[3]), OBJECT_UNIT);
        add_correction(p, accum, t[1], b[3], n * (-lam * b1 * b[3]), OBJECT_UNIT);
        add_correction(p, accum, t[2], c[3], n * (-lam * b2 * c[3]), OBJECT_UNIT);
    }
    for r in &lists.edge_edge {
        let (a0, a1) = (pos[r.a0 as usize], pos[r.a1 as usize]);
        let pb = mix(o(r.b0), o(r.b1), r.t);
        let s = r.s;
        let d = mix(xyz(a0), xyz(a1), s) - pb;
        let dp = mix(xyz(prev[r.a0 as usize]), xyz(prev[r.a1 as usize]), s) - pb;
        let n = ee_direction(p, d, dp);
        let cv = p.h - d.dot(n);
        let wsum = (1.0 - s) * (1.0 - s) * a0[3] + s * s * a1[3];
        if cv <= 0.0 || wsum <= 0.0 || n.dot(n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(
            p,
            accum,
            r.a0,
            a0[3],
            n * (lam * (1.0 - s) * a0[3]),
            OBJECT_UNIT,
        );
        add_correction(p, accum, r.a1, a1[3], n * (lam * s * a1[3]), OBJECT_UNIT);
    }
}
