// ccd: continuous vertex-face and edge-edge tests on the candidate triangle pairs, from the start
// positions (t = 0) to the end positions (t = 1) of a step; refit built the tree on swept boxes.
// `main` (one thread per pair, on narrow_phase's indirect grid): the features each triangle owns
//   (see r_triangle) against the other triangle's, as in narrow_phase; for each feature pair the
//   earliest t in [0, 1] at which they may be within h. Records keep counting past capacity.
// Method (README, "CCD"): earliest-first bisection of [0, 1] into dyadic intervals
//   [k 2^-d, (k + 1) 2^-d], walked without a stack. Motion is linear, so within an interval
//   every point of a feature lies in the convex hull of its vertices' positions at the interval's
//   two ends; the features are more than h apart throughout when, along some axis n, the two
//   hulls' projections are more than h |n| + margin |n|_1 apart. margin = CCD_REL (M + h), M
//   the largest |coordinate| of the pair's eight positions, bounds every f32 rounding of the
//   interpolation and the projections: an excluded interval holds no contact. Axes: x, y, z, the
//   closest-point direction and the face normal (VF) or edge cross product (EE) at the
//   interval's middle. An interval no axis excludes is halved; at depth CCD_DEPTH, or after
//   CCD_EVALS tests, the earliest interval left is reported with its start as t. So: never a
//   miss, t never after the time of impact, false positives only within the margin (or the
//   budget). Loops: at most 15 feature pairs x CCD_EVALS iterations per thread.
// Mirrored line by line in src/cpu/ccd.rs (keep the two in sync).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> positions: array<f32>;
@group(0) @binding(2) var<storage, read> end_positions: array<f32>;
@group(0) @binding(3) var<storage, read> triangles: array<u32>;
@group(0) @binding(4) var<storage, read> owned: array<u32>;
@group(0) @binding(5) var<storage, read> pairs: array<vec2<u32>>;
@group(0) @binding(6) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read_write> vf_ccd: array<VertexFaceCcd>;
@group(0) @binding(8) var<storage, read_write> ee_ccd: array<EdgeEdgeCcd>;

const WG: u32 = 64u;
// Bisection depth: t is resolved to 2^-20 (about 1e-6).
const CCD_DEPTH: u32 = 20u;
// Interval tests per feature pair before the earliest interval left is reported.
const CCD_EVALS: u32 = 256u;
// 2^-18 = 64 f32 ulps (keep in sync with types::CCD_REL).
const CCD_REL: f32 = 3.814697265625e-6;
// 2^-20: rounds |a| up past the rounding of its dot product and square root.
const NORM_UP: f32 = 9.5367431640625e-7;

fn count_add(c: u32, n: u32, flag: u32) -> u32 {
    let old = atomicAdd(&counters[c], n);
    if (old > 0xffffffffu - n) {
        atomicOr(&counters[C_FLAGS], flag);
    }
    return old;
}

fn start_vertex(i: u32) -> vec3<f32> {
    let o = params.pos_offset + i * params.pos_stride;
    return vec3<f32>(positions[o], positions[o + 1u], positions[o + 2u]);
}

fn end_vertex(i: u32) -> vec3<f32> {
    let o = params.end_offset + i * params.pos_stride;
    return vec3<f32>(end_positions[o], end_positions[o + 1u], end_positions[o + 2u]);
}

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
fn impact(s: Quad, e: Quad, vf: bool) -> f32 {
    let h = 2.0 * params.half_h;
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

fn vf_quad(p: vec3<f32>, f: array<vec3<f32>, 3>) -> Quad {
    return Quad(p, f[0], f[1], f[2]);
}

fn test_vf(v: u32, f: u32, s: Quad, e: Quad) {
    let t = impact(s, e, true);
    if (t < 0.0) {
        return;
    }
    let m = lerp_quad(s, e, t);
    let r = point_triangle(m.p0, m.p1, m.p2, m.p3);
    let slot = count_add(C_VF_CCD, 1u, FLAG_WRAPPED);
    if (slot < params.cap_ccd) {
        vf_ccd[slot] = VertexFaceCcd(v, f, t, r.y, r.z, r.w);
    }
}

fn test_ee(a0: u32, a1: u32, b0: u32, b1: u32, s: Quad, e: Quad) {
    let t = impact(s, e, false);
    if (t < 0.0) {
        return;
    }
    let m = lerp_quad(s, e, t);
    let r = segment_segment(m.p0, m.p1, m.p2, m.p3);
    let c = canonical_edges(a0, a1, b0, b1, r.yz);
    let slot = count_add(C_EE_CCD, 1u, FLAG_WRAPPED);
    if (slot < params.cap_ccd) {
        ee_ccd[slot] = EdgeEdgeCcd(c.e.x, c.e.y, c.e.z, c.e.w, t, c.st.x, c.st.y, 0u);
    }
}

@compute @workgroup_size(64)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_workgroup(wid, nwg) * WG + lid.x;
    if (i >= min(atomicLoad(&counters[C_PAIRS]), params.cap_pairs)) {
        return;
    }
    let pr = pairs[i];
    let fa = pr.x;
    let fb = pr.y & ~ADJACENT_BIT;
    var ia = array<u32, 3>(triangles[3u * fa], triangles[3u * fa + 1u], triangles[3u * fa + 2u]);
    var ib = array<u32, 3>(triangles[3u * fb], triangles[3u * fb + 1u], triangles[3u * fb + 2u]);
    var sa = array<vec3<f32>, 3>(start_vertex(ia[0]), start_vertex(ia[1]), start_vertex(ia[2]));
    var sb = array<vec3<f32>, 3>(start_vertex(ib[0]), start_vertex(ib[1]), start_vertex(ib[2]));
    var ea = array<vec3<f32>, 3>(end_vertex(ia[0]), end_vertex(ia[1]), end_vertex(ia[2]));
    var eb = array<vec3<f32>, 3>(end_vertex(ib[0]), end_vertex(ib[1]), end_vertex(ib[2]));
    let ma = owned[fa];
    let mb = owned[fb];
    for (var s = 0u; s < 3u; s++) {
        if ((ma & (1u << s)) != 0u && !contains(ib, ia[s])) {
            test_vf(ia[s], fb, vf_quad(sa[s], sb), vf_quad(ea[s], eb));
        }
        if ((mb & (1u << s)) != 0u && !contains(ia, ib[s])) {
            test_vf(ib[s], fa, vf_quad(sb[s], sa), vf_quad(eb[s], ea));
        }
    }
    for (var s = 0u; s < 3u; s++) {
        if ((ma & (8u << s)) == 0u) {
            continue;
        }
        let s1 = (s + 1u) % 3u;
        let a0 = ia[s];
        let a1 = ia[s1];
        for (var u = 0u; u < 3u; u++) {
            if ((mb & (8u << u)) == 0u) {
                continue;
            }
            let u1 = (u + 1u) % 3u;
            let b0 = ib[u];
            let b1 = ib[u1];
            if (a0 == b0 || a0 == b1 || a1 == b0 || a1 == b1) {
                continue;
            }
            test_ee(a0, a1, b0, b1, Quad(sa[s], sa[s1], sb[u], sb[u1]),
                    Quad(ea[s], ea[s1], eb[u], eb[u1]));
        }
    }
}
