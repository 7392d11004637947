//! The f64 reference for continuous detection, independent of the `ccd` stage's method: the
//! oracle's own distances ([`super::distance`]) along the step, and a Lipschitz bound instead of
//! separating axes. Vertices move linearly, so the distance D(t) between two features changes
//! at most L = (largest displacement of one feature's vertices) + (the other's) per unit t:
//! D > h throughout [t0, t1] when D(tm) - L (t1 - t0) / 2 > h. The same earliest-first walk over
//! dyadic intervals, to depth 40 (t to 1e-12), finds the first time D comes within h, with a
//! witness: a sampled time where D(t) <= h + tol.

use glam::DVec3;

use super::distance::{point_triangle, segment_segment};

/// Depth of the reference's bisection.
const DEPTH: u32 = 40;
/// Interval tests before giving up (only near-tangent motions get there).
const EVALS: u32 = 400_000;

/// What the reference finds for one feature pair over the step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Toi {
    /// D(t) <= h + tol at time `t`, and D > h on [0, lo): the earliest impact is in [lo, t].
    Hit { lo: f64, t: f64 },
    /// D > h throughout the step (every interval excluded).
    Miss,
    /// D grazes h + tol without a witness (tangent within the reference's resolution), first at
    /// `lo`: neither a certain hit nor a certain miss.
    Grazing { lo: f64 },
}

impl Toi {
    pub fn is_hit(&self) -> bool {
        matches!(self, Toi::Hit { .. })
    }
}

/// A feature pair's four vertices: VF = (p, a, b, c), EE = (p1, q1, p2, q2).
pub type Quad64 = [DVec3; 4];

fn distance(q: &Quad64, vf: bool) -> f64 {
    if vf {
        point_triangle(q[0], q[1], q[2], q[3])
    } else {
        segment_segment(q[0], q[1], q[2], q[3])
    }
}

/// Earliest time of impact within `h` of the features moving linearly from `s` to `e`.
pub fn toi(s: &Quad64, e: &Quad64, vf: bool, h: f64) -> Toi {
    let disp: Vec<f64> = (0..4).map(|i| (e[i] - s[i]).length()).collect();
    let lipschitz = if vf {
        disp[0] + disp[1].max(disp[2]).max(disp[3])
    } else {
        disp[0].max(disp[1]) + disp[2].max(disp[3])
    };
    let scale = s
        .iter()
        .chain(e)
        .map(|p| p.abs().max_element())
        .fold(0.0, f64::max);
    // f64 rounding of the distances, with room to spare; far below the f32 stage's margin.
    let tol = 1e-10 * (scale + h);
    let at = |t: f64| -> Quad64 { std::array::from_fn(|i| s[i] + (e[i] - s[i]) * t) };
    let (mut k, mut d) = (0u64, 0u32);
    let mut grazing: Option<f64> = None;
    for _ in 0..EVALS {
        let w = (-(d as f64)).exp2();
        let t0 = k as f64 * w;
        let mid = distance(&at(t0 + 0.5 * w), vf);
        let excluded = mid - 0.5 * w * lipschitz > h + tol;
        if !excluded {
            if d < DEPTH {
                k *= 2;
                d += 1;
                continue;
            }
            for t in [t0, t0 + w] {
                if distance(&at(t), vf) <= h + tol {
                    return Toi::Hit {
                        lo: grazing.unwrap_or(t0),
                        t,
                    };
                }
            }
            grazing.get_or_insert(t0);
        }
        let next = k + 1;
        if next == 1u64 << d {
            return grazing.map_or(Toi::Miss, |lo| Toi::Grazing { lo });
        }
        let up = next.trailing_zeros();
        k = next >> up;
        d -= up;
    }
    Toi::Grazing {
        lo: grazing.unwrap_or(k as f64 * (-(d as f64)).exp2()),
    }
}

/// Vertex–face pairs (v, f) and edge–edge pairs [a0, a1, b0, b1] with what the reference found.
pub type Reference = (Vec<((u32, u32), Toi)>, Vec<([u32; 4], Toi)>);

/// Every vertex–face and edge–edge pair of the mesh (no shared vertex) that the reference
/// finds within h during the step, with its [`Toi`] (hits and grazes; misses left out).
/// O(V F + E^2): for small test meshes only.
pub fn all_pairs(
    start: &[DVec3],
    end: &[DVec3],
    triangles: &[[u32; 3]],
    edges: &[[u32; 2]],
    h: f64,
) -> Reference {
    use rayon::prelude::*;
    let quad = |ids: [u32; 4]| -> (Quad64, Quad64) {
        (ids.map(|i| start[i as usize]), ids.map(|i| end[i as usize]))
    };
    let mut used = vec![false; start.len()];
    triangles
        .iter()
        .flatten()
        .for_each(|&v| used[v as usize] = true);
    let vf: Vec<_> = (0..start.len() as u32)
        .into_par_iter()
        .filter(|&v| used[v as usize])
        .flat_map_iter(|v| {
            triangles.iter().enumerate().filter_map(move |(f, t)| {
                if t.contains(&v) {
                    return None;
                }
                let (s, e) = quad([v, t[0], t[1], t[2]]);
                let r = toi(&s, &e, true, h);
                (r != Toi::Miss).then_some(((v, f as u32), r))
            })
        })
        .collect();
    let ee: Vec<_> = (0..edges.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            edges[i + 1..].iter().filter_map(move |&b| {
                let a = edges[i];
                if a.iter().any(|v| b.contains(v)) {
                    return None;
                }
                let (s, e) = quad([a[0], a[1], b[0], b[1]]);
                let r = toi(&s, &e, false, h);
                let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                (r != Toi::Miss).then_some(([lo[0], lo[1], hi[0], hi[1]], r))
            })
        })
        .collect();
    (vf, ee)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3 as V;

    #[test]
    fn vertex_through_a_face() {
        let tri = [V::ZERO, V::X, V::Y];
        let p = V::new(0.2, 0.2, 1.0);
        let s = [p, tri[0], tri[1], tri[2]];
        let e = [V::new(0.2, 0.2, -3.0), tri[0], tri[1], tri[2]];
        let Toi::Hit { lo, t } = toi(&s, &e, true, 0.0) else {
            panic!("missed");
        };
        assert!(
            (lo - 0.25).abs() < 1e-9 && (t - 0.25).abs() < 1e-9,
            "{lo} {t}"
        );
        // Within h = 0.5: half a unit earlier in z, an eighth of the step.
        let Toi::Hit { t, .. } = toi(&s, &e, true, 0.5) else {
            panic!("missed");
        };
        assert!((t - 0.125).abs() < 1e-9, "{t}");
        let far = [V::new(3.0, 3.0, 1.0), tri[0], tri[1], tri[2]];
        let far_e = [V::new(3.0, 3.0, -3.0), tri[0], tri[1], tri[2]];
        assert_eq!(toi(&far, &far_e, true, 0.0), Toi::Miss);
    }
}
