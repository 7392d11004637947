//! Cloth-object contacts for the response: the buffers the three
//! `respond_o*` passes read, and the CPU mirror of those passes. Obstacles do not move in the
//! response; only cloth vertices take corrections.

use glam::Vec3;

use crate::cpu::{add_correction, ee_direction, face_normal, mix, vf_direction, xyz, OBJECT_UNIT};
use crate::params::StepParams;

/// The GPU records (the core's twins of respond.wgsl's `Obstacle*`) and counter slots.
pub use selvedge::low_level::types::{
    GpuObstacleEdgeEdge, GpuObstacleFaceVertex, GpuObstacleVertexFace, C_OEE, C_OFV, C_OVF,
};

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
    pub vertex_face: Vec<GpuObstacleVertexFace>,
    pub face_vertex: Vec<GpuObstacleFaceVertex>,
    pub edge_edge: Vec<GpuObstacleEdgeEdge>,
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
        let q = a * r.bary[0] + b * r.bary[1] + c * r.bary[2];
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
        let [b0, b1, b2] = r.bary;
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
        let ([a0i, a1i], [b0i, b1i]) = (r.a, r.b);
        let (a0, a1) = (pos[a0i as usize], pos[a1i as usize]);
        let pb = mix(o(b0i), o(b1i), r.t);
        let s = r.s;
        let d = mix(xyz(a0), xyz(a1), s) - pb;
        let dp = mix(xyz(prev[a0i as usize]), xyz(prev[a1i as usize]), s) - pb;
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
            a0i,
            a0[3],
            n * (lam * (1.0 - s) * a0[3]),
            OBJECT_UNIT,
        );
        add_correction(p, accum, a1i, a1[3], n * (lam * s * a1[3]), OBJECT_UNIT);
    }
}
