//! CPU mirror of `wgsl/narrow_phase.wgsl` (keep the two in sync). The distance functions are
//! generated for f32 (the mirror) and f64 (checks) from one body; the brute-force oracle has its
//! own (`brute_force::distance`).

use crate::types::{GpuEdgeEdge, GpuVertexFace, ADJACENT_BIT};

macro_rules! distance_functions {
    ($m:ident, $s:ty, $v:ty) => {
        /// Point–triangle and segment–segment distances in
        #[doc = stringify!($s)]
        pub mod $m {
            type V = $v;
            type S = $s;

            /// Parameter of the point of segment [a, b] closest to p.
            pub fn segment_param(p: V, a: V, b: V) -> S {
                let ab = b - a;
                let l2 = ab.dot(ab);
                if l2 <= 0.0 {
                    return 0.0;
                }
                ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
            }

            pub fn dist2(a: V, b: V) -> S {
                let d = a - b;
                d.dot(d)
            }

            /// (squared distance, barycentric weights of the closest point). Every candidate
            /// (nearest point of each edge, plane projection when inside) is measured to an
            /// actual point of the triangle; the projection comes from a frame on the longest
            /// edge, so slivers stay exact too (`wgsl/shared/geometry.wgsl` says why).
            pub fn point_triangle(p: V, a: V, b: V, c: V) -> (S, [S; 3]) {
                let tab = segment_param(p, a, b);
                let tbc = segment_param(p, b, c);
                let tca = segment_param(p, c, a);
                let mut best = (dist2(p, a + (b - a) * tab), [1.0 - tab, tab, 0.0]);
                let dbc = dist2(p, b + (c - b) * tbc);
                if dbc < best.0 {
                    best = (dbc, [0.0, 1.0 - tbc, tbc]);
                }
                let dca = dist2(p, c + (a - c) * tca);
                if dca < best.0 {
                    best = (dca, [tca, 0.0, 1.0 - tca]);
                }
                if let Some(w) = plane_weights(p, a, b, c) {
                    let d = dist2(p, a * w[0] + b * w[1] + c * w[2]);
                    if d < best.0 {
                        best = (d, w);
                    }
                }
                best
            }

            /// Barycentric weights of p's projection onto the plane of (a, b, c) where it
            /// falls inside: computed for (o, o + e, t), the longest edge and the vertex
            /// opposite, and rotated back.
            pub fn plane_weights(p: V, a: V, b: V, c: V) -> Option<[S; 3]> {
                let (lab, lbc, lca) = (dist2(a, b), dist2(b, c), dist2(c, a));
                let (rot, o, e, t) = if lbc > lab && lbc >= lca {
                    (1, b, c - b, a)
                } else if lca > lab && lca > lbc {
                    (2, c, a - c, b)
                } else {
                    (0, a, b - a, c)
                };
                let l2 = e.dot(e);
                if l2 <= 0.0 {
                    return None;
                }
                // Coordinates scaled by |e| and |cp|: no square roots (the weights are ratios).
                let inv = 1.0 / l2;
                let tc = t - o;
                let cu = tc.dot(e);
                let cp = tc - e * (cu * inv);
                let cv = cp.dot(cp);
                if cv <= 0.0 {
                    return None;
                }
                let po = p - o;
                let pu = po.dot(e);
                let pv = (po - e * (pu * inv)).dot(cp);
                // Twice the areas of (p, o + e, t), (o, p, t), (o, o + e, p) in the (u, v)
                // plane, each times |e| |cp| (u scaled by |e|, v by |cp|).
                let w = [(cu - l2) * pv - cv * (pu - l2), cv * pu - cu * pv, l2 * pv];
                if w.iter().any(|&x| x < 0.0) {
                    return None;
                }
                let sum = w[0] + w[1] + w[2];
                let r = [w[0] / sum, w[1] / sum, w[2] / sum];
                Some(match rot {
                    1 => [r[2], r[0], r[1]],
                    2 => [r[1], r[2], r[0]],
                    _ => r,
                })
            }

            /// (squared distance, s, t) between segments [p1, q1] and [p2, q2].
            pub fn segment_segment(p1: V, q1: V, p2: V, q2: V) -> (S, S, S) {
                let d1 = q1 - p1;
                let d2 = q2 - p2;
                let r = p1 - p2;
                let a = d1.dot(d1);
                let e = d2.dot(d2);
                let f = d2.dot(r);
                let mut best = (dist2(p1, p2), 0.0, 0.0);
                if a > 0.0 && e > 0.0 {
                    let b = d1.dot(d2);
                    let c = d1.dot(r);
                    // |d1 x d2|^2, not a e - b^2: the Gram form cancels to rounding noise
                    // for nearly parallel edges and loses the crossing (tests/oracle.rs).
                    let n = d1.cross(d2);
                    let denom = n.dot(n);
                    if denom > 0.0 {
                        let s = ((-r).cross(d2).dot(n) / denom).clamp(0.0, 1.0);
                        let t = ((b * s + f) / e).clamp(0.0, 1.0);
                        let s2 = ((b * t - c) / a).clamp(0.0, 1.0);
                        let d = dist2(p1 + d1 * s2, p2 + d2 * t);
                        if d < best.0 {
                            best = (d, s2, t);
                        }
                    }
                }
                let t0 = segment_param(p1, p2, q2);
                let d0 = dist2(p1, p2 + d2 * t0);
                if d0 < best.0 {
                    best = (d0, 0.0, t0);
                }
                let t1 = segment_param(q1, p2, q2);
                let dq = dist2(q1, p2 + d2 * t1);
                if dq < best.0 {
                    best = (dq, 1.0, t1);
                }
                let s0 = segment_param(p2, p1, q1);
                let dp = dist2(p2, p1 + d1 * s0);
                if dp < best.0 {
                    best = (dp, s0, 0.0);
                }
                let s1 = segment_param(q2, p1, q1);
                let dr = dist2(q2, p1 + d1 * s1);
                if dr < best.0 {
                    best = (dr, s1, 1.0);
                }
                best
            }
        }
    };
}

distance_functions!(f32x, f32, glam::Vec3);
distance_functions!(f64x, f64, glam::DVec3);

/// Canonical edge–edge record: each edge (low, high), the lower edge first; s and t follow,
/// and `ids` (the edges' ids, a's then b's) gives the lower edge's id.
#[allow(clippy::too_many_arguments)]
pub fn canonical_ee(
    a0: u32,
    a1: u32,
    b0: u32,
    b1: u32,
    ids: [u32; 2],
    d2: f32,
    s: f32,
    t: f32,
) -> GpuEdgeEdge {
    let mut ea = [a0.min(a1), a0.max(a1)];
    let mut eb = [b0.min(b1), b0.max(b1)];
    let mut s = if a0 > a1 { 1.0 - s } else { s };
    let mut t = if b0 > b1 { 1.0 - t } else { t };
    let mut edge = ids[0];
    if eb < ea {
        std::mem::swap(&mut ea, &mut eb);
        std::mem::swap(&mut s, &mut t);
        edge = ids[1];
    }
    GpuEdgeEdge {
        a: ea,
        b: eb,
        dist: d2.sqrt(),
        s,
        t,
        edge,
    }
}

/// `main` over all pairs: the contacts of each pair, concatenated in pair order; each pair whose
/// triangles share a vertex gets [`ADJACENT_BIT`], as the shader sets it.
pub fn narrow_phase(
    positions: &[[f32; 3]],
    triangles: &[[u32; 3]],
    tri_edges: &[[u32; 3]],
    owned: &[u32],
    pairs: &mut [[u32; 2]],
    h2: f32,
) -> (Vec<GpuVertexFace>, Vec<GpuEdgeEdge>) {
    use f32x::{point_triangle, segment_segment};
    use rayon::prelude::*;
    pairs.par_iter_mut().for_each(|pr| {
        let (ia, ib) = (triangles[pr[0] as usize], triangles[pr[1] as usize]);
        if ia.iter().any(|v| ib.contains(v)) {
            pr[1] |= ADJACENT_BIT;
        }
    });
    let vertex = |i: u32| glam::Vec3::from_array(positions[i as usize]);
    super::per_pair(pairs, |pr, vf, ee| {
        let (fa, fb) = (pr[0], pr[1] & !ADJACENT_BIT);
        let (ia, ib) = (triangles[fa as usize], triangles[fb as usize]);
        let (pa, pb) = (ia.map(vertex), ib.map(vertex));
        let (ma, mb) = (owned[fa as usize], owned[fb as usize]);
        // The GPU walks a's owned vertices, then b's, then the edge pairs (a bit mask each).
        for s in 0..3 {
            if ma & (1 << s) != 0 && !ib.contains(&ia[s]) {
                let (d2, w) = point_triangle(pa[s], pb[0], pb[1], pb[2]);
                if d2 <= h2 {
                    vf.push(GpuVertexFace {
                        v: ia[s],
                        f: fb,
                        dist: d2.sqrt(),
                        bary: w,
                    });
                }
            }
        }
        for s in 0..3 {
            if mb & (1 << s) != 0 && !ia.contains(&ib[s]) {
                let (d2, w) = point_triangle(pb[s], pa[0], pa[1], pa[2]);
                if d2 <= h2 {
                    vf.push(GpuVertexFace {
                        v: ib[s],
                        f: fa,
                        dist: d2.sqrt(),
                        bary: w,
                    });
                }
            }
        }
        for s in 0..3 {
            if ma & (8 << s) == 0 {
                continue;
            }
            let (a0, a1) = (ia[s], ia[(s + 1) % 3]);
            for u in 0..3 {
                if mb & (8 << u) == 0 {
                    continue;
                }
                let (b0, b1) = (ib[u], ib[(u + 1) % 3]);
                if a0 == b0 || a0 == b1 || a1 == b0 || a1 == b1 {
                    continue;
                }
                let (d2, ps, pt) = segment_segment(pa[s], pa[(s + 1) % 3], pb[u], pb[(u + 1) % 3]);
                if d2 <= h2 {
                    let ids = [tri_edges[fa as usize][s], tri_edges[fb as usize][u]];
                    ee.push(canonical_ee(a0, a1, b0, b1, ids, d2, ps, pt));
                }
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::f64x::*;
    use glam::DVec3 as V;

    #[test]
    fn point_triangle_regions() {
        let (a, b, c) = (V::ZERO, V::X, V::Y);
        let (d2, w) = point_triangle(V::new(0.25, 0.25, 2.0), a, b, c);
        assert!((d2 - 4.0).abs() < 1e-12 && (w[0] - 0.5).abs() < 1e-12);
        let (d2, _) = point_triangle(V::new(-1.0, -1.0, 0.0), a, b, c);
        assert!((d2 - 2.0).abs() < 1e-12);
        let (d2, w) = point_triangle(V::new(1.0, 1.0, 0.0), a, b, c);
        assert!((d2 - 0.5).abs() < 1e-12 && (w[1] - 0.5).abs() < 1e-12);
        // degenerate (collinear) triangle: distance to the segment
        let (d2, _) = point_triangle(V::new(0.5, 1.0, 0.0), a, V::X, V::new(2.0, 0.0, 0.0));
        assert!((d2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn segment_segment_cases() {
        let (d2, s, t) =
            segment_segment(V::ZERO, V::X, V::new(0.5, -1.0, 1.0), V::new(0.5, 1.0, 1.0));
        assert!((d2 - 1.0).abs() < 1e-12 && (s - 0.5).abs() < 1e-12 && (t - 0.5).abs() < 1e-12);
        // parallel, overlapping
        let (d2, _, _) =
            segment_segment(V::ZERO, V::X, V::new(0.5, 0.0, 2.0), V::new(1.5, 0.0, 2.0));
        assert!((d2 - 4.0).abs() < 1e-12);
        // a point segment
        let (d2, _, _) = segment_segment(
            V::ZERO,
            V::ZERO,
            V::new(-1.0, 1.0, 0.0),
            V::new(1.0, 1.0, 0.0),
        );
        assert!((d2 - 1.0).abs() < 1e-12);
    }
}
