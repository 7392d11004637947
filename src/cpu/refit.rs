//! CPU mirror of `wgsl/refit.wgsl`.

use rayon::prelude::*;

use crate::types::{Node, NONE};

/// Conservative inflated box of a triangle (same f32 operations as the shader).
pub fn triangle_box(p: [[f32; 3]; 3], half_h: f32, pad_rel: f32) -> ([f32; 3], [f32; 3]) {
    points_box(&p, half_h, pad_rel)
}

/// The same over any points (a triangle at the start and the end of a step: its swept box).
pub fn points_box(p: &[[f32; 3]], half_h: f32, pad_rel: f32) -> ([f32; 3], [f32; 3]) {
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for i in 0..3 {
        let l = p.iter().map(|q| q[i]).fold(f32::INFINITY, f32::min);
        let h = p.iter().map(|q| q[i]).fold(f32::NEG_INFINITY, f32::max);
        lo[i] = (l - half_h) - (l.abs() + half_h) * pad_rel;
        hi[i] = (h + half_h) + (h.abs() + half_h) * pad_rel;
    }
    (lo, hi)
}

/// One level of a `chunk`: leaves get their triangle's box, internal nodes the union of their
/// children's (computed at the step before, one level deeper); with `end` positions (CCD) a
/// leaf's box is swept over both. Returns whether every position read was finite.
#[allow(clippy::too_many_arguments)]
pub fn level(
    level: u32,
    positions: &[[f32; 3]],
    end_positions: Option<&[[f32; 3]]>,
    triangles: &[[u32; 3]],
    leaf_tri: &[u32],
    node_range: &[[u32; 2]],
    half_h: f32,
    pad_rel: f32,
    nodes: &mut [Node],
) -> bool {
    let k = triangles.len();
    let first = (1usize << level) - 1;
    let end = ((1usize << (level + 1)) - 1).min(nodes.len());
    if first >= end {
        return true;
    }
    // Children of this level live strictly after `end`, so the level can be split off.
    let (head, tail) = nodes.split_at_mut(end);
    head[first..]
        .par_iter_mut()
        .enumerate()
        .map(|(i, node)| {
            let n = first + i;
            if n + 1 >= k {
                let t = leaf_tri[n + 1 - k];
                let tri = triangles[t as usize];
                let mut p = tri.map(|v| positions[v as usize]).to_vec();
                if let Some(end) = end_positions {
                    p.extend(tri.map(|v| end[v as usize]));
                }
                let (lo, hi) = points_box(&p, half_h, pad_rel);
                *node = Node {
                    lo,
                    rank: node_range[n][0],
                    hi,
                    tri: t,
                };
                return p.iter().flatten().all(|x| x.is_finite());
            }
            let l = &tail[2 * n + 1 - end];
            let r = &tail[2 * n + 2 - end];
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
            true
        })
        .reduce(|| true, |a, b| a && b)
}
