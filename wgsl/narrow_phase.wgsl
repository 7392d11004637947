// narrow_phase: vertex-face and edge-edge distance tests on the candidate triangle pairs.
// `prepare` (one thread): indirect dispatch size from the pair count (clamped to capacity),
//   folded into 2-D so more than 65535 workgroups fit.
// `main` (one thread per pair): tests the features each triangle owns (see r_triangle) against
//   the other triangle: owned vertices against the other face, owned edges against the other's
//   owned edges. A contact is kept when its squared distance is <= h^2; its record keeps the
//   distance and the closest-point parameters. Counters keep counting past capacity. A pair
//   whose triangles share a vertex gets ADJACENT_BIT here, not in traverse (see there).
//   Records are staged in workgroup memory and reserved once per workgroup and list, then copied
//   out together: dense scenes have more contacts than pairs, and a global atomic per contact
//   on two counters serialises them. A contact that finds the stage full takes its own global
//   slot, as before, so nothing depends on the stage's size but speed.
// Distances: wgsl/shared/geometry.wgsl. Mirrored line by line in src/cpu/narrow_phase.rs.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> positions: array<f32>;
@group(0) @binding(2) var<storage, read> triangles: array<u32>;
@group(0) @binding(3) var<storage, read> owned: array<u32>;
@group(0) @binding(4) var<storage, read_write> pairs: array<vec2<u32>>;
@group(0) @binding(5) var<storage, read_write> counters: array<atomic<u32>>;
// The lists as words: VF_WORDS per VertexFace, EE_WORDS per EdgeEdge (see `flush`).
@group(0) @binding(6) var<storage, read_write> vf: array<u32>;
@group(0) @binding(7) var<storage, read_write> ee: array<u32>;
@group(0) @binding(8) var<storage, read_write> args: array<u32>;
@group(0) @binding(9) var<storage, read> tri_edges: array<u32>;

const WG: u32 = 256u;
const MAX_X: u32 = 65535u;

// counters[c] += n, flagging a wrap past 2^32 - 1 so a count is never silently small. Returns
// the old value, the first slot reserved. (Here, not in shared/types.wgsl: it names `counters`.)
fn count_add(c: u32, n: u32, flag: u32) -> u32 {
    let old = atomicAdd(&counters[c], n);
    if (old > 0xffffffffu - n) {
        atomicOr(&counters[C_FLAGS], flag);
    }
    return old;
}

@compute @workgroup_size(1)
fn prepare() {
    let n = min(atomicLoad(&counters[C_PAIRS]), params.cap_pairs);
    let groups = (n + WG - 1u) / WG;
    let x = min(groups, MAX_X);
    args[0] = x;
    args[1] = select(0u, (groups + MAX_X - 1u) / MAX_X, groups > 0u);
    args[2] = 1u;
}

fn vertex(i: u32) -> vec3<f32> {
    let o = params.pos_offset + i * params.pos_stride;
    return vec3<f32>(positions[o], positions[o + 1u], positions[o + 2u]);
}

// Sized for dense cloth (Newton's sheets: ~0.35 VF and ~0.9 EE contacts per pair) within
// WebGPU's default 16 KiB of workgroup storage: 192 * 24 + 320 * 32 bytes, shared by 256
// threads. With 64 threads a stage of 11 KiB bounded an SM to ~40 resident warps; 128 and then
// 256 took Newton's 260k sheets' narrow phase from 2.46 to 1.56 ms (H200) and 1.57 to 1.35 ms
// (H100): benches/results/nvidia-h200/ab_narrow_wg128.txt, nvidia-h100/ab_narrow_wg256.txt.
const STAGE_VF: u32 = 192u;
const STAGE_EE: u32 = 320u;
// Staged as words, so that `flush` copies them out a word per thread: a warp then stores 128
// contiguous bytes at a time, where a thread per record stored each field 24 or 32 bytes
// apart (32 transactions per store, six or eight stores per record).
const VF_WORDS: u32 = 6u;
const EE_WORDS: u32 = 8u;
var<workgroup> staged_vf: array<u32, STAGE_VF * VF_WORDS>;
var<workgroup> staged_ee: array<u32, STAGE_EE * EE_WORDS>;
var<workgroup> n_vf: atomic<u32>;
var<workgroup> n_ee: atomic<u32>;
var<workgroup> base_vf: u32;
var<workgroup> base_ee: u32;

// The words of a VertexFace (v, f, dist, b0, b1, b2) and of an EdgeEdge (a0, a1, b0, b1,
// dist, s, t, edge): shared/types.wgsl's layouts.
fn vf_words(v: u32, f: u32, r: vec4<f32>) -> array<u32, VF_WORDS> {
    return array<u32, VF_WORDS>(v, f, bitcast<u32>(sqrt(r.x)), bitcast<u32>(r.y),
        bitcast<u32>(r.z), bitcast<u32>(r.w));
}

fn emit_vf(v: u32, f: u32, r: vec4<f32>) {
    let rec = vf_words(v, f, r);
    let k = atomicAdd(&n_vf, 1u);
    if (k < STAGE_VF) {
        for (var w = 0u; w < VF_WORDS; w++) {
            staged_vf[VF_WORDS * k + w] = rec[w];
        }
        return;
    }
    let slot = count_add(C_VF, 1u, FLAG_WRAPPED);
    if (slot < params.cap_vf) {
        for (var w = 0u; w < VF_WORDS; w++) {
            vf[VF_WORDS * slot + w] = rec[w];
        }
    }
}

// `ids`: the two edges' ids; the record keeps the lower edge's (canonical_order's key).
fn emit_ee(a0: u32, a1: u32, b0: u32, b1: u32, ids: vec2<u32>, r: vec3<f32>) {
    let c = canonical_edges(a0, a1, b0, b1, r.yz);
    // The edges share no vertex, so the pair was swapped iff a's low end moved.
    let edge = select(ids.x, ids.y, c.e.x != min(a0, a1));
    let rec = array<u32, EE_WORDS>(c.e.x, c.e.y, c.e.z, c.e.w, bitcast<u32>(sqrt(r.x)),
        bitcast<u32>(c.st.x), bitcast<u32>(c.st.y), edge);
    let k = atomicAdd(&n_ee, 1u);
    if (k < STAGE_EE) {
        for (var w = 0u; w < EE_WORDS; w++) {
            staged_ee[EE_WORDS * k + w] = rec[w];
        }
        return;
    }
    let slot = count_add(C_EE, 1u, FLAG_WRAPPED);
    if (slot < params.cap_ee) {
        for (var w = 0u; w < EE_WORDS; w++) {
            ee[EE_WORDS * slot + w] = rec[w];
        }
    }
}

// Reserves the staged records' slots (one thread) and copies them out (all threads).
fn flush(lid: u32) {
    workgroupBarrier();
    let tv = min(atomicLoad(&n_vf), STAGE_VF);
    let te = min(atomicLoad(&n_ee), STAGE_EE);
    if (lid == 0u) {
        if (tv > 0u) {
            base_vf = count_add(C_VF, tv, FLAG_WRAPPED);
        }
        if (te > 0u) {
            base_ee = count_add(C_EE, te, FLAG_WRAPPED);
        }
    }
    workgroupBarrier();
    // The records that fit (counters keep counting past capacity), a word per thread.
    let nv = select(0u, min(tv, params.cap_vf - base_vf), tv > 0u && base_vf < params.cap_vf);
    let ne = select(0u, min(te, params.cap_ee - base_ee), te > 0u && base_ee < params.cap_ee);
    for (var w = lid; w < VF_WORDS * nv; w += WG) {
        vf[VF_WORDS * base_vf + w] = staged_vf[w];
    }
    for (var w = lid; w < EE_WORDS * ne; w += WG) {
        ee[EE_WORDS * base_ee + w] = staged_ee[w];
    }
}

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_workgroup(wid, nwg) * WG + lid.x;
    if (i < min(atomicLoad(&counters[C_PAIRS]), params.cap_pairs)) {
        test_pair(i);
    }
    flush(lid.x);
}

// The feature tests a pair needs, as bit masks built first and then walked bit by bit: a warp
// runs as many iterations of each walk as its busiest lane has bits (owned features are ~1.5
// of a triangle's six), where loops over all 3 + 3 vertices and 3 x 3 edge pairs ran each
// distance test whenever any lane owned that feature. A walked bit picks its vertex by `select`
// (`corner`), not by indexing the arrays with it: an index known only at run time can move a
// function's arrays out of registers into local memory, where unrolled loops index constants.
fn corner(p: array<vec3<f32>, 3>, s: u32) -> vec3<f32> {
    return select(select(p[0], p[1], s == 1u), p[2], s == 2u);
}

fn corner_id(t: array<u32, 3>, s: u32) -> u32 {
    return select(select(t[0], t[1], s == 1u), t[2], s == 2u);
}

fn test_pair(i: u32) {
    let pr = pairs[i];
    let fa = pr.x;
    let fb = pr.y & ~ADJACENT_BIT;
    var ia = array<u32, 3>(triangles[3u * fa], triangles[3u * fa + 1u], triangles[3u * fa + 2u]);
    var ib = array<u32, 3>(triangles[3u * fb], triangles[3u * fb + 1u], triangles[3u * fb + 2u]);
    var pa = array<vec3<f32>, 3>(vertex(ia[0]), vertex(ia[1]), vertex(ia[2]));
    var pb = array<vec3<f32>, 3>(vertex(ib[0]), vertex(ib[1]), vertex(ib[2]));
    if (contains(ib, ia[0]) || contains(ib, ia[1]) || contains(ib, ia[2])) {
        pairs[i].y = pr.y | ADJACENT_BIT;
    }
    let ma = owned[fa];
    let mb = owned[fb];
    let h2 = params.h2;
    // Bits 0..2: a's owned vertex s against face b; 3..5: b's vertex s against face a.
    var vf_mask = 0u;
    // Bit 3 s + u: a's owned edge s against b's owned edge u (no shared vertex).
    var ee_mask = 0u;
    for (var s = 0u; s < 3u; s++) {
        if ((ma & (1u << s)) != 0u && !contains(ib, ia[s])) {
            vf_mask |= 1u << s;
        }
        if ((mb & (1u << s)) != 0u && !contains(ia, ib[s])) {
            vf_mask |= 8u << s;
        }
        if ((ma & (8u << s)) == 0u) {
            continue;
        }
        let a0 = ia[s];
        let a1 = ia[(s + 1u) % 3u];
        for (var u = 0u; u < 3u; u++) {
            let b0 = ib[u];
            let b1 = ib[(u + 1u) % 3u];
            if ((mb & (8u << u)) != 0u && a0 != b0 && a0 != b1 && a1 != b0 && a1 != b1) {
                ee_mask |= 1u << (3u * s + u);
            }
        }
    }
    for (var m = vf_mask; m != 0u; m &= m - 1u) {
        let bit = countTrailingZeros(m);
        let s = bit % 3u;
        if (bit < 3u) {
            let r = point_triangle(corner(pa, s), pb[0], pb[1], pb[2]);
            if (r.x <= h2) {
                emit_vf(corner_id(ia, s), fb, r);
            }
        } else {
            let r = point_triangle(corner(pb, s), pa[0], pa[1], pa[2]);
            if (r.x <= h2) {
                emit_vf(corner_id(ib, s), fa, r);
            }
        }
    }
    for (var m = ee_mask; m != 0u; m &= m - 1u) {
        let bit = countTrailingZeros(m);
        let s = bit / 3u;
        let u = bit % 3u;
        let s1 = (s + 1u) % 3u;
        let u1 = (u + 1u) % 3u;
        let r = segment_segment(corner(pa, s), corner(pa, s1), corner(pb, u), corner(pb, u1));
        if (r.x <= h2) {
            emit_ee(corner_id(ia, s), corner_id(ia, s1), corner_id(ib, u), corner_id(ib, u1),
                vec2<u32>(tri_edges[3u * fa + s], tri_edges[3u * fb + u]), r);
        }
    }
}
