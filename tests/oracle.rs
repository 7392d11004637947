//! The oracle's distance formulation (`brute_force::distance`) against the shared body the f32
//! mirror and the WGSL use (`narrow_phase::f64x`, the same macro in f64), and both against exact
//! rational arithmetic on integer inputs. GPU == CPU == oracle only means something if these
//! two agree while sharing no code.
//!
//! Tolerances (stated once, used everywhere), with `size` the largest distance between the
//! query's points, `reach` the largest |coordinate| and ε = f64::EPSILON:
//! * oracle vs shared, random inputs: |Δ| <= 1e-12 · max(d, size) + 16 ε · reach +
//!   16 · min(ε / σ, σ) · size. The second term: the shared body rebuilds its closest points in
//!   absolute coordinates, which costs it a few ulps of the coordinates (the oracle works
//!   relative to a vertex). The third: σ is how far from degenerate the query is (2·area /
//!   longest edge² for a triangle, the sine of the angle for two segments); an interior solve
//!   can lose ~ε / σ of the size (the oracle's plane of a sliver; the shared body finds the
//!   projection in a frame on the longest edge, within a few ε of exact there, see the f32 test
//!   at the end; the shared body's Gram denominator a·e − b² for segments, see
//!   `brute_force::distance`) and both fall back to the
//!   boundary, off by at most about σ · size, so slivers and nearly parallel segments cost at
//!   most ~sqrt(ε) · size. It is below 1e-12 · size for σ > 3.5e-3, i.e. for every query that
//!   is not nearly degenerate.
//! * vs exact rationals on integer inputs: the oracle within 8 ε · size at any offset, the
//!   shared body within 8 ε · size + 16 ε · reach.

use glam::DVec3;
use selvedge::cpu::brute_force::distance as oracle;
use selvedge::cpu::narrow_phase::f64x as shared;

const EPS: f64 = f64::EPSILON;

/// splitmix64: a fixed, seeded stream (no dependency, same cases on every machine).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % (hi - lo + 1) as u64) as i64
    }
    fn point(&mut self) -> DVec3 {
        DVec3::new(self.unit(), self.unit(), self.unit())
    }
    fn dir(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
    /// 10^U(lo, hi).
    fn pow10(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.range(lo, hi))
    }
}

fn size(ps: &[DVec3]) -> f64 {
    let mut s = 0.0f64;
    for a in ps {
        for b in ps {
            s = s.max(a.distance(*b));
        }
    }
    s
}

fn reach(ps: &[DVec3]) -> f64 {
    ps.iter().fold(0.0, |m, p| m.max(p.abs().max_element()))
}

fn pt_oracle(q: &[DVec3; 4]) -> f64 {
    oracle::point_triangle(q[0], q[1], q[2], q[3])
}
fn pt_shared(q: &[DVec3; 4]) -> f64 {
    shared::point_triangle(q[0], q[1], q[2], q[3]).0.sqrt()
}
fn ss_oracle(q: &[DVec3; 4]) -> f64 {
    oracle::segment_segment(q[0], q[1], q[2], q[3])
}
fn ss_shared(q: &[DVec3; 4]) -> f64 {
    shared::segment_segment(q[0], q[1], q[2], q[3]).0.sqrt()
}

/// A random placement: scale 10^U(-3, 3), and for half the cases an offset 10^U(0, 6) in a
/// random direction; a quarter are then rounded to f32 (what the oracle really sees).
fn place(rng: &mut Rng, q: [DVec3; 4]) -> [DVec3; 4] {
    let scale = rng.pow10(-3.0, 3.0);
    let offset = if rng.unit() < 0.5 {
        rng.dir() * rng.pow10(0.0, 6.0)
    } else {
        DVec3::ZERO
    };
    let f32_stored = rng.unit() < 0.25;
    q.map(|p| {
        let p = p * scale + offset;
        if f32_stored {
            p.as_vec3().as_dvec3()
        } else {
            p
        }
    })
}

/// The random families (each a closure from the stream to a query, before placement).
type Family = (&'static str, fn(&mut Rng) -> [DVec3; 4]);

fn pt_families() -> Vec<Family> {
    vec![
        ("uniform", |r| [r.point(), r.point(), r.point(), r.point()]),
        ("near the face", |r| {
            // p = a + s·u + t·v + k·n̂, (s, t) in and around the triangle, k from 1 down to 1e-9.
            let (a, b, c) = (r.point(), r.point(), r.point());
            let (s, t) = (r.range(-0.3, 1.2), r.range(-0.3, 1.2));
            let n = (b - a).cross(c - a).normalize_or_zero();
            let k = r.pow10(-9.0, 0.0) * if r.unit() < 0.5 { -1.0 } else { 1.0 };
            [a + (b - a) * s + (c - a) * t + n * k, a, b, c]
        }),
        ("near an edge", |r| {
            let (a, b, c) = (r.point(), r.point(), r.point());
            let s = r.range(-0.2, 1.2);
            [a + (b - a) * s + r.dir() * r.pow10(-9.0, -1.0), a, b, c]
        }),
        ("sliver", |r| {
            // c within 10^U(-12, -3) of the line ab (a needle or a cap).
            let (a, b) = (r.point(), r.point());
            let c = a + (b - a) * r.range(-0.5, 1.5) + r.dir() * r.pow10(-12.0, -3.0);
            let p = a + (b - a) * r.range(-0.2, 1.2) + r.dir() * r.pow10(-9.0, 0.0);
            [p, a, b, c]
        }),
    ]
}

fn ss_families() -> Vec<Family> {
    vec![
        ("uniform", |r| [r.point(), r.point(), r.point(), r.point()]),
        ("near-crossing", |r| {
            // Two segments through points 10^U(-9, 0) apart along their common normal.
            let (d1, d2) = (r.dir(), r.dir());
            let x = r.point();
            let n = d1.cross(d2).normalize_or_zero();
            let y = x + n * r.pow10(-9.0, 0.0);
            let (s, t) = (r.range(-0.3, 1.3), r.range(-0.3, 1.3));
            let (l1, l2) = (r.range(0.1, 1.0), r.range(0.1, 1.0));
            let p1 = x - d1 * (s * l1);
            let p2 = y - d2 * (t * l2);
            [p1, p1 + d1 * l1, p2, p2 + d2 * l2]
        }),
        ("nearly parallel", |r| {
            let (p1, d) = (r.point(), r.dir());
            let d2 = (d + r.dir() * r.pow10(-10.0, -1.0)).normalize();
            let p2 = p1 + r.dir() * r.pow10(-6.0, 0.0) + d * r.range(-1.0, 1.0);
            [
                p1,
                p1 + d * r.range(0.1, 1.0),
                p2,
                p2 + d2 * r.range(0.1, 1.0),
            ]
        }),
    ]
}

/// How close to degenerate a query is: for a triangle 2·area / (longest edge)², for two
/// segments the sine of their angle (0 for degenerate ones).
fn sigma_pt(q: &[DVec3; 4]) -> f64 {
    let (u, v, w) = (q[2] - q[1], q[3] - q[1], q[3] - q[2]);
    let l2 = u
        .length_squared()
        .max(v.length_squared())
        .max(w.length_squared());
    let s = u.cross(v).length() / l2;
    if s.is_finite() {
        s
    } else {
        0.0
    }
}
fn sigma_ss(q: &[DVec3; 4]) -> f64 {
    let (d1, d2) = (q[1] - q[0], q[3] - q[2]);
    let s = d1.cross(d2).length() / (d1.length() * d2.length());
    if s.is_finite() {
        s
    } else {
        0.0
    }
}

/// The tolerance between the two formulations (see the file's doc).
fn tolerance(q: &[DVec3; 4], d: f64, sigma: f64) -> f64 {
    let size = size(q);
    1e-12 * d.max(size) + 16.0 * EPS * reach(q) + 16.0 * (EPS / sigma).min(sigma) * size
}

fn compare_random(
    what: &str,
    families: Vec<Family>,
    o: fn(&[DVec3; 4]) -> f64,
    s: fn(&[DVec3; 4]) -> f64,
    sigma: fn(&[DVec3; 4]) -> f64,
    cases: usize,
    seed: u64,
) {
    for (k, (name, family)) in families.into_iter().enumerate() {
        let mut rng = Rng(seed.wrapping_add(k as u64));
        let mut worst = (0.0f64, String::new());
        for i in 0..cases {
            let raw = family(&mut rng);
            let q = place(&mut rng, raw);
            let (dor, dsh) = (o(&q), s(&q));
            let tol = tolerance(&q, dor, sigma(&q));
            let ratio = (dor - dsh).abs() / tol;
            assert!(
                ratio <= 1.0,
                "{what} {name} case {i}: oracle {dor:e} vs shared {dsh:e} (tolerance {tol:e}) at {q:?}"
            );
            if ratio > worst.0 {
                worst = (ratio, format!("oracle {dor:e}, shared {dsh:e}"));
            }
        }
        eprintln!(
            "{what} {name}: {cases} cases, worst |Δ| = {:.3} of the tolerance ({})",
            worst.0, worst.1
        );
    }
}

#[test]
fn oracle_point_triangle_matches_the_shared_body_on_random_inputs() {
    compare_random(
        "point-triangle",
        pt_families(),
        pt_oracle,
        pt_shared,
        sigma_pt,
        200_000,
        0x5e1_7ed9e,
    );
}

#[test]
fn oracle_segment_segment_matches_the_shared_body_on_random_inputs() {
    compare_random(
        "segment-segment",
        ss_families(),
        ss_oracle,
        ss_shared,
        sigma_ss,
        200_000,
        0x0_5e9_5e9,
    );
}

/// Exact squared distances of integer inputs as reduced-free rationals num/den (den > 0), with
/// formulas of their own: the orientation of p against each edge for the point–triangle
/// region, the scalar normal equations for the segment–segment one, and Lagrange's identity
/// |ap|²|ab|² - (ap·ab)² for a height. Coordinates up to ±1000 keep every product below 2^120.
mod exact {
    pub type P = [i128; 3];

    fn sub(a: P, b: P) -> P {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    fn dot(a: P, b: P) -> i128 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    fn cross(a: P, b: P) -> P {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    #[derive(Clone, Copy, Debug)]
    pub struct Q {
        pub num: i128,
        pub den: i128,
    }
    impl Q {
        fn int(x: i128) -> Q {
            Q { num: x, den: 1 }
        }
        fn min(self, o: Q) -> Q {
            if o.num * self.den < self.num * o.den {
                o
            } else {
                self
            }
        }
        pub fn sqrt(self) -> f64 {
            (self.num as f64 / self.den as f64).sqrt()
        }
    }

    pub fn point_segment2(p: P, a: P, b: P) -> Q {
        let (ab, ap) = (sub(b, a), sub(p, a));
        let (along, len2) = (dot(ap, ab), dot(ab, ab));
        if len2 == 0 || along <= 0 {
            Q::int(dot(ap, ap))
        } else if along >= len2 {
            let bp = sub(p, b);
            Q::int(dot(bp, bp))
        } else {
            Q {
                num: dot(ap, ap) * len2 - along * along,
                den: len2,
            }
        }
    }

    pub fn point_triangle2(p: P, a: P, b: P, c: P) -> Q {
        let boundary = point_segment2(p, a, b)
            .min(point_segment2(p, b, c))
            .min(point_segment2(p, c, a));
        let n = cross(sub(b, a), sub(c, a));
        let nn = dot(n, n);
        if nn == 0 {
            return boundary;
        }
        let left_of = |x: P, y: P| dot(cross(sub(y, x), sub(p, x)), n) >= 0;
        if left_of(a, b) && left_of(b, c) && left_of(c, a) {
            let h = dot(sub(p, a), n);
            return Q {
                num: h * h,
                den: nn,
            };
        }
        boundary
    }

    pub fn segment_segment2(p1: P, q1: P, p2: P, q2: P) -> Q {
        let ends = point_segment2(p1, p2, q2)
            .min(point_segment2(q1, p2, q2))
            .min(point_segment2(p2, p1, q1))
            .min(point_segment2(q2, p1, q1));
        let (d1, d2, r) = (sub(q1, p1), sub(q2, p2), sub(p1, p2));
        let (a, b, e, c, f) = (
            dot(d1, d1),
            dot(d1, d2),
            dot(d2, d2),
            dot(d1, r),
            dot(d2, r),
        );
        let det = a * e - b * b;
        if det == 0 {
            return ends;
        }
        let (s, t) = (b * f - c * e, a * f - b * c);
        if (0..=det).contains(&s) && (0..=det).contains(&t) {
            let h = dot(r, cross(d1, d2));
            return Q {
                num: h * h,
                den: det,
            };
        }
        ends
    }
}

fn to_f64(p: exact::P, offset: f64) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) + offset
}

/// Checks one integer query against its exact distance at offsets 0, 1e3 and 1e6 (exact in f64,
/// and the distance does not change). Returns the worst error of (oracle, shared), each as a
/// share of its tolerance.
fn check_exact(
    what: &str,
    q: [exact::P; 4],
    want: f64,
    o: fn(&[DVec3; 4]) -> f64,
    s: fn(&[DVec3; 4]) -> f64,
) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for offset in [0.0, 1e3, 1e6] {
        let x = q.map(|p| to_f64(p, offset));
        let (sz, rc) = (size(&x), reach(&x));
        let (dor, dsh) = (o(&x), s(&x));
        let (tol_o, tol_s) = (8.0 * EPS * sz, 8.0 * EPS * sz + 16.0 * EPS * rc);
        assert!(
            (dor - want).abs() <= tol_o,
            "{what} offset {offset:e}: oracle {dor:e}, exact {want:e} at {q:?}"
        );
        assert!(
            (dsh - want).abs() <= tol_s,
            "{what} offset {offset:e}: shared {dsh:e}, exact {want:e} at {q:?}"
        );
        worst.0 = worst
            .0
            .max((dor - want).abs() / tol_o.max(f64::MIN_POSITIVE));
        worst.1 = worst.1.max((dsh - want).abs() / tol_s);
    }
    worst
}

#[test]
fn both_formulations_match_exact_rationals_on_integer_inputs() {
    let mut rng = Rng(0xe_0ac7);
    // Small ranges make the degenerate cases common (points on edges and corners, collinear and
    // coincident vertices, parallel, collinear and crossing segments, zero-length segments).
    for range in [1i64, 2, 8, 1000] {
        let cases = 50_000;
        let mut worst_pt = (0.0f64, 0.0f64);
        let mut worst_ss = (0.0f64, 0.0f64);
        let mut zeros = [0usize; 2];
        for _ in 0..cases {
            let q: [exact::P; 4] =
                std::array::from_fn(|_| std::array::from_fn(|_| rng.int(-range, range) as i128));
            let want = exact::point_triangle2(q[0], q[1], q[2], q[3]).sqrt();
            zeros[0] += (want == 0.0) as usize;
            let w = check_exact("point-triangle", q, want, pt_oracle, pt_shared);
            worst_pt = (worst_pt.0.max(w.0), worst_pt.1.max(w.1));
            let want = exact::segment_segment2(q[0], q[1], q[2], q[3]).sqrt();
            zeros[1] += (want == 0.0) as usize;
            let w = check_exact("segment-segment", q, want, ss_oracle, ss_shared);
            worst_ss = (worst_ss.0.max(w.0), worst_ss.1.max(w.1));
        }
        eprintln!(
            "integers in ±{range}: {cases} cases x 3 offsets; point-triangle ({} at distance 0) worst error oracle {:.3}, shared {:.3} of tolerance; segment-segment ({} at 0) oracle {:.3}, shared {:.3}",
            zeros[0], worst_pt.0, worst_pt.1, zeros[1], worst_ss.0, worst_ss.1
        );
    }
}

/// The named degenerate cases, with their distances worked out by hand. Coordinates are dyadic
/// (the sliver's 2^-30 included), so every offset below is exact in f64.
fn pt_cases() -> Vec<(&'static str, [DVec3; 4], f64)> {
    let v = DVec3::new;
    let (a, b, c) = (v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0), v(0.0, 2.0, 0.0));
    let tiny = (-30f64).exp2();
    let third = |x: f32| (x / 3.0) as f64;
    vec![
        ("at a corner", [b, a, b, c], 0.0),
        ("on an edge", [v(1.0, 0.0, 0.0), a, b, c], 0.0),
        ("on the long edge", [v(1.0, 1.0, 0.0), a, b, c], 0.0),
        ("inside, in the plane", [v(0.5, 0.5, 0.0), a, b, c], 0.0),
        ("above the inside", [v(0.5, 0.5, 3.0), a, b, c], 3.0),
        (
            "in the plane, outside an edge",
            [v(1.0, -2.0, 0.0), a, b, c],
            2.0,
        ),
        (
            "in the plane, outside a corner",
            [v(-3.0, -4.0, 0.0), a, b, c],
            5.0,
        ),
        (
            "in the plane, past the long edge",
            [v(2.0, 2.0, 0.0), a, b, c],
            2f64.sqrt(),
        ),
        ("above, outside an edge", [v(1.0, -3.0, 4.0), a, b, c], 5.0),
        ("above, outside a corner", [v(5.0, 0.0, 4.0), a, b, c], 5.0),
        (
            "collinear, off its segment",
            [v(2.0, 1.0, 0.0), a, v(1.0, 0.0, 0.0), v(3.0, 0.0, 0.0)],
            1.0,
        ),
        (
            "collinear, on its segment",
            [v(2.0, 0.0, 0.0), a, v(1.0, 0.0, 0.0), v(3.0, 0.0, 0.0)],
            0.0,
        ),
        (
            "collinear, past its end",
            [v(4.0, 0.0, 0.0), a, v(1.0, 0.0, 0.0), v(3.0, 0.0, 0.0)],
            1.0,
        ),
        (
            "collinear, above",
            [v(1.5, 0.0, 2.0), a, v(3.0, 0.0, 0.0), v(1.0, 0.0, 0.0)],
            2.0,
        ),
        (
            "two coincident vertices",
            [v(1.0, 1.0, 1.0), a, a, b],
            2f64.sqrt(),
        ),
        (
            "three coincident vertices, on them",
            [
                v(1.0, 1.0, 1.0),
                v(1.0, 1.0, 1.0),
                v(1.0, 1.0, 1.0),
                v(1.0, 1.0, 1.0),
            ],
            0.0,
        ),
        (
            "three coincident vertices, away",
            [
                v(2.0, 3.0, 3.0),
                v(1.0, 1.0, 1.0),
                v(1.0, 1.0, 1.0),
                v(1.0, 1.0, 1.0),
            ],
            3.0,
        ),
        (
            "needle, above",
            [v(0.5, 0.0, 1.0), a, v(1.0, 0.0, 0.0), v(1.0, tiny, 0.0)],
            1.0,
        ),
        (
            "needle, on it",
            [v(0.5, 0.0, 0.0), a, v(1.0, 0.0, 0.0), v(1.0, tiny, 0.0)],
            0.0,
        ),
        (
            "cap, inside",
            [v(1.0, 0.5 * tiny, 0.0), a, b, v(1.0, tiny, 0.0)],
            0.0,
        ),
        (
            "cap, above",
            [v(1.0, 0.5 * tiny, 1.0), a, b, v(1.0, tiny, 0.0)],
            1.0,
        ),
        (
            // tests/failure_modes.rs regression_proptest_vertex_on_collinear_triangle.
            "f32 thirds: vertex on a collinear triangle's vertex",
            [
                v(third(2.0), third(1.0), third(2.0)),
                v(1.0, third(2.0), third(1.0)),
                v(third(2.0), third(1.0), third(2.0)),
                v(third(1.0), 0.0, 1.0),
            ],
            0.0,
        ),
    ]
}

fn ss_cases() -> Vec<(&'static str, [DVec3; 4], f64)> {
    let v = DVec3::new;
    let x = |a: f64| v(a, 0.0, 0.0);
    let tiny = (-30f64).exp2();
    vec![
        (
            "crossing",
            [x(-1.0), x(1.0), v(0.0, -1.0, 0.0), v(0.0, 1.0, 0.0)],
            0.0,
        ),
        (
            "skew, 1 apart",
            [x(-1.0), x(1.0), v(0.0, -1.0, 1.0), v(0.0, 1.0, 1.0)],
            1.0,
        ),
        (
            "T: an endpoint inside the other",
            [x(-1.0), x(1.0), x(0.0), v(0.0, 1.0, 0.0)],
            0.0,
        ),
        (
            "sharing an endpoint position",
            [x(0.0), x(1.0), x(1.0), v(2.0, 1.0, 0.0)],
            0.0,
        ),
        (
            "parallel, overlapping",
            [x(0.0), x(2.0), v(1.0, 1.0, 0.0), v(3.0, 1.0, 0.0)],
            1.0,
        ),
        (
            "parallel, apart",
            [x(0.0), x(1.0), v(3.0, 1.0, 0.0), v(4.0, 1.0, 0.0)],
            5f64.sqrt(),
        ),
        (
            "antiparallel, overlapping",
            [x(0.0), x(2.0), v(3.0, 0.0, 2.0), v(1.0, 0.0, 2.0)],
            2.0,
        ),
        (
            "collinear, overlapping",
            [x(0.0), x(2.0), x(1.0), x(3.0)],
            0.0,
        ),
        (
            "collinear, opposite, overlapping",
            [x(0.0), x(2.0), x(3.0), x(1.0)],
            0.0,
        ),
        ("collinear, apart", [x(0.0), x(1.0), x(3.0), x(5.0)], 2.0),
        ("identical", [x(0.0), x(1.0), x(0.0), x(1.0)], 0.0),
        ("reversed", [x(0.0), x(1.0), x(1.0), x(0.0)], 0.0),
        (
            "first of zero length",
            [v(1.0, 1.0, 1.0), v(1.0, 1.0, 1.0), x(0.0), x(2.0)],
            2f64.sqrt(),
        ),
        (
            "zero length, on the other",
            [x(1.0), x(1.0), x(0.0), x(2.0)],
            0.0,
        ),
        (
            "both of zero length",
            [x(0.0), x(0.0), v(3.0, 4.0, 0.0), v(3.0, 4.0, 0.0)],
            5.0,
        ),
        (
            "nearly parallel, crossing",
            [x(-1.0), x(1.0), v(-1.0, -tiny, 0.0), v(1.0, tiny, 0.0)],
            0.0,
        ),
        (
            "nearly parallel, 1 apart",
            [x(-1.0), x(1.0), v(-1.0, -tiny, 1.0), v(1.0, tiny, 1.0)],
            1.0,
        ),
        (
            "closest at two endpoints",
            [x(0.0), x(1.0), v(2.0, 1.0, 1.0), v(2.0, 3.0, 1.0)],
            3f64.sqrt(),
        ),
    ]
}

/// A fixed rotation (unit quaternion, not axis-aligned).
fn rotate(p: DVec3) -> DVec3 {
    glam::DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7) * p
}

/// The oracle must get each case right to a few ulps; the shared body too, up to the
/// conditioning allowance of the random comparison (16 · min(ε / σ, σ) · size), and the cases
/// that need that allowance are printed.
fn check_named(
    what: &str,
    cases: Vec<(&'static str, [DVec3; 4], f64)>,
    o: fn(&[DVec3; 4]) -> f64,
    s: fn(&[DVec3; 4]) -> f64,
    sigma: fn(&[DVec3; 4]) -> f64,
) {
    let mut conditioned = vec![];
    for (name, q, want) in cases {
        for offset in [0.0, 1e3, 1e6] {
            for rotated in [false, true] {
                let x = q.map(|p| {
                    let p = if rotated { rotate(p) } else { p };
                    p + DVec3::new(offset, -0.5 * offset, 2.0 * offset)
                });
                let sz = size(&x);
                // Exact inputs: a few ulps of the size. Rotated ones are rounded by the rotation
                // and by adding the offset, which moves them by about ε·(size + |offset|).
                let tol_o = if rotated {
                    1e-12 * sz + 4.0 * EPS * reach(&x)
                } else {
                    8.0 * EPS * sz
                };
                let tol_s = tol_o + 16.0 * EPS * reach(&x);
                let sg = sigma(&x);
                let allowance = 16.0 * (EPS / sg).min(sg) * sz;
                let (dor, dsh) = (o(&x), s(&x));
                let at = format!("{what} '{name}' offset {offset:e} rotated {rotated}");
                assert!(
                    (dor - want).abs() <= tol_o,
                    "{at}: oracle {dor:e}, want {want:e}"
                );
                assert!(
                    (dsh - want).abs() <= tol_s + allowance,
                    "{at}: shared {dsh:e}, want {want:e}"
                );
                if (dsh - want).abs() > tol_s {
                    conditioned.push(format!("{at} (shared {dsh:e}, want {want:e}, σ {sg:.1e})"));
                }
            }
        }
    }
    eprintln!(
        "{what}: the shared body needs the conditioning allowance on {} case(s){}{}",
        conditioned.len(),
        if conditioned.is_empty() { "" } else { ":\n  " },
        conditioned.join("\n  ")
    );
}

#[test]
fn both_formulations_get_the_degenerate_cases_right() {
    check_named("point-triangle", pt_cases(), pt_oracle, pt_shared, sigma_pt);
    check_named(
        "segment-segment",
        ss_cases(),
        ss_oracle,
        ss_shared,
        sigma_ss,
    );
}

#[test]
fn the_oracle_sees_what_its_own_formulation_says() {
    // vf_distance / ee_distance (what brute_force::contacts and the validators measure with)
    // are the independent formulation, not the shared body.
    use selvedge::cpu::brute_force::{ee_distance, vf_distance};
    let mut rng = Rng(7);
    for _ in 0..1000 {
        let p: Vec<DVec3> = (0..4).map(|_| rng.point()).collect();
        let q = [p[0], p[1], p[2], p[3]];
        assert_eq!(vf_distance(&p, 0, [1, 2, 3]), pt_oracle(&q));
        assert_eq!(ee_distance(&p, [0, 1], [2, 3]), ss_oracle(&q));
    }
}

/// The f32 body the GPU runs (its CPU mirror) against the oracle on slivers stored in f32,
/// each with a point hovering over its interior: within the borderline band the validators
/// use (64 ε_f32 · the largest |coordinate|, `validate::band` with h = 0), so a contact the
/// oracle calls sure is never missed. The body before `plane_weights` (weights from cross
/// products of the edges) failed it at case 116: 2.26e-5 against the oracle's 1.33e-6, band
/// 9.6e-6.
#[test]
fn the_f32_body_stays_within_the_band_on_slivers() {
    use selvedge::cpu::narrow_phase::f32x;
    let mut rng = Rng(0x5_11e4);
    let mut worst = (0.0f64, String::new());
    for i in 0..200_000 {
        let (a, u, w) = (rng.point() * 2.0 - 1.0, rng.dir(), rng.dir());
        let w = (w - u * u.dot(w)).normalize();
        let len = rng.range(0.2, 1.5);
        let width = len * rng.pow10(-6.0, -2.0);
        let b = a + u * len;
        // A needle (c beside b) or a cap (c beside a point inside ab).
        let c = a
            + u * (len
                * if i % 2 == 0 {
                    1.0
                } else {
                    rng.range(0.05, 0.95)
                })
            + w * width;
        let [a, b, c] = [a, b, c].map(|p| p.as_vec3().as_dvec3());
        let (s, t) = (rng.unit(), rng.unit());
        let (s, t) = if s + t > 1.0 {
            (1.0 - s, 1.0 - t)
        } else {
            (s, t)
        };
        let k = len * rng.pow10(-7.0, -2.0) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        let p = (a + (b - a) * s + (c - a) * t + u.cross(w) * k)
            .as_vec3()
            .as_dvec3();
        let q = [p, a, b, c];
        let band = 64.0 * f32::EPSILON as f64 * reach(&q);
        let dor = pt_oracle(&q);
        let d32 = (f32x::point_triangle(p.as_vec3(), a.as_vec3(), b.as_vec3(), c.as_vec3()).0
            as f64)
            .sqrt();
        let ratio = (d32 - dor).abs() / band;
        assert!(
            ratio <= 1.0,
            "case {i}: oracle {dor:e}, f32 body {d32:e}, band {band:e} at {q:?}"
        );
        if ratio > worst.0 {
            worst = (ratio, format!("oracle {dor:e}, f32 {d32:e}"));
        }
    }
    eprintln!(
        "f32 slivers: 200000 cases, worst |Δ| = {:.3} of the band ({})",
        worst.0, worst.1
    );
}
