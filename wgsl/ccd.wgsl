// ccd: continuous vertex-face and edge-edge tests on the candidate triangle pairs, from the start
// positions (t = 0) to the end positions (t = 1) of a step; refit built the tree on swept boxes.
// `main` (one thread per pair, on narrow_phase's indirect grid): the features each triangle owns
//   (see r_triangle) against the other triangle's, as in narrow_phase; for each feature pair the
//   earliest t in [0, 1] at which they may be within h. Records keep counting past capacity.
// The test itself, `impact`, is in wgsl/shared/impact.wgsl (an obstacle query can call it).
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

const WG: u32 = 256u;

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

fn vf_quad(p: vec3<f32>, f: array<vec3<f32>, 3>) -> Quad {
    return Quad(p, f[0], f[1], f[2]);
}

fn test_vf(v: u32, f: u32, s: Quad, e: Quad) {
    let t = impact(s, e, true, 2.0 * params.half_h);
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
    let t = impact(s, e, false, 2.0 * params.half_h);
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

@compute @workgroup_size(256)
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
