//! CPU mirror of `wgsl/refit.wgsl`.

use rayon::prelude::*;

use crate::types::{Node, PassParams, NONE};

/// Conservative inflated box of a triangle (same f32 operations as the shader).
pub fn triangle_box(p: [[f32; 3]; 3], half_h: f32, pad_rel: f32) -> ([f32; 3], [f32; 3]) {
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for i in 0..3 {
        let l = p[0][i].min(p[1][i]).min(p[2][i]);
        let h = p[0][i].max(p[1][i]).max(p[2][i]);
        lo[i] = (l - half_h) - (l.abs() + half_h) * pad_rel;
        hi[i] = (h + half_h) + (h.abs() + half_h) * pad_rel;
    }
    (lo, hi)
}

/// `leaves`: leaf boxes; returns whether every position read was finite.
pub fn leaves(
    positions: &[[f32; 3]],
    triangles: &[[u32; 3]],
    leaf_tri: &[u32],
    node_range: &[[u32; 2]],
    half_h: f32,
    pad_rel: f32,
    nodes: &mut [Node],
) -> bool {
    let k = triangles.len();
    if k == 0 {
        return true;
    }
    nodes[k - 1..]
        .par_iter_mut()
        .enumerate()
        .map(|(i, node)| {
            let t = leaf_tri[i];
            let p = triangles[t as usize].map(|v| positions[v as usize]);
            let (lo, hi) = triangle_box(p, half_h, pad_rel);
            *node = Node {
                lo,
                rank: node_range[k - 1 + i][0],
                hi,
                tri: t,
            };
            p.iter().flatten().all(|x| x.is_finite())
        })
        .reduce(|| true, |a, b| a && b)
}

/// `internal`: one level's internal nodes from their children.
pub fn internal(num_tris: u32, pass: &PassParams, nodes: &mut [Node]) {
    let first = pass.first_node as usize;
    let end = (first + pass.node_count as usize).min(num_tris.saturating_sub(1) as usize);
    if first >= end {
        return;
    }
    // Children of this level live strictly after `end`, so the level can be split off.
    let (head, tail) = nodes.split_at_mut(end);
    let tail_base = end;
    head[first..]
        .par_iter_mut()
        .enumerate()
        .for_each(|(i, node)| {
            let n = first + i;
            let l = &tail[2 * n + 1 - tail_base];
            let r = &tail[2 * n + 2 - tail_base];
            *node = Node {
                lo: [
                    l.lo[0].min(r.lo[0]),
                    l.lo[1].min(r.lo[1]),
                    l.lo[2].min(r.lo[2]),
                ],
                rank: r.rank,
                hi: [
                    l.hi[0].max(r.hi[0]),
                    l.hi[1].max(r.hi[1]),
                    l.hi[2].max(r.hi[2]),
                ],
                tri: NONE,
            };
        });
}
