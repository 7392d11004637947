// The continuous test of one moving feature pair (prepended after geometry.wgsl): `impact`
// takes a vertex-face (p, a, b, c) or edge-edge (p1, q1, p2, q2) pair at the start and the end
// of a step and h, and returns the earliest t at which they may be within h, or -1. Used by the
// ccd stage; an obstacle query can call it as it is. See wgsl/ccd.wgsl's header for the method.
// Mirrored in src/cpu/ccd.rs.

// Bisection depth: t is resolved to 2^-20 (about 1e-6).
const CCD_DEPTH: u32 = 20u;
// Interval tests per feature pair before the earliest interval left is reported.
const CCD_EVALS: u32 = 256u;
// 2^-18 = 64 f32 ulps (keep in sync with types::CCD_REL).
const CCD_REL: f32 = 3.814697265625e-6;
// 2^-20: rounds |a| up past the rounding of its dot product and square root.
const NORM_UP: f32 = 9.5367431640625e-7;

// A feature pair's four vertices at one time: VF = (p, a, b, c), EE = (p1, q1, p2, q2).
struct Quad {
    p0: vec3<f32>,
    p1: vec3<f32>,
    p2: vec3<f32>,
    p3: vec3<f32>,
}

fn lerp_quad(s: Quad, e: Quad, t: f32) -> Quad {
    return Quad(s.p0 + (e.p0 - s.p0) * t, s.p1 + (e.p1 - s.p1) * t,
                s.p2 + (e.p2 - s.p2) * t, s.p3 + (e.p3 - s.p3) * t);
}

fn max_abs(q: Quad) -> f32 {
    let m = max(max(abs(q.p0), abs(q.p1)), max(abs(q.p2), abs(q.p3)));
    return max(max(m.x, m.y), m.z);
}

fn project(q: Quad, n: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(dot(q.p0, n), dot(q.p1, n), dot(q.p2, n), dot(q.p3, n));
}

// Whether the projections at the interval's ends, s and e, of feature A (p0 for VF, p0 and p1
// for EE) and feature B (the rest) are more than `reach` apart.
fn separated(s: vec4<f32>, e: vec4<f32>, vf: bool, reach: f32) -> bool {
    var a_lo = min(s.x, e.x);
    var a_hi = max(s.x, e.x);
    var b_lo = min(min(s.z, e.z), min(s.w, e.w));
    var b_hi = max(max(s.z, e.z), max(s.w, e.w));
    let y_lo = min(s.y, e.y);
    let y_hi = max(s.y, e.y);
    if (vf) {
        b_lo = min(b_lo, y_lo);
        b_hi = max(b_hi, y_hi);
    } else {
        a_lo = min(a_lo, y_lo);
        a_hi = max(a_hi, y_hi);
    }
    return a_lo - b_hi > reach || b_lo - a_hi > reach;
}

// Along n scaled to a largest component of 1 (no underflow in |a|; any axis is a valid one):
// h |a| rounded up, plus the margin times |a|_1, which bounds the projections' rounding.
fn apart_along(q0: Quad, q1: Quad, n: vec3<f32>, vf: bool, h: f32, margin: f32) -> bool {
    let big = max(max(abs(n.x), abs(n.y)), abs(n.z));
    if (!(big > 0.0) || !is_finite_f32(big)) {
        return false;
    }
    let a = n / big;
    let a1 = abs(a.x) + abs(a.y) + abs(a.z);
    let a2 = sqrt(dot(a, a)) * (1.0 + NORM_UP);
    return separated(project(q0, a), project(q1, a), vf, h * a2 + margin * a1);
}

// From the first feature's closest point to the second's, at one time.
fn closest_direction(m: Quad, vf: bool) -> vec3<f32> {
    if (vf) {
        let r = point_triangle(m.p0, m.p1, m.p2, m.p3);
        return m.p0 - (m.p1 * r.y + m.p2 * r.z + m.p3 * r.w);
    }
    let r = segment_segment(m.p0, m.p1, m.p2, m.p3);
    return (m.p0 + (m.p1 - m.p0) * r.y) - (m.p2 + (m.p3 - m.p2) * r.z);
}

fn plane_normal(m: Quad, vf: bool) -> vec3<f32> {
    if (vf) {
        return cross(m.p2 - m.p1, m.p3 - m.p1);
    }
    return cross(m.p1 - m.p0, m.p3 - m.p2);
}

// Whether the features stay more than h apart for all t in [t0, t1] (see the header).
fn excluded(s: Quad, e: Quad, t0: f32, t1: f32, vf: bool, h: f32, margin: f32) -> bool {
    let q0 = lerp_quad(s, e, t0);
    let q1 = lerp_quad(s, e, t1);
    if (apart_along(q0, q1, vec3<f32>(1.0, 0.0, 0.0), vf, h, margin)
        || apart_along(q0, q1, vec3<f32>(0.0, 1.0, 0.0), vf, h, margin)
        || apart_along(q0, q1, vec3<f32>(0.0, 0.0, 1.0), vf, h, margin)) {
        return true;
    }
    let m = lerp_quad(s, e, 0.5 * (t0 + t1));
    return apart_along(q0, q1, closest_direction(m, vf), vf, h, margin)
        || apart_along(q0, q1, plane_normal(m, vf), vf, h, margin);
}

// Earliest t in [0, 1] at which the features may be within h; -1 when they never are.
fn impact(s: Quad, e: Quad, vf: bool, h: f32) -> f32 {
    let margin = CCD_REL * (max(max_abs(s), max_abs(e)) + h);
    // The current interval is [k 2^-d, (k + 1) 2^-d].
    var k = 0u;
    var d = 0u;
    for (var i = 0u; i < CCD_EVALS; i++) {
        let w = ldexp(1.0, -i32(d));
        let t0 = f32(k) * w;
        if (!excluded(s, e, t0, t0 + w, vf, h, margin)) {
            if (d == CCD_DEPTH) {
                return t0;
            }
            // Its earlier half first.
            k = 2u * k;
            d += 1u;
            continue;
        }
        // The next interval in time: k + 1 at depth d, climbing while it is a right half.
        let next = k + 1u;
        if (next == (1u << d)) {
            return -1.0;
        }
        let up = countTrailingZeros(next);
        k = next >> up;
        d -= up;
    }
    // Out of tests: everything before the current interval was excluded.
    return f32(k) * ldexp(1.0, -i32(d));
}
