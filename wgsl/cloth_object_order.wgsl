// cloth_object_order: the cloth-object lists reordered on the GPU into canonical order
// (vertex_face by (v, obstacle, f), face_vertex by (f, obstacle, v), edge_edge by
// (a0, a1, obstacle, b0, b1)), the way canonical_order orders the self lists: a counting sort
// by the cloth index, then a heap sort of each index's short segment by the rest of the key.
// It reuses the cloth's K + 2V buckets (cleared again after canonical_order) and
// canonical_order's scan entry points over them: V vertex-face buckets (by v), K face-vertex
// buckets (by f), V edge-edge buckets (by a0).
// `prepare` (1 thread): the indirect grid of `count`, `scatter` and `check_order` at args[0..3].
// `count` / `scatter` (one thread per record of the three lists end to end); `sort_segments`
// (one thread per bucket); `check_order` flags FLAG_UNORDERED (the host then sorts, as for the
// self lists: see canonical_order on adapters that end long loops early).
// Dispatched once per frame (bound with obstacle 0's uniform: the capacities are shared).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> object: ObjectParams;
@group(0) @binding(2) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read> ovf: array<ObstacleVertexFace>;
@group(0) @binding(4) var<storage, read> ofv: array<ObstacleFaceVertex>;
@group(0) @binding(5) var<storage, read> oee: array<ObstacleEdgeEdge>;
@group(0) @binding(6) var<storage, read_write> buckets: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read_write> ovf_sorted: array<ObstacleVertexFace>;
@group(0) @binding(8) var<storage, read_write> ofv_sorted: array<ObstacleFaceVertex>;
@group(0) @binding(9) var<storage, read_write> oee_sorted: array<ObstacleEdgeEdge>;
@group(0) @binding(10) var<storage, read_write> args: array<u32>;

const WG: u32 = 256u;
const MAX_X: u32 = 65535u;

// Records of each list this frame (clamped to capacity: past it nothing was written).
fn record_counts() -> vec3<u32> {
    return vec3<u32>(min(atomicLoad(&counters[C_OVF]), object.cap_vf),
        min(atomicLoad(&counters[C_OFV]), object.cap_fv),
        min(atomicLoad(&counters[C_OEE]), object.cap_ee));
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

// Record i's full key, padded with zeros: (v, obstacle, f), (f, obstacle, v), (a0, a1,
// obstacle, b0, b1).
fn key(list: u32, i: u32) -> array<u32, 5> {
    if (list == 0u) {
        let r = ovf_sorted[i];
        return array<u32, 5>(r.v, r.obstacle, r.f, 0u, 0u);
    }
    if (list == 1u) {
        let r = ofv_sorted[i];
        return array<u32, 5>(r.f, r.obstacle, r.v, 0u, 0u);
    }
    let r = oee_sorted[i];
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

fn swap(list: u32, i: u32, j: u32) {
    if (list == 0u) {
        let t = ovf_sorted[i];
        ovf_sorted[i] = ovf_sorted[j];
        ovf_sorted[j] = t;
    } else if (list == 1u) {
        let t = ofv_sorted[i];
        ofv_sorted[i] = ofv_sorted[j];
        ofv_sorted[j] = t;
    } else {
        let t = oee_sorted[i];
        oee_sorted[i] = oee_sorted[j];
        oee_sorted[j] = t;
    }
}

// Max-heap sift-down of node `start` within [base, base + n).
fn sift_down(list: u32, base: u32, start: u32, n: u32) {
    var root = start;
    loop {
        let child = 2u * root + 1u;
        if (child >= n) {
            break;
        }
        var big = child;
        if (child + 1u < n && compare(list, base + child, base + child + 1u) < 0) {
            big = child + 1u;
        }
        if (compare(list, base + root, base + big) >= 0) {
            break;
        }
        swap(list, base + root, base + big);
        root = big;
    }
}

fn segment_end(b: u32) -> u32 {
    return atomicLoad(&buckets[b]);
}

@compute @workgroup_size(256)
fn sort_segments(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let b = thread_index(wid, nwg, lid);
    let v = params.num_verts;
    let k = params.num_tris;
    if (b >= k + 2u * v) {
        return;
    }
    let start = select(0u, segment_end(b - 1u), b > 0u);
    let end = segment_end(b);
    if (end - start < 2u) {
        return;
    }
    // Each list's base in the global slot numbering: the end of the list before it.
    var list = 0u;
    var base = 0u;
    if (b >= v + k) {
        list = 2u;
        base = segment_end(v + k - 1u);
    } else if (b >= v) {
        list = 1u;
        base = segment_end(v - 1u);
    }
    let first = start - base;
    let n = end - start;
    for (var s = n / 2u; s > 0u; s--) {
        sift_down(list, first, s - 1u, n);
    }
    for (var e = n; e > 1u; e--) {
        swap(list, first, first + e - 1u);
        sift_down(list, first, 0u, e - 1u);
    }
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
