//! CPU mirror of `wgsl/ccd.wgsl` (keep the two in sync): the same interval walk, axes and
//! margin in f32. `brute_force::ccd` is the independent f64 reference.

use super::narrow_phase::f32x::{point_triangle, segment_segment};
use crate::types::{GpuEdgeEdgeCcd, GpuVertexFaceCcd, ADJACENT_BIT, CCD_REL};
use glam::Vec3;

/// Bisection depth (WGSL `CCD_DEPTH`): t resolved to 2^-20.
pub const CCD_DEPTH: u32 = 20;
/// Interval tests per feature pair (WGSL `CCD_EVALS`).
pub const CCD_EVALS: u32 = 256;

/// A feature pair's four vertices at one time: VF = (p, a, b, c), EE = (p1, q1, p2, q2).
pub type Quad = [Vec3; 4];

fn lerp_quad(s: &Quad, e: &Quad, t: f32) -> Quad {
    std::array::from_fn(|i| s[i] + (e[i] - s[i]) * t)
}

fn max_abs(q: &Quad) -> f32 {
    q.iter().map(|p| p.abs().max_element()).fold(0.0, f32::max)
}

fn project(q: &Quad, n: Vec3) -> [f32; 4] {
    q.map(|p| p.dot(n))
}

fn separated(s: [f32; 4], e: [f32; 4], vf: bool, reach: f32) -> bool {
    let mut a_lo = s[0].min(e[0]);
    let mut a_hi = s[0].max(e[0]);
    let mut b_lo = s[2].min(e[2]).min(s[3].min(e[3]));
    let mut b_hi = s[2].max(e[2]).max(s[3].max(e[3]));
    let (y_lo, y_hi) = (s[1].min(e[1]), s[1].max(e[1]));
    if vf {
        b_lo = b_lo.min(y_lo);
        b_hi = b_hi.max(y_hi);
    } else {
        a_lo = a_lo.min(y_lo);
        a_hi = a_hi.max(y_hi);
    }
    a_lo - b_hi > reach || b_lo - a_hi > reach
}

/// 2^-20 (WGSL `NORM_UP`).
const NORM_UP: f32 = 1.0 / (1 << 20) as f32;

fn apart_along(q0: &Quad, q1: &Quad, n: Vec3, vf: bool, h: f32, margin: f32) -> bool {
    let big = n.abs().max_element();
    // Zero (contact), NaN or infinite: no axis.
    if big.is_nan() || big <= 0.0 || !big.is_finite() {
        return false;
    }
    let a = n / big;
    let a1 = a.x.abs() + a.y.abs() + a.z.abs();
    let a2 = a.dot(a).sqrt() * (1.0 + NORM_UP);
    separated(project(q0, a), project(q1, a), vf, h * a2 + margin * a1)
}

fn closest_direction(m: &Quad, vf: bool) -> Vec3 {
    if vf {
        let (_, w) = point_triangle(m[0], m[1], m[2], m[3]);
        return m[0] - (m[1] * w[0] + m[2] * w[1] + m[3] * w[2]);
    }
    let (_, s, t) = segment_segment(m[0], m[1], m[2], m[3]);
    (m[0] + (m[1] - m[0]) * s) - (m[2] + (m[3] - m[2]) * t)
}

fn plane_normal(m: &Quad, vf: bool) -> Vec3 {
    if vf {
        return (m[2] - m[1]).cross(m[3] - m[1]);
    }
    (m[1] - m[0]).cross(m[3] - m[2])
}

/// Whether the features stay more than h apart over [t0, t1] (the shader's header says why).
fn excluded(s: &Quad, e: &Quad, t0: f32, t1: f32, vf: bool, h: f32, margin: f32) -> bool {
    let q0 = lerp_quad(s, e, t0);
    let q1 = lerp_quad(s, e, t1);
    if [Vec3::X, Vec3::Y, Vec3::Z]
        .into_iter()
        .any(|n| apart_along(&q0, &q1, n, vf, h, margin))
    {
        return true;
    }
    let m = lerp_quad(s, e, 0.5 * (t0 + t1));
    apart_along(&q0, &q1, closest_direction(&m, vf), vf, h, margin)
        || apart_along(&q0, &q1, plane_normal(&m, vf), vf, h, margin)
}

/// Earliest t in [0, 1] at which the features (start `s`, end `e`) may be within h, or None.
pub fn impact(s: &Quad, e: &Quad, vf: bool, h: f32) -> Option<f32> {
    impact_counted(s, e, vf, h).0
}

/// [`impact`] and the interval tests it took (at most [`CCD_EVALS`]: then the budget ran out).
pub fn impact_counted(s: &Quad, e: &Quad, vf: bool, h: f32) -> (Option<f32>, u32) {
    let margin = CCD_REL * (max_abs(s).max(max_abs(e)) + h);
    let (mut k, mut d) = (0u32, 0u32);
    let start = |k: u32, d: u32| k as f32 * (-(d as f32)).exp2();
    for i in 0..CCD_EVALS {
        let w = (-(d as f32)).exp2();
        let t0 = start(k, d);
        if !excluded(s, e, t0, t0 + w, vf, h, margin) {
            if d == CCD_DEPTH {
                return (Some(t0), i + 1);
            }
            k *= 2;
            d += 1;
            continue;
        }
        let next = k + 1;
        if next == 1 << d {
            return (None, i + 1);
        }
        let up = next.trailing_zeros();
        k = next >> up;
        d -= up;
    }
    (Some(start(k, d)), CCD_EVALS)
}

/// The record of a vertex–face impact at t (barycentrics at t).
pub fn vf_record(v: u32, f: u32, s: &Quad, e: &Quad, t: f32) -> GpuVertexFaceCcd {
    let m = lerp_quad(s, e, t);
    let (_, bary) = point_triangle(m[0], m[1], m[2], m[3]);
    GpuVertexFaceCcd { v, f, t, bary }
}

/// The record of an edge–edge impact at t, in canonical edge order.
pub fn ee_record(e4: [u32; 4], s: &Quad, e: &Quad, t: f32) -> GpuEdgeEdgeCcd {
    let m = lerp_quad(s, e, t);
    let (d2, ps, pu) = segment_segment(m[0], m[1], m[2], m[3]);
    // Impacts carry no edge id (canonical_order buckets them by low vertex).
    let c = super::narrow_phase::canonical_ee(e4[0], e4[1], e4[2], e4[3], [0, 0], d2, ps, pu);
    GpuEdgeEdgeCcd {
        a: c.a,
        b: c.b,
        t,
        s: c.s,
        u: c.t,
        _pad: 0,
    }
}

/// `main` over all pairs: the impacts of each pair, concatenated in pair order.
pub fn ccd(
    start: &[[f32; 3]],
    end: &[[f32; 3]],
    triangles: &[[u32; 3]],
    owned: &[u32],
    pairs: &[[u32; 2]],
    h: f32,
) -> (Vec<GpuVertexFaceCcd>, Vec<GpuEdgeEdgeCcd>) {
    let at = |p: &[[f32; 3]], i: u32| Vec3::from_array(p[i as usize]);
    super::per_pair(pairs, |pr, vf, ee| {
        let (fa, fb) = (pr[0], pr[1] & !ADJACENT_BIT);
        let (ia, ib) = (triangles[fa as usize], triangles[fb as usize]);
        let (sa, sb) = (ia.map(|i| at(start, i)), ib.map(|i| at(start, i)));
        let (ea, eb) = (ia.map(|i| at(end, i)), ib.map(|i| at(end, i)));
        let (ma, mb) = (owned[fa as usize], owned[fb as usize]);
        let mut test_vf = |v: u32, f: u32, s: Quad, e: Quad| {
            if let Some(t) = impact(&s, &e, true, h) {
                vf.push(vf_record(v, f, &s, &e, t));
            }
        };
        for s in 0..3 {
            if ma & (1 << s) != 0 && !ib.contains(&ia[s]) {
                test_vf(
                    ia[s],
                    fb,
                    [sa[s], sb[0], sb[1], sb[2]],
                    [ea[s], eb[0], eb[1], eb[2]],
                );
            }
            if mb & (1 << s) != 0 && !ia.contains(&ib[s]) {
                test_vf(
                    ib[s],
                    fa,
                    [sb[s], sa[0], sa[1], sa[2]],
                    [eb[s], ea[0], ea[1], ea[2]],
                );
            }
        }
        for s in 0..3 {
            if ma & (8 << s) == 0 {
                continue;
            }
            let s1 = (s + 1) % 3;
            let (a0, a1) = (ia[s], ia[s1]);
            for u in 0..3 {
                if mb & (8 << u) == 0 {
                    continue;
                }
                let u1 = (u + 1) % 3;
                let (b0, b1) = (ib[u], ib[u1]);
                if a0 == b0 || a0 == b1 || a1 == b0 || a1 == b1 {
                    continue;
                }
                let qs = [sa[s], sa[s1], sb[u], sb[u1]];
                let qe = [ea[s], ea[s1], eb[u], eb[u1]];
                if let Some(t) = impact(&qs, &qe, false, h) {
                    ee.push(ee_record([a0, a1, b0, b1], &qs, &qe, t));
                }
            }
        }
    })
}
