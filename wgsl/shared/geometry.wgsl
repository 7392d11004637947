// Geometry shared by narrow_phase, ccd and cloth_object (prepended after types.wgsl): distances
// between features with their closest-point parameters, and the canonical form of an edge pair.
// Mirrored in src/cpu/narrow_phase.rs (one body for f32 and f64).

// Parameter of the point of segment [a, b] closest to p.
fn segment_param(p: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> f32 {
    let ab = b - a;
    let l2 = dot(ab, ab);
    if (l2 <= 0.0) {
        return 0.0;
    }
    return clamp(dot(p - a, ab) / l2, 0.0, 1.0);
}

fn dist2(a: vec3<f32>, b: vec3<f32>) -> f32 {
    let d = a - b;
    return dot(d, d);
}

// Squared distance from p to triangle (a, b, c) and the closest point's barycentric weights.
// Candidates: the nearest point of each edge, and the projection onto the plane when it falls
// inside. Every candidate is measured to an actual point of the triangle and the smallest wins.
// The projection is found in a frame on the longest edge (u along it, v across to the third
// vertex), not from cross products of the edges: for a sliver of length L and width w those
// carry rounding of ~eps L^2 against areas of ~L w, the inside test failed and the distance
// fell back to an edge, off by up to ~w^2 / 8d, past the borderline band (tests/oracle.rs
// slivers). In the frame each term's rounding is ~eps times the lengths it multiplies.
fn point_triangle(p: vec3<f32>, a: vec3<f32>, b: vec3<f32>, c: vec3<f32>) -> vec4<f32> {
    let tab = segment_param(p, a, b);
    let tbc = segment_param(p, b, c);
    let tca = segment_param(p, c, a);
    var best = vec4<f32>(dist2(p, a + (b - a) * tab), 1.0 - tab, tab, 0.0);
    let dbc = dist2(p, b + (c - b) * tbc);
    if (dbc < best.x) {
        best = vec4<f32>(dbc, 0.0, 1.0 - tbc, tbc);
    }
    let dca = dist2(p, c + (a - c) * tca);
    if (dca < best.x) {
        best = vec4<f32>(dca, tca, 0.0, 1.0 - tca);
    }
    let w = plane_weights(p, a, b, c);
    if (w.x >= 0.0) {
        let d = dist2(p, a * w.x + b * w.y + c * w.z);
        if (d < best.x) {
            best = vec4<f32>(d, w.x, w.y, w.z);
        }
    }
    return best;
}

// Barycentric weights of p's projection onto the plane of (a, b, c), or (-1, 0, 0) where it
// falls outside or the triangle has no plane. The base (o, o + e) is the longest edge, t the
// vertex opposite; the (u, v) coordinates are kept scaled by |e| and |cp| (no square roots:
// the weights are ratios), and the weights come out for (o, o + e, t), rotated back.
fn plane_weights(p: vec3<f32>, a: vec3<f32>, b: vec3<f32>, c: vec3<f32>) -> vec3<f32> {
    let lab = dist2(a, b);
    let lbc = dist2(b, c);
    let lca = dist2(c, a);
    var rot = 0u;
    var o = a;
    var e = b - a;
    var t = c;
    if (lbc > lab && lbc >= lca) {
        rot = 1u;
        o = b;
        e = c - b;
        t = a;
    } else if (lca > lab && lca > lbc) {
        rot = 2u;
        o = c;
        e = a - c;
        t = b;
    }
    let outside = vec3<f32>(-1.0, 0.0, 0.0);
    let l2 = dot(e, e);
    if (l2 <= 0.0) {
        return outside;
    }
    let inv = 1.0 / l2;
    let tc = t - o;
    let cu = dot(tc, e);
    let cp = tc - e * (cu * inv);
    let cv = dot(cp, cp);
    if (cv <= 0.0) {
        return outside;
    }
    let po = p - o;
    let pu = dot(po, e);
    let pv = dot(po - e * (pu * inv), cp);
    // Twice the areas of (p, o + e, t), (o, p, t), (o, o + e, p) in the (u, v) plane, each
    // times |e| |cp| (u scaled by |e|, v by |cp|).
    let w = vec3<f32>((cu - l2) * pv - cv * (pu - l2), cv * pu - cu * pv, l2 * pv);
    if (any(w < vec3<f32>(0.0))) {
        return outside;
    }
    let r = w / (w.x + w.y + w.z);
    if (rot == 1u) {
        return r.zxy;
    }
    if (rot == 2u) {
        return r.yzx;
    }
    return r;
}

// Squared distance between segments [p1, q1] and [p2, q2] and the parameters (s, t) of the
// closest points. The interior critical point (Ericson, Real-Time Collision Detection 5.1.9)
// competes with the four endpoint-to-segment distances, which keeps (near-)parallel and
// degenerate segments exact to rounding.
fn segment_segment(p1: vec3<f32>, q1: vec3<f32>, p2: vec3<f32>, q2: vec3<f32>) -> vec3<f32> {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = dot(d1, d1);
    let e = dot(d2, d2);
    let f = dot(d2, r);
    var best = vec3<f32>(dist2(p1, p2), 0.0, 0.0);
    if (a > 0.0 && e > 0.0) {
        let b = dot(d1, d2);
        let c = dot(d1, r);
        // |d1 x d2|^2, not a e - b^2: the Gram form cancels to rounding noise for nearly
        // parallel edges and loses the crossing (tests/oracle.rs).
        let n = cross(d1, d2);
        let denom = dot(n, n);
        if (denom > 0.0) {
            let s = clamp(dot(cross(-r, d2), n) / denom, 0.0, 1.0);
            let t = clamp((b * s + f) / e, 0.0, 1.0);
            let s2 = clamp((b * t - c) / a, 0.0, 1.0);
            let d = dist2(p1 + d1 * s2, p2 + d2 * t);
            if (d < best.x) {
                best = vec3<f32>(d, s2, t);
            }
        }
    }
    let t0 = segment_param(p1, p2, q2);
    let d0 = dist2(p1, p2 + d2 * t0);
    if (d0 < best.x) {
        best = vec3<f32>(d0, 0.0, t0);
    }
    let t1 = segment_param(q1, p2, q2);
    let dq = dist2(q1, p2 + d2 * t1);
    if (dq < best.x) {
        best = vec3<f32>(dq, 1.0, t1);
    }
    let s0 = segment_param(p2, p1, q1);
    let dp = dist2(p2, p1 + d1 * s0);
    if (dp < best.x) {
        best = vec3<f32>(dp, s0, 0.0);
    }
    let s1 = segment_param(q2, p1, q1);
    let dr = dist2(q2, p1 + d1 * s1);
    if (dr < best.x) {
        best = vec3<f32>(dr, s1, 1.0);
    }
    return best;
}

// Whether triangle t has vertex v.
fn contains(t: array<u32, 3>, v: u32) -> bool {
    return t[0] == v || t[1] == v || t[2] == v;
}

// An edge pair as records report it: each edge (low, high), the lower edge first; the
// closest-point parameters st follow their edges.
struct EdgePair {
    e: vec4<u32>,
    st: vec2<f32>,
}

fn canonical_edges(a0: u32, a1: u32, b0: u32, b1: u32, st: vec2<f32>) -> EdgePair {
    var ea = vec2<u32>(min(a0, a1), max(a0, a1));
    var eb = vec2<u32>(min(b0, b1), max(b0, b1));
    var s = select(st.x, 1.0 - st.x, a0 > a1);
    var t = select(st.y, 1.0 - st.y, b0 > b1);
    if (eb.x < ea.x || (eb.x == ea.x && eb.y < ea.y)) {
        let e = ea;
        ea = eb;
        eb = e;
        let x = s;
        s = t;
        t = x;
    }
    return EdgePair(vec4<u32>(ea, eb), vec2<f32>(s, t));
}
