//! CPU mirror of `wgsl/cloth_object_ccd.wgsl` (keep the two in sync): per obstacle pair, the
//! owned features of each side against the other's over the step, with the self `ccd` stage's
//! `impact`.

use glam::Vec3;

use super::ccd::{impact, Quad};
use super::cloth_object::{narrow_phase, traverse, CpuObstacle};
use super::narrow_phase::f32x::{point_triangle, segment_segment};
use super::{check_frame, refit_swept};
use crate::contacts::ClothObjectContacts;
use crate::error::Result;
use crate::topology::Topology;
use crate::types::{
    GpuObstacleEdgeEdgeCcd, GpuObstacleFaceVertexCcd, GpuObstacleVertexFaceCcd, ObjectPair,
};

/// The three continuous cloth–object lists of one obstacle, as the stage writes them.
pub type Raw = (
    Vec<GpuObstacleVertexFaceCcd>,
    Vec<GpuObstacleFaceVertexCcd>,
    Vec<GpuObstacleEdgeEdgeCcd>,
);

/// A mesh at the start and the end of the step.
pub type Motion<'a> = (&'a [[f32; 3]], &'a [[f32; 3]]);

/// An obstacle's tree with its positions at the start and the end of the step.
pub type MovingObstacle<'a> = (&'a CpuObstacle, &'a [[f32; 3]], &'a [[f32; 3]]);

fn lerp(s: &Quad, e: &Quad, t: f32) -> Quad {
    std::array::from_fn(|i| s[i] + (e[i] - s[i]) * t)
}

/// `vertex_face_at`: a moving vertex against a moving face, the earliest t and the face's
/// weights at t.
fn vertex_face_at(qs: &Quad, qe: &Quad, h: f32) -> Option<(f32, [f32; 3])> {
    let t = impact(qs, qe, true, h)?;
    let m = lerp(qs, qe, t);
    Some((t, point_triangle(m[0], m[1], m[2], m[3]).1))
}

/// The three entries over one obstacle's pairs (each list in pair order).
pub fn ccd(cloth: Motion<'_>, obstacle: Motion<'_>, id: u32, pairs: &[ObjectPair], h: f32) -> Raw {
    let at = |p: &[[f32; 3]], i: u32| Vec3::from_array(p[i as usize]);
    let mut out: Raw = Default::default();
    for pr in pairs {
        let (ct, ot) = (pr.tris[0], pr.tris[1]);
        let (mc, mo) = (pr.tris[2] & 0xff, pr.tris[2] >> 8);
        let ic = [pr.cloth[0], pr.cloth[1], pr.cloth[2]];
        let io = [pr.obstacle[0], pr.obstacle[1], pr.obstacle[2]];
        let (sc, ec) = (ic.map(|i| at(cloth.0, i)), ic.map(|i| at(cloth.1, i)));
        let (so, eo) = (io.map(|i| at(obstacle.0, i)), io.map(|i| at(obstacle.1, i)));
        for s in 0..3 {
            if mc & (1 << s) == 0 {
                continue;
            }
            let qs = [sc[s], so[0], so[1], so[2]];
            let qe = [ec[s], eo[0], eo[1], eo[2]];
            if let Some((t, bary)) = vertex_face_at(&qs, &qe, h) {
                out.0.push(GpuObstacleVertexFaceCcd {
                    v: ic[s],
                    obstacle: id,
                    f: ot,
                    t,
                    bary,
                    _pad: 0,
                });
            }
        }
        for s in 0..3 {
            if mo & (1 << s) == 0 {
                continue;
            }
            let qs = [so[s], sc[0], sc[1], sc[2]];
            let qe = [eo[s], ec[0], ec[1], ec[2]];
            if let Some((t, bary)) = vertex_face_at(&qs, &qe, h) {
                out.1.push(GpuObstacleFaceVertexCcd {
                    f: ct,
                    obstacle: id,
                    v: io[s],
                    t,
                    bary,
                    _pad: 0,
                });
            }
        }
        for s in 0..3 {
            if mc & (8 << s) == 0 {
                continue;
            }
            let s1 = (s + 1) % 3;
            let (a0, a1) = (ic[s], ic[s1]);
            for u in 0..3 {
                if mo & (8 << u) == 0 {
                    continue;
                }
                let u1 = (u + 1) % 3;
                let (b0, b1) = (io[u], io[u1]);
                let qs = [sc[s], sc[s1], so[u], so[u1]];
                let qe = [ec[s], ec[s1], eo[u], eo[u1]];
                if let Some(t) = impact(&qs, &qe, false, h) {
                    let m = lerp(&qs, &qe, t);
                    let (_, ps, pu) = segment_segment(m[0], m[1], m[2], m[3]);
                    out.2.push(GpuObstacleEdgeEdgeCcd {
                        a: [a0.min(a1), a0.max(a1)],
                        obstacle: id,
                        b: [b0.min(b1), b0.max(b1)],
                        t,
                        s: if a0 > a1 { 1.0 - ps } else { ps },
                        u: if b0 > b1 { 1.0 - pu } else { pu },
                    });
                }
            }
        }
    }
    out
}

impl super::CpuPipeline {
    /// The cloth–object contacts at the start of the step and the continuous impacts over it
    /// (cloth from `cloth.0` to `cloth.1`, each obstacle from its `.1` to its `.2`), obstacles
    /// in id order, sorted (duplicates kept): the GPU's `record_frame` with CCD.
    ///
    /// # Errors
    /// As [`CpuPipeline::frame`](super::CpuPipeline::frame), for both ends of the cloth and
    /// of each obstacle.
    pub fn cloth_object_ccd(
        &self,
        topo: &Topology,
        cloth: Motion<'_>,
        obstacles: &[MovingObstacle<'_>],
        h: f32,
    ) -> Result<ClothObjectContacts> {
        check_frame(topo, &[cloth.0, cloth.1], h)?;
        for (o, start, end) in obstacles {
            check_frame(&o.topology, &[start, end], h)?;
        }
        let (nodes, _) = refit_swept(
            cloth.0,
            Some(cloth.1),
            &topo.triangles,
            &self.tree,
            &self.plan,
            h,
        );
        let mut raw: super::cloth_object::Raw = Default::default();
        let mut impacts: Raw = Default::default();
        for (id, (o, start, end)) in obstacles.iter().enumerate() {
            let tri = &o.topology.triangles;
            let (onodes, _) = refit_swept(start, Some(end), tri, &o.tree, &o.plan, h);
            let pairs = traverse(&nodes, &topo.triangles, &self.owned, &onodes, tri, &o.owned);
            let id = id as u32;
            let (vf, fv, ee) = narrow_phase(cloth.0, start, id, &pairs, h * h);
            raw.0.extend(vf);
            raw.1.extend(fv);
            raw.2.extend(ee);
            let (vf, fv, ee) = ccd(cloth, (start, end), id, &pairs, h);
            impacts.0.extend(vf);
            impacts.1.extend(fv);
            impacts.2.extend(ee);
        }
        let mut c = ClothObjectContacts::from_gpu_bytes([
            bytemuck::cast_slice(&raw.0),
            bytemuck::cast_slice(&raw.1),
            bytemuck::cast_slice(&raw.2),
        ]);
        c.fill_ccd_from_gpu_bytes([
            bytemuck::cast_slice(&impacts.0),
            bytemuck::cast_slice(&impacts.1),
            bytemuck::cast_slice(&impacts.2),
        ]);
        c.sort();
        Ok(c)
    }
}
