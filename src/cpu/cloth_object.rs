//! CPU mirror of `wgsl/cloth_object.wgsl` (keep the two in sync): per obstacle, the two-tree
//! traversal (one task per cloth leaf, no rank skip) and the narrow phase over its pairs, with
//! the self narrow phase's f32 distance functions.

use rayon::prelude::*;

use super::narrow_phase::f32x::{point_triangle, segment_segment};
use super::{build, check_frame, r_triangle, refit, Tree};
use crate::contacts::ClothObjectContacts;
use crate::error::Result;
use crate::sizes::{Plan, Schedule, TreeShape};
use crate::topology::Topology;
use crate::types::{
    GpuObstacleEdgeEdge, GpuObstacleFaceVertex, GpuObstacleVertexFace, Node, ObjectPair,
};

fn overlaps(a: &Node, b: &Node) -> bool {
    (0..3).all(|i| a.lo[i] <= b.hi[i] && b.lo[i] <= a.hi[i])
}

/// `traverse`: every (cloth triangle, obstacle triangle) pair whose leaf boxes overlap, in
/// cloth leaf order, with both ownership masks and both triangles' vertices.
pub fn traverse(
    nodes: &[Node],
    triangles: &[[u32; 3]],
    owned: &[u32],
    obstacle_nodes: &[Node],
    obstacle_triangles: &[[u32; 3]],
    obstacle_owned: &[u32],
) -> Vec<ObjectPair> {
    let (k, ko) = (triangles.len(), obstacle_triangles.len());
    if k == 0 || ko == 0 {
        return Vec::new();
    }
    (0..k)
        .into_par_iter()
        .flat_map_iter(|i| {
            let me = &nodes[k - 1 + i];
            let ct = me.tri as usize;
            let cv = triangles[ct];
            let mut out = Vec::new();
            let mut stack = [0u32; crate::sizes::TRAVERSE_STACK as usize];
            let mut sp = 0;
            let mut n = 0usize;
            loop {
                let nd = &obstacle_nodes[n];
                if overlaps(nd, me) {
                    if n + 1 < ko {
                        stack[sp] = 2 * n as u32 + 2;
                        sp += 1;
                        n = 2 * n + 1;
                        continue;
                    }
                    let ot = nd.tri as usize;
                    let ov = obstacle_triangles[ot];
                    out.push(ObjectPair {
                        tris: [ct as u32, ot as u32, owned[ct] | obstacle_owned[ot] << 8, 0],
                        cloth: [cv[0], cv[1], cv[2], 0],
                        obstacle: [ov[0], ov[1], ov[2], 0],
                    });
                }
                if sp == 0 {
                    break;
                }
                sp -= 1;
                n = stack[sp] as usize;
            }
            out
        })
        .collect()
}

/// The three cloth–object lists of one obstacle, as `narrow_phase` writes them.
pub type Raw = (
    Vec<GpuObstacleVertexFace>,
    Vec<GpuObstacleFaceVertex>,
    Vec<GpuObstacleEdgeEdge>,
);

/// `narrow_phase` over one obstacle's pairs: owned features of each side against the other.
pub fn narrow_phase(
    positions: &[[f32; 3]],
    obstacle_positions: &[[f32; 3]],
    obstacle: u32,
    pairs: &[ObjectPair],
    h2: f32,
) -> Raw {
    let at = |p: &[[f32; 3]], i: u32| glam::Vec3::from_array(p[i as usize]);
    let mut out: Raw = Default::default();
    for pr in pairs {
        let (ct, ot) = (pr.tris[0], pr.tris[1]);
        let (mc, mo) = (pr.tris[2] & 0xff, pr.tris[2] >> 8);
        let ic = [pr.cloth[0], pr.cloth[1], pr.cloth[2]];
        let io = [pr.obstacle[0], pr.obstacle[1], pr.obstacle[2]];
        let pc = ic.map(|i| at(positions, i));
        let po = io.map(|i| at(obstacle_positions, i));
        for s in 0..3 {
            if mc & (1 << s) != 0 {
                let (d2, w) = point_triangle(pc[s], po[0], po[1], po[2]);
                if d2 <= h2 {
                    out.0.push(GpuObstacleVertexFace {
                        v: ic[s],
                        obstacle,
                        f: ot,
                        dist: d2.sqrt(),
                        bary: w,
                        _pad: 0,
                    });
                }
            }
            if mo & (1 << s) != 0 {
                let (d2, w) = point_triangle(po[s], pc[0], pc[1], pc[2]);
                if d2 <= h2 {
                    out.1.push(GpuObstacleFaceVertex {
                        f: ct,
                        obstacle,
                        v: io[s],
                        dist: d2.sqrt(),
                        bary: w,
                        _pad: 0,
                    });
                }
            }
        }
        for s in 0..3 {
            if mc & (8 << s) == 0 {
                continue;
            }
            let (a0, a1) = (ic[s], ic[(s + 1) % 3]);
            for u in 0..3 {
                if mo & (8 << u) == 0 {
                    continue;
                }
                let (b0, b1) = (io[u], io[(u + 1) % 3]);
                let (d2, sp, tp) = segment_segment(pc[s], pc[(s + 1) % 3], po[u], po[(u + 1) % 3]);
                if d2 <= h2 {
                    out.2.push(GpuObstacleEdgeEdge {
                        a: [a0.min(a1), a0.max(a1)],
                        obstacle,
                        b: [b0.min(b1), b0.max(b1)],
                        dist: d2.sqrt(),
                        s: if a0 > a1 { 1.0 - sp } else { sp },
                        t: if b0 > b1 { 1.0 - tp } else { tp },
                    });
                }
            }
        }
    }
    out
}

/// One obstacle on the CPU path: its tree and ownership (built once).
pub struct CpuObstacle {
    pub topology: Topology,
    pub plan: Plan,
    pub tree: Tree,
    pub owned: Vec<u32>,
}

impl CpuObstacle {
    pub fn new(topology: Topology, positions: &[[f32; 3]], ownership: bool) -> Self {
        let plan = Plan::new(
            TreeShape::new(topology.num_triangles()),
            Schedule::default(),
        );
        let tree = build(positions, &topology.triangles, &plan);
        let owned = r_triangle::owned(
            topology.num_vertices,
            topology.edges.len(),
            &topology.triangles,
            &topology.tri_edges,
            ownership,
        );
        Self {
            topology,
            plan,
            tree,
            owned,
        }
    }
}

impl super::CpuPipeline {
    /// The cloth–object contacts at these positions, obstacles in id order, sorted (duplicates
    /// kept, so a test can count them).
    ///
    /// # Errors
    /// As [`CpuPipeline::frame`](super::CpuPipeline::frame), for the cloth and each obstacle.
    pub fn cloth_object(
        &self,
        topo: &Topology,
        positions: &[[f32; 3]],
        obstacles: &[(&CpuObstacle, &[[f32; 3]])],
        h: f32,
    ) -> Result<ClothObjectContacts> {
        check_frame(topo, &[positions], h)?;
        for (o, op) in obstacles {
            check_frame(&o.topology, &[op], h)?;
        }
        let (nodes, _) = refit(positions, &topo.triangles, &self.tree, &self.plan, h);
        let mut raw: Raw = Default::default();
        for (id, (o, op)) in obstacles.iter().enumerate() {
            let (onodes, _) = refit(op, &o.topology.triangles, &o.tree, &o.plan, h);
            let pairs = traverse(
                &nodes,
                &topo.triangles,
                &self.owned,
                &onodes,
                &o.topology.triangles,
                &o.owned,
            );
            let (vf, fv, ee) = narrow_phase(positions, op, id as u32, &pairs, h * h);
            raw.0.extend(vf);
            raw.1.extend(fv);
            raw.2.extend(ee);
        }
        let bytes = [
            bytemuck::cast_slice(&raw.0),
            bytemuck::cast_slice(&raw.1),
            bytemuck::cast_slice(&raw.2),
        ];
        let mut c = ClothObjectContacts::from_gpu_bytes(bytes);
        c.sort();
        Ok(c)
    }
}
