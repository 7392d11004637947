// canonical_order: the frame's records reordered on the GPU into the canonical order the API
// promises (triangle pairs by (a, b), vertex-face by (v, f), edge-edge by (a, b) as vertex
// pairs), so the host reads them as they are and sorts nothing. A counting sort by the major
// key into the `*_sorted` scratch lists, then every record ranked within its (short) segment by
// the rest of the key and written back, in order, over the narrow phase's lists:
// `prepare` (1 thread): the indirect grid for `count` and `scatter` (records, clamped to
//   capacity; pairs only when params.sort_pairs).
// `count` (one thread per record): buckets[major] += 1. Buckets: K pair buckets (by a), V
//   vertex-face buckets (by v), max(E, V) edge-edge buckets: by the id of edge a (the record's
//   `edge`; Topology numbers edges in (low, high) order, so ids order as the edges do), or for
//   CCD impacts, which carry no id, by its low vertex. An edge's segment is a third of its low
//   vertex's on cloth, and `rank` costs a segment's length squared.
// `scan_blocks`, `scan_sums`, `scan_add`: exclusive prefix sum over all buckets at once (blocks
//   of 1024, then the block sums in one workgroup, then each block's offset added).
// `scatter` (one thread per record): record -> scratch list at atomicAdd(buckets[major], 1) (its
//   segment, in any order); the buckets then hold each segment's end, the previous its start.
// `rank` (one thread per scratch slot): counts the records of its segment with a smaller key
//   and writes its record to segment start + that rank in the narrow phase's list (those are
//   the outputs; the scratch lists are not read after). Neighbouring threads share a segment,
//   so their loops run in step; a segment costs n^2 key reads in all, n per thread, where a
//   heap sort by one thread per segment took n log n dependent record swaps in a row. It
//   flags FLAG_UNORDERED (the host then sorts what it read instead of returning a wrong order)
//   where the order could be wrong: a segment longer than RANK_MAX, copied as it is (complete,
//   unordered: this keeps every thread's loop short, since some adapters end long loops early —
//   lavapipe stops an invocation after 65,535 loop iterations in all); a loop that ended
//   before its segment did; with ownership, a key met twice (each contact is owned once, so a
//   repeat is a bug that must not pass as ordered). The ranks of one segment are a permutation
//   of it and segments follow their buckets' order, so nothing else can be out of order: a
//   pass that compared every record with its successor (`check_order`, 0.29 ms of Newton's
//   260k sheets on the H100) found nothing these do not.
// `mark_unordered` (1 thread), with Config::order_on_gpu off in place of all of the above: flags
//   the frame FLAG_UNORDERED (the records stay in the narrow phase's order).
// Keys are unique (R-triangle ownership reports each contact once), so the order is total and
// the result deterministic; without ownership equal keys rank by slot. Mirrored in
// src/cpu/canonical_order.rs.
// With CCD the same steps run a second time over the impact lists (`*_ccd` entry points, bound
// with the impact lists in place of the contact lists: their records have the same sizes and
// keys, (v, f) and (a0, a1, b0, b1), at the same offsets; no pairs).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(2) var<storage, read_write> pairs: array<vec2<u32>>;
@group(0) @binding(3) var<storage, read_write> vf: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> ee: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read_write> buckets: array<atomic<u32>>;
@group(0) @binding(6) var<storage, read_write> block_sums: array<u32>;
@group(0) @binding(7) var<storage, read_write> pairs_sorted: array<vec2<u32>>;
@group(0) @binding(8) var<storage, read_write> vf_sorted: array<vec2<u32>>;
@group(0) @binding(9) var<storage, read_write> ee_sorted: array<vec4<u32>>;
@group(0) @binding(10) var<storage, read_write> args: array<u32>;

const WG: u32 = 256u;
const MAX_X: u32 = 65535u;
// Buckets one scan workgroup handles: 4 per thread.
const SCAN_BLOCK: u32 = 1024u;
// First word of this stage's indirect grid in `args` (narrow_phase uses 0..3).
const ARGS: u32 = 4u;
// The vertex-face and edge-edge lists are bound as 8- and 16-byte words: a VertexFace (24
// bytes) is three vec2 with (v, f) first, an EdgeEdge (32 bytes) two vec4 with (a0, a1, b0, b1)
// first and its edge id last; the CCD records have the same sizes and keys at the same places.
// So `scatter` and `rank` move a record in three or two accesses where a struct copy takes six
// or eight, each scattered (its own memory transaction): those copies were most of the ordering.
const VF_WORDS: u32 = 3u;
const EE_WORDS: u32 = 2u;

// Records of each list this frame (clamped to capacity: past it nothing was written).
fn contact_counts() -> vec3<u32> {
    let np = select(0u, min(atomicLoad(&counters[C_PAIRS]), params.cap_pairs), params.sort_pairs != 0u);
    let nvf = min(atomicLoad(&counters[C_VF]), params.cap_vf);
    let nee = min(atomicLoad(&counters[C_EE]), params.cap_ee);
    return vec3<u32>(np, nvf, nee);
}

// The impact lists' counts, in the contact lists' places (no pairs).
fn impact_counts() -> vec3<u32> {
    return vec3<u32>(0u, min(atomicLoad(&counters[C_VF_CCD]), params.cap_ccd),
        min(atomicLoad(&counters[C_EE_CCD]), params.cap_ccd));
}

fn num_buckets() -> u32 {
    return params.num_tris + params.num_verts + max(params.num_edges, params.num_verts);
}

// An edge-edge record's bucket past the vertex-face ones: its edge id (contacts) or its low
// vertex (impacts, `by_edge` false). `head`: the record's first vec4, `tail` its second.
fn ee_bucket(head: vec4<u32>, tail: vec4<u32>, by_edge: bool) -> u32 {
    return params.num_tris + params.num_verts + select(head.x, tail.w, by_edge);
}

fn num_blocks() -> u32 {
    return (num_buckets() + SCAN_BLOCK - 1u) / SCAN_BLOCK;
}

@compute @workgroup_size(1)
fn prepare() {
    prepare_for(contact_counts());
}

@compute @workgroup_size(1)
fn prepare_ccd() {
    prepare_for(impact_counts());
}

fn prepare_for(n: vec3<u32>) {
    let groups = (n.x + n.y + n.z + WG - 1u) / WG;
    args[ARGS] = min(groups, MAX_X);
    args[ARGS + 1u] = select(0u, (groups + MAX_X - 1u) / MAX_X, groups > 0u);
    args[ARGS + 2u] = 1u;
}

// Record i of the three lists taken end to end: its list (0 pairs, 1 vertex-face, 2 edge-edge),
// its index in that list, and the list's length.
fn list_of(i: u32, n: vec3<u32>) -> vec3<u32> {
    if (i < n.x) {
        return vec3<u32>(0u, i, n.x);
    }
    if (i < n.x + n.y) {
        return vec3<u32>(1u, i - n.x, n.y);
    }
    return vec3<u32>(2u, i - n.x - n.y, n.z);
}

// Record i's bucket and its index in its own list.
fn locate(i: u32, n: vec3<u32>, by_edge: bool) -> vec2<u32> {
    let at = list_of(i, n);
    let j = at.y;
    if (at.x == 0u) {
        return vec2<u32>(pairs[j].x, j);
    }
    if (at.x == 1u) {
        return vec2<u32>(params.num_tris + vf[VF_WORDS * j].x, j);
    }
    let w = EE_WORDS * j;
    return vec2<u32>(ee_bucket(ee[w], ee[w + 1u], by_edge), j);
}

@compute @workgroup_size(256)
fn count(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    count_for(linear_workgroup(wid, nwg) * WG + lid.x, contact_counts(), true);
}

@compute @workgroup_size(256)
fn count_ccd(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    count_for(linear_workgroup(wid, nwg) * WG + lid.x, impact_counts(), false);
}

fn count_for(i: u32, n: vec3<u32>, by_edge: bool) {
    if (i < n.x + n.y + n.z) {
        atomicAdd(&buckets[locate(i, n, by_edge).x], 1u);
    }
}

var<workgroup> wg_sums: array<u32, 256>;

// Exclusive scan of 4 values per thread across the workgroup; returns the thread's 4 results
// and leaves the workgroup total in wg_sums[255] + the last thread's inclusive sum.
fn scan_workgroup(lid: u32, v: vec4<u32>) -> vec4<u32> {
    let local = vec4<u32>(0u, v.x, v.x + v.y, v.x + v.y + v.z);
    let total = local.w + v.w;
    wg_sums[lid] = total;
    workgroupBarrier();
    // Hillis-Steele inclusive scan of the thread totals.
    for (var d = 1u; d < WG; d *= 2u) {
        var add = 0u;
        if (lid >= d) {
            add = wg_sums[lid - d];
        }
        workgroupBarrier();
        wg_sums[lid] += add;
        workgroupBarrier();
    }
    let before = wg_sums[lid] - total;
    return local + vec4<u32>(before);
}

fn load_bucket(i: u32) -> u32 {
    if (i < num_buckets()) {
        return atomicLoad(&buckets[i]);
    }
    return 0u;
}

fn store_bucket(i: u32, v: u32) {
    if (i < num_buckets()) {
        atomicStore(&buckets[i], v);
    }
}

@compute @workgroup_size(256)
fn scan_blocks(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = linear_workgroup(wid, nwg);
    let base = block * SCAN_BLOCK + 4u * lid.x;
    let v = vec4<u32>(load_bucket(base), load_bucket(base + 1u), load_bucket(base + 2u), load_bucket(base + 3u));
    let r = scan_workgroup(lid.x, v);
    store_bucket(base, r.x);
    store_bucket(base + 1u, r.y);
    store_bucket(base + 2u, r.z);
    store_bucket(base + 3u, r.w);
    if (lid.x == WG - 1u && block < num_blocks()) {
        block_sums[block] = r.w + v.w;
    }
}

// One workgroup: the block sums, 1024 at a time with a running carry.
@compute @workgroup_size(256)
fn scan_sums(@builtin(local_invocation_id) lid: vec3<u32>) {
    let blocks = num_blocks();
    var carry = 0u;
    for (var start = 0u; start < blocks; start += SCAN_BLOCK) {
        var v = vec4<u32>(0u);
        for (var c = 0u; c < 4u; c++) {
            let i = start + 4u * lid.x + c;
            if (i < blocks) {
                v[c] = block_sums[i];
            }
        }
        let r = scan_workgroup(lid.x, v);
        let chunk_total = wg_sums[WG - 1u];
        for (var c = 0u; c < 4u; c++) {
            let i = start + 4u * lid.x + c;
            if (i < blocks) {
                block_sums[i] = carry + r[c];
            }
        }
        carry += chunk_total;
        workgroupBarrier();
    }
}

@compute @workgroup_size(256)
fn scan_add(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = linear_workgroup(wid, nwg);
    if (block >= num_blocks()) {
        return;
    }
    let add = block_sums[block];
    for (var c = 0u; c < 4u; c++) {
        let i = block * SCAN_BLOCK + 4u * lid.x + c;
        if (i < num_buckets()) {
            atomicAdd(&buckets[i], add);
        }
    }
}

@compute @workgroup_size(256)
fn scatter(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    scatter_for(linear_workgroup(wid, nwg) * WG + lid.x, contact_counts(), true);
}

@compute @workgroup_size(256)
fn scatter_ccd(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    scatter_for(linear_workgroup(wid, nwg) * WG + lid.x, impact_counts(), false);
}

fn scatter_for(i: u32, n: vec3<u32>, by_edge: bool) {
    if (i >= n.x + n.y + n.z) {
        return;
    }
    let at = locate(i, n, by_edge);
    // Slots are global over the three lists end to end; each list starts at its base.
    let slot = atomicAdd(&buckets[at.x], 1u);
    if (i < n.x) {
        pairs_sorted[slot] = pairs[at.y];
    } else if (i < n.x + n.y) {
        let d = VF_WORDS * (slot - n.x);
        let s = VF_WORDS * at.y;
        vf_sorted[d] = vf[s];
        vf_sorted[d + 1u] = vf[s + 1u];
        vf_sorted[d + 2u] = vf[s + 2u];
    } else {
        let d = EE_WORDS * (slot - n.x - n.y);
        let s = EE_WORDS * at.y;
        ee_sorted[d] = ee[s];
        ee_sorted[d + 1u] = ee[s + 1u];
    }
}

fn segment_end(b: u32) -> u32 {
    return atomicLoad(&buckets[b]);
}

// The rest of a scratch record's key (its major key is its segment's), and the record written
// to slot `dst` of its output list. Lists: 0 pairs, 1 vertex-face, 2 edge-edge.
fn minor(list: u32, i: u32) -> vec3<u32> {
    if (list == 0u) {
        return vec3<u32>(pairs_sorted[i].y & ~ADJACENT_BIT, 0u, 0u);
    }
    if (list == 1u) {
        return vec3<u32>(vf_sorted[VF_WORDS * i].y, 0u, 0u);
    }
    return ee_sorted[EE_WORDS * i].yzw;
}

fn before(a: vec3<u32>, b: vec3<u32>) -> bool {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

fn put(list: u32, src: u32, dst: u32) {
    if (list == 0u) {
        pairs[dst] = pairs_sorted[src];
    } else if (list == 1u) {
        let d = VF_WORDS * dst;
        let s = VF_WORDS * src;
        vf[d] = vf_sorted[s];
        vf[d + 1u] = vf_sorted[s + 1u];
        vf[d + 2u] = vf_sorted[s + 2u];
    } else {
        let d = EE_WORDS * dst;
        let s = EE_WORDS * src;
        ee[d] = ee_sorted[s];
        ee[d + 1u] = ee_sorted[s + 1u];
    }
}

@compute @workgroup_size(256)
fn rank(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    rank_for(linear_workgroup(wid, nwg) * WG + lid.x, true);
}

@compute @workgroup_size(256)
fn rank_ccd(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    rank_for(linear_workgroup(wid, nwg) * WG + lid.x, false);
}

fn rank_for(s: u32, by_edge: bool) {
    let k = params.num_tris;
    let v = params.num_verts;
    // Each list's slots in the global numbering end where its last bucket does.
    let end_pairs = select(0u, segment_end(k - 1u), k > 0u);
    let end_vf = segment_end(k + v - 1u);
    if (s >= segment_end(num_buckets() - 1u)) {
        return;
    }
    var list = 2u;
    var base = end_vf;
    if (s < end_pairs) {
        list = 0u;
        base = 0u;
    } else if (s < end_vf) {
        list = 1u;
        base = end_pairs;
    }
    let j = s - base;
    // The record's bucket, hence its segment.
    var b = 0u;
    if (list == 0u) {
        b = pairs_sorted[j].x;
    } else if (list == 1u) {
        b = k + vf_sorted[VF_WORDS * j].x;
    } else {
        let w = EE_WORDS * j;
        b = ee_bucket(ee_sorted[w], ee_sorted[w + 1u], by_edge);
    }
    let start = select(0u, segment_end(b - 1u), b > 0u) - base;
    let end = segment_end(b) - base;
    if (end - start > RANK_MAX) {
        put(list, j, j);
        atomicOr(&counters[C_FLAGS], FLAG_UNORDERED);
        return;
    }
    let me = minor(list, j);
    var r = 0u;
    var repeats = false;
    var t = start;
    for (; t < end; t++) {
        let o = minor(list, t);
        let same = all(o == me);
        repeats = repeats || (same && t != j);
        if (before(o, me) || (same && t < j)) {
            r += 1u;
        }
    }
    put(list, j, start + r);
    if (t != end || (repeats && params.ownership != 0u)) {
        atomicOr(&counters[C_FLAGS], FLAG_UNORDERED);
    }
}

@compute @workgroup_size(1)
fn mark_unordered() {
    atomicOr(&counters[C_FLAGS], FLAG_UNORDERED);
}
