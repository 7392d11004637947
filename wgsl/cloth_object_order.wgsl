// cloth_object_order: the cloth-object lists reordered on the GPU into canonical order
// (vertex_face by (v, obstacle, f), face_vertex by (f, obstacle, v), edge_edge by
// (a0, a1, obstacle, b0, b1)), the way canonical_order orders the self lists: a counting sort
// by the cloth index into the `*_sorted` scratch lists, then every record ranked within its
// segment by the rest of the key and written back, in order, over the narrow phase's lists
// (the outputs). It reuses K + 2V of the cloth's buckets (cleared again after canonical_order)
// and canonical_order's scan entry points over them: V vertex-face buckets (by v), K
// face-vertex buckets (by f), V edge-edge buckets (by a0).
// `prepare` (1 thread): the indirect grid of the other four at args[0..3].
// `count`, `scatter`, `rank`, `check_order`: one thread per record of the three lists end to
// end. `check_order` flags FLAG_UNORDERED (the host then sorts, as for the self lists): where
// a segment is longer than RANK_MAX (copied complete, unordered) or an adapter ends long loops
// early (see canonical_order).
// Dispatched once per frame (bound with obstacle 0's uniform: the capacities are shared); with
// CCD once more over the cloth_object_ccd impact lists, whose records keep their keys in the
// same words (bound with a uniform whose order_counters is C_OVF_CCD and caps cap_ccd: the
// float words are copied as they are).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> object: ObjectParams;
@group(0) @binding(2) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read_write> ovf: array<ObstacleVertexFace>;
@group(0) @binding(4) var<storage, read_write> ofv: array<ObstacleFaceVertex>;
@group(0) @binding(5) var<storage, read_write> oee: array<ObstacleEdgeEdge>;
@group(0) @binding(6) var<storage, read_write> buckets: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read_write> ovf_sorted: array<ObstacleVertexFace>;
@group(0) @binding(8) var<storage, read_write> ofv_sorted: array<ObstacleFaceVertex>;
@group(0) @binding(9) var<storage, read_write> oee_sorted: array<ObstacleEdgeEdge>;
@group(0) @binding(10) var<storage, read_write> args: array<u32>;

const WG: u32 = 256u;
const MAX_X: u32 = 65535u;

// Records of each list this frame (clamped to capacity: past it nothing was written).
fn record_counts() -> vec3<u32> {
    let c = object.order_counters;
    return vec3<u32>(min(atomicLoad(&counters[c]), object.cap_vf),
        min(atomicLoad(&counters[c + 1u]), object.cap_fv),
        min(atomicLoad(&counters[c + 2u]), object.cap_ee));
}

@compute @workgroup_size(1)
fn prepare() {
    let n = record_counts();
    let groups = (n.x + n.y + n.z + WG - 1u) / WG;
    args[0] = min(groups, MAX_X);
    args[1] = select(0u, (groups + MAX_X - 1u) / MAX_X, groups > 0u);
    args[2] = 1u;
}

// Record i of the three lists end to end: (list, index in it, list length).
fn list_of(i: u32, n: vec3<u32>) -> vec3<u32> {
    if (i < n.x) {
        return vec3<u32>(0u, i, n.x);
    }
    if (i < n.x + n.y) {
        return vec3<u32>(1u, i - n.x, n.y);
    }
    return vec3<u32>(2u, i - n.x - n.y, n.z);
}

fn bucket_of(list: u32, j: u32) -> u32 {
    if (list == 0u) {
        return ovf[j].v;
    }
    if (list == 1u) {
        return params.num_verts + ofv[j].f;
    }
    return params.num_verts + params.num_tris + oee[j].a0;
}

fn thread_index(wid: vec3<u32>, nwg: vec3<u32>, lid: vec3<u32>) -> u32 {
    return linear_workgroup(wid, nwg) * WG + lid.x;
}

@compute @workgroup_size(256)
fn count(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = thread_index(wid, nwg, lid);
    let n = record_counts();
    if (i >= n.x + n.y + n.z) {
        return;
    }
    let at = list_of(i, n);
    atomicAdd(&buckets[bucket_of(at.x, at.y)], 1u);
}

@compute @workgroup_size(256)
fn scatter(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = thread_index(wid, nwg, lid);
    let n = record_counts();
    if (i >= n.x + n.y + n.z) {
        return;
    }
    let at = list_of(i, n);
    // Slots are global over the three lists end to end; each list starts at its base.
    let slot = atomicAdd(&buckets[bucket_of(at.x, at.y)], 1u);
    if (at.x == 0u) {
        ovf_sorted[slot] = ovf[at.y];
    } else if (at.x == 1u) {
        ofv_sorted[slot - n.x] = ofv[at.y];
    } else {
        oee_sorted[slot - n.x - n.y] = oee[at.y];
    }
}

// The rest of a scratch record's key (its major key, the cloth index, is its segment's):
// (obstacle, f), (obstacle, v), (a1, obstacle, b0, b1).
fn minor(list: u32, i: u32) -> vec4<u32> {
    if (list == 0u) {
        let r = ovf_sorted[i];
        return vec4<u32>(r.obstacle, r.f, 0u, 0u);
    }
    if (list == 1u) {
        let r = ofv_sorted[i];
        return vec4<u32>(r.obstacle, r.v, 0u, 0u);
    }
    let r = oee_sorted[i];
    return vec4<u32>(r.a1, r.obstacle, r.b0, r.b1);
}

// Whether key a sorts before key b (lexicographic; no loop: rank's loop runs once per record
// of the segment, and adapters that cut long loops count the iterations of inner ones too).
fn before(a: vec4<u32>, b: vec4<u32>) -> bool {
    if (a.x != b.x) {
        return a.x < b.x;
    }
    if (a.y != b.y) {
        return a.y < b.y;
    }
    if (a.z != b.z) {
        return a.z < b.z;
    }
    return a.w < b.w;
}

// Scratch record `src` of `list` to slot `dst` of its output list.
fn put(list: u32, src: u32, dst: u32) {
    if (list == 0u) {
        ovf[dst] = ovf_sorted[src];
    } else if (list == 1u) {
        ofv[dst] = ofv_sorted[src];
    } else {
        oee[dst] = oee_sorted[src];
    }
}

fn segment_end(b: u32) -> u32 {
    return atomicLoad(&buckets[b]);
}

// One thread per scratch slot (global over the three lists end to end): the records of its
// segment with a smaller key give its place in the output list.
@compute @workgroup_size(256)
fn rank(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let s = thread_index(wid, nwg, lid);
    let v = params.num_verts;
    let k = params.num_tris;
    // Each list's slots end where its last bucket does.
    let end_vf = segment_end(v - 1u);
    let end_fv = segment_end(v + k - 1u);
    if (s >= segment_end(k + 2u * v - 1u)) {
        return;
    }
    var list = 2u;
    var base = end_fv;
    if (s < end_vf) {
        list = 0u;
        base = 0u;
    } else if (s < end_fv) {
        list = 1u;
        base = end_vf;
    }
    let j = s - base;
    var b = 0u;
    if (list == 0u) {
        b = ovf_sorted[j].v;
    } else if (list == 1u) {
        b = v + ofv_sorted[j].f;
    } else {
        b = v + k + oee_sorted[j].a0;
    }
    let start = select(0u, segment_end(b - 1u), b > 0u) - base;
    let end = segment_end(b) - base;
    if (end - start > RANK_MAX) {
        put(list, j, j);
        return;
    }
    let me = minor(list, j);
    var r = 0u;
    for (var t = start; t < end; t++) {
        let o = minor(list, t);
        if (before(o, me) || (all(o == me) && t < j)) {
            r += 1u;
        }
    }
    put(list, j, start + r);
}

// Record i's full key: (v, obstacle, f), (f, obstacle, v), (a0, a1, obstacle, b0, b1).
fn key(list: u32, i: u32) -> array<u32, 5> {
    if (list == 0u) {
        let r = ovf[i];
        return array<u32, 5>(r.v, r.obstacle, r.f, 0u, 0u);
    }
    if (list == 1u) {
        let r = ofv[i];
        return array<u32, 5>(r.f, r.obstacle, r.v, 0u, 0u);
    }
    let r = oee[i];
    return array<u32, 5>(r.a0, r.a1, r.obstacle, r.b0, r.b1);
}

// -1, 0, 1 as record i's key is below, equal to or above record j's.
fn compare(list: u32, i: u32, j: u32) -> i32 {
    let a = key(list, i);
    let b = key(list, j);
    for (var c = 0u; c < 5u; c++) {
        if (a[c] != b[c]) {
            return select(1, -1, a[c] < b[c]);
        }
    }
    return 0;
}

@compute @workgroup_size(256)
fn check_order(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let at = list_of(thread_index(wid, nwg, lid), record_counts());
    if (at.y + 1u >= at.z) {
        return;
    }
    // Strictly ascending with ownership (each contact once), not descending without it.
    let c = compare(at.x, at.y, at.y + 1u);
    if (c > 0 || (c == 0 && params.ownership != 0u)) {
        atomicOr(&counters[C_FLAGS], FLAG_UNORDERED);
    }
}
