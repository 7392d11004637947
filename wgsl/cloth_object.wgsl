// cloth_object: contacts between the cloth and one obstacle (dispatched once per obstacle, all
// obstacles appending to the same lists). Each mesh has its own tree; no obstacle self pairs and
// no obstacle-obstacle pairs exist by construction.
// `traverse` (one thread per cloth leaf): depth-first descent of the obstacle's tree (no rank
//   skip: the trees differ, so every overlapping (cloth triangle, obstacle triangle) pair is
//   found once, by its cloth leaf). Writes ObjectPair records, counting past cap_pairs.
// `prepare` (one thread): this obstacle's pair range [start, end) (start: the previous
//   obstacle's end) and the indirect grid of `narrow_phase` over it, at args[4 * (obstacle + 1)]
//   (args[0..3] is cloth_object_order's).
// `narrow_phase` (one thread per pair of the range): the self narrow phase's tests with the same
//   h^2 and f32 distance functions (shared/geometry.wgsl), on the features each side owns (both
//   meshes' R-triangle ownership), so each contact is produced by exactly one pair.
// Mirrored in src/cpu/cloth_object.rs (keep the two in sync).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> object: ObjectParams;
@group(0) @binding(2) var<storage, read> nodes: array<Node>;
@group(0) @binding(3) var<storage, read> obstacle_nodes: array<Node>;
@group(0) @binding(4) var<storage, read> triangles: array<u32>;
@group(0) @binding(5) var<storage, read> obstacle_triangles: array<u32>;
@group(0) @binding(6) var<storage, read> owned: array<u32>;
@group(0) @binding(7) var<storage, read> obstacle_owned: array<u32>;
@group(0) @binding(8) var<storage, read_write> pairs: array<ObjectPair>;
@group(0) @binding(9) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(10) var<storage, read_write> args: array<u32>;
@group(0) @binding(11) var<storage, read_write> ranges: array<vec2<u32>>;
@group(0) @binding(12) var<storage, read> positions: array<f32>;
@group(0) @binding(13) var<storage, read> obstacle_positions: array<f32>;
@group(0) @binding(14) var<storage, read> pair_list: array<ObjectPair>;
@group(0) @binding(15) var<storage, read> pair_ranges: array<vec2<u32>>;
@group(0) @binding(16) var<storage, read_write> ovf: array<ObstacleVertexFace>;
@group(0) @binding(17) var<storage, read_write> ofv: array<ObstacleFaceVertex>;
@group(0) @binding(18) var<storage, read_write> oee: array<ObstacleEdgeEdge>;

const STACK: u32 = 32u;
const WG: u32 = 64u;
const MAX_X: u32 = 65535u;

// counters[c] += n, flagging a wrap past 2^32 - 1 so a count is never silently small.
fn count_add(c: u32, n: u32) -> u32 {
    let old = atomicAdd(&counters[c], n);
    if (old > 0xffffffffu - n) {
        atomicOr(&counters[C_FLAGS], FLAG_WRAPPED);
    }
    return old;
}

fn overlaps(a_lo: vec3<f32>, a_hi: vec3<f32>, b_lo: vec3<f32>, b_hi: vec3<f32>) -> bool {
    return all(a_lo <= b_hi) && all(b_lo <= a_hi);
}

@compute @workgroup_size(64)
fn traverse(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_workgroup(wid, nwg) * WG + lid.x;
    let k = params.num_tris;
    let ko = object.num_tris;
    if (i >= k || ko == 0u) {
        return;
    }
    let me = nodes[k - 1u + i];
    let ct = me.tri;
    let cv = vec4<u32>(triangles[3u * ct], triangles[3u * ct + 1u], triangles[3u * ct + 2u], 0u);
    var stack: array<u32, STACK>;
    var sp = 0u;
    var n = 0u;
    var finished = false;  // see FLAG_LOOP_CUT in traverse
    loop {
        let nd = obstacle_nodes[n];
        if (overlaps(nd.lo, nd.hi, me.lo, me.hi)) {
            if (n + 1u < ko) {
                stack[sp] = 2u * n + 2u;
                sp += 1u;
                n = 2u * n + 1u;
                continue;
            }
            let ot = nd.tri;
            let ov = vec4<u32>(obstacle_triangles[3u * ot], obstacle_triangles[3u * ot + 1u],
                obstacle_triangles[3u * ot + 2u], 0u);
            let masks = owned[ct] | (obstacle_owned[ot] << 8u);
            let slot = count_add(C_OPAIRS, 1u);
            if (slot < object.cap_pairs) {
                pairs[slot] = ObjectPair(vec4<u32>(ct, ot, masks, 0u), cv, ov);
            }
        }
        if (sp == 0u) {
            finished = true;
            break;
        }
        sp -= 1u;
        n = stack[sp];
    }
    if (!finished) {
        atomicOr(&counters[C_FLAGS], FLAG_LOOP_CUT);
    }
}

@compute @workgroup_size(1)
fn prepare() {
    let o = object.obstacle;
    let start = select(0u, ranges[max(o, 1u) - 1u].y, o > 0u);
    let end = max(min(atomicLoad(&counters[C_OPAIRS]), object.cap_pairs), start);
    ranges[o] = vec2<u32>(start, end);
    let groups = (end - start + WG - 1u) / WG;
    let x = min(groups, MAX_X);
    let a = 4u * (o + 1u);
    args[a] = x;
    args[a + 1u] = select(0u, (groups + MAX_X - 1u) / MAX_X, groups > 0u);
    args[a + 2u] = 1u;
}

fn cloth_vertex(i: u32) -> vec3<f32> {
    let o = params.pos_offset + i * params.pos_stride;
    return vec3<f32>(positions[o], positions[o + 1u], positions[o + 2u]);
}

fn obstacle_vertex(i: u32) -> vec3<f32> {
    let o = object.pos_offset + i * object.pos_stride;
    return vec3<f32>(obstacle_positions[o], obstacle_positions[o + 1u], obstacle_positions[o + 2u]);
}

@compute @workgroup_size(64)
fn narrow_phase(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let range = pair_ranges[object.obstacle];
    let i = range.x + linear_workgroup(wid, nwg) * WG + lid.x;
    if (i >= range.y) {
        return;
    }
    let pr = pair_list[i];
    let ct = pr.tris.x;
    let ot = pr.tris.y;
    let mc = pr.tris.z & 0xffu;
    let mo = pr.tris.z >> 8u;
    let id = object.obstacle;
    var ic = array<u32, 3>(pr.cloth.x, pr.cloth.y, pr.cloth.z);
    var io = array<u32, 3>(pr.obstacle.x, pr.obstacle.y, pr.obstacle.z);
    var pc = array<vec3<f32>, 3>(cloth_vertex(ic[0]), cloth_vertex(ic[1]), cloth_vertex(ic[2]));
    var po = array<vec3<f32>, 3>(obstacle_vertex(io[0]), obstacle_vertex(io[1]),
        obstacle_vertex(io[2]));
    let h2 = params.h2;
    for (var s = 0u; s < 3u; s++) {
        if ((mc & (1u << s)) != 0u) {
            let r = point_triangle(pc[s], po[0], po[1], po[2]);
            if (r.x <= h2) {
                let slot = count_add(C_OVF, 1u);
                if (slot < object.cap_vf) {
                    ovf[slot] = ObstacleVertexFace(ic[s], id, ot, sqrt(r.x), r.y, r.z, r.w, 0u);
                }
            }
        }
        if ((mo & (1u << s)) != 0u) {
            let r = point_triangle(po[s], pc[0], pc[1], pc[2]);
            if (r.x <= h2) {
                let slot = count_add(C_OFV, 1u);
                if (slot < object.cap_fv) {
                    ofv[slot] = ObstacleFaceVertex(ct, id, io[s], sqrt(r.x), r.y, r.z, r.w, 0u);
                }
            }
        }
    }
    for (var s = 0u; s < 3u; s++) {
        if ((mc & (8u << s)) == 0u) {
            continue;
        }
        let a0 = ic[s];
        let a1 = ic[(s + 1u) % 3u];
        for (var u = 0u; u < 3u; u++) {
            if ((mo & (8u << u)) == 0u) {
                continue;
            }
            let b0 = io[u];
            let b1 = io[(u + 1u) % 3u];
            let r = segment_segment(pc[s], pc[(s + 1u) % 3u], po[u], po[(u + 1u) % 3u]);
            if (r.x <= h2) {
                // Each edge as (low, high); its parameter follows. The cloth edge stays first.
                let ss = select(r.y, 1.0 - r.y, a0 > a1);
                let tt = select(r.z, 1.0 - r.z, b0 > b1);
                let slot = count_add(C_OEE, 1u);
                if (slot < object.cap_ee) {
                    oee[slot] = ObstacleEdgeEdge(min(a0, a1), max(a0, a1), id, min(b0, b1),
                        max(b0, b1), sqrt(r.x), ss, tt);
                }
            }
        }
    }
}
