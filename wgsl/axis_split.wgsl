// axis_split: the levels above `subtree` without a sort per level. radix_sort sorts the
// triangles once per axis (three arrays of 2^L slots in axis_keys, each by (ordered_bits of the
// centroid on its axis, triangle)); here each level splits every node's segment
// [x, x + count) of all three arrays by a stable partition, so the children's segments stay
// sorted on every axis. The left child gets the first left_count(count) triangles of the axis
// array of the node's longest axis: exactly the set subdivide gives it after a fresh sort, so
// every node's triangle set, centroid bounds, axis and range are those of the per-level build.
//
// `flags` (4 slots per thread, SPLIT_BLOCK per workgroup): the node of each slot, its bounds
//   (first and last key of each axis array: the min and max of that node's centroids, bit for
//   bit what centroid_aabb.bounds' atomics give), its axis and whether the slot's triangle goes
//   left; writes node_bounds, node_axis and the children's node_range (once per node) and
//   split_scan[e] = the block's exclusive count of left slots before e | the flag in bit 31,
//   split_sums[block] = the block's count.
// `scatter` (4 slots per thread, SPLIT_BLOCK per workgroup): a left slot moves to x + (left slots of its segment before
//   it), a right one to x + lc + (right slots before it); each workgroup adds up the block
//   counts between its segments' starts and itself (no scan dispatch in between). The last
//   level's arrays are subtree.from_axes' input.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> centroids: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> axis_keys: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> split_scan: array<u32>;
@group(0) @binding(5) var<storage, read_write> split_sums: array<u32>;
@group(0) @binding(6) var<storage, read_write> node_bounds: array<u32>;
@group(0) @binding(7) var<storage, read_write> node_axis: array<u32>;
@group(0) @binding(8) var<storage, read_write> node_range: array<vec2<u32>>;
@group(0) @binding(9) var<storage, read_write> leaf_tri: array<u32>;
@group(0) @binding(10) var<storage, read_write> next_axis_keys: array<vec2<u32>>;

const WG: u32 = 256u;
// Slots one `flags` workgroup scans: 4 per thread.
const SPLIT_BLOCK: u32 = 1024u;
const COUNT_MASK: u32 = 0x7fffffffu;

// The node of level `pass_params.level` holding sorted position i: (x, count, heap index). The
// tree is complete, so the ranges follow from k alone (the same Eq. 1 steps as subdivide).
fn locate(i: u32) -> vec3<u32> {
    var x = 0u;
    var count = params.num_tris;
    var node = 0u;
    for (var d = 0u; d < pass_params.level; d++) {
        let lc = left_count(count, params.levels - d);
        if (i < x + lc) {
            count = lc;
            node = 2u * node + 1u;
        } else {
            x += lc;
            count -= lc;
            node = 2u * node + 2u;
        }
    }
    return vec3<u32>(x, count, node);
}

fn lp() -> u32 {
    return params.levels - pass_params.level;
}

// A node of this level as `flags` sees it: its segment, axis, left count and the axis array's
// first right entry (the pivot).
struct Split {
    x: u32,
    count: u32,
    node: u32,
    axis: u32,
    lc: u32,
    pivot: vec2<u32>,
}

// The node holding sorted position i; the thread at its start in array 0 (`lead`) also writes
// its bounds, axis and children.
fn split_of(i: u32, lead: bool) -> Split {
    let n = params.virtual_len;
    let r = locate(i);
    let x = r.x;
    let count = r.y;
    let last = x + count - 1u;
    let enc = array<u32, 6>(~axis_keys[x].x, ~axis_keys[n + x].x, ~axis_keys[2u * n + x].x,
        axis_keys[last].x, axis_keys[n + last].x, axis_keys[2u * n + last].x);
    let axis = split_axis(enc);
    let lc = left_count(count, lp());
    let pivot = axis_keys[axis * n + x + lc];
    if (lead && i == x) {
        let node = r.z;
        for (var c = 0u; c < 6u; c++) {
            node_bounds[6u * node + c] = enc[c];
        }
        node_axis[node] = axis;
        node_range[2u * node + 1u] = vec2<u32>(x, lc);
        node_range[2u * node + 2u] = vec2<u32>(x + lc, count - lc);
        let k = params.num_tris;
        if (lc == 1u) {
            leaf_tri[2u * node + 2u - k] = axis_keys[axis * n + x].y;
        }
        if (count - lc == 1u) {
            leaf_tri[2u * node + 3u - k] = pivot.y;
        }
    }
    return Split(x, count, r.z, axis, lc, pivot);
}

// Whether the triangle at slot e (array a, position i of node sp) goes left.
fn goes_left(e: u32, a: u32, i: u32, sp: Split) -> u32 {
    if (a == sp.axis) {
        return select(0u, 1u, i < sp.x + sp.lc);
    }
    let t = axis_keys[e].y;
    return select(0u, 1u, key_greater(sp.pivot, vec2<u32>(ordered_bits(centroids[t][sp.axis]), t)));
}

var<workgroup> wg_sums: array<u32, 256>;

// Exclusive scan of 4 values per thread across the workgroup (wg_sums[255]: the total).
fn scan_workgroup(lid: u32, v: vec4<u32>) -> vec4<u32> {
    let local = vec4<u32>(0u, v.x, v.x + v.y, v.x + v.y + v.z);
    let total = local.w + v.w;
    wg_sums[lid] = total;
    workgroupBarrier();
    for (var d = 1u; d < WG; d *= 2u) {
        var add = 0u;
        if (lid >= d) {
            add = wg_sums[lid - d];
        }
        workgroupBarrier();
        wg_sums[lid] += add;
        workgroupBarrier();
    }
    return local + vec4<u32>(wg_sums[lid] - total);
}

fn num_blocks() -> u32 {
    return (3u * params.virtual_len + SPLIT_BLOCK - 1u) / SPLIT_BLOCK;
}

@compute @workgroup_size(256)
fn flags(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = linear_workgroup(wid, nwg);
    let base = block * SPLIT_BLOCK + 4u * lid.x;
    // The thread's 4 slots are consecutive: one node's, but where a segment starts.
    let n = params.virtual_len;
    var f = vec4<u32>(0u);
    var sp = Split(0u, 0u, 0u, 0u, 0u, vec2<u32>(0u));
    for (var c = 0u; c < 4u; c++) {
        let e = base + c;
        let a = e >> params.levels;
        let i = e & (n - 1u);
        if (a < 3u && i < params.num_tris) {
            if (c == 0u || i == sp.x + sp.count) {
                sp = split_of(i, a == 0u);
            }
            f[c] = goes_left(e, a, i, sp);
        }
    }
    let r = scan_workgroup(lid.x, f);
    for (var c = 0u; c < 4u; c++) {
        if (base + c < 3u * params.virtual_len) {
            split_scan[base + c] = r[c] | (f[c] << 31u);
        }
    }
    if (lid.x == WG - 1u && block < num_blocks()) {
        split_sums[block] = r.w + f.w;
    }
}

var<workgroup> wg_pair: array<vec2<u32>, 256>;

// Sum of split_sums[b] for b in [lo.x, end) and [lo.y, end), lo.x <= lo.y, over the workgroup
// (at most N / SPLIT_BLOCK / 256 loads per thread).
fn block_sums(lid: u32, lo: vec2<u32>, end: u32) -> vec2<u32> {
    var acc = vec2<u32>(0u);
    for (var b = lo.x + lid; b < end; b += WG) {
        let v = split_sums[b];
        acc += vec2<u32>(v, select(0u, v, b >= lo.y));
    }
    wg_pair[lid] = acc;
    workgroupBarrier();
    for (var d = WG / 2u; d > 0u; d >>= 1u) {
        if (lid < d) {
            wg_pair[lid] += wg_pair[lid + d];
        }
        workgroupBarrier();
    }
    return wg_pair[0];
}

@compute @workgroup_size(256)
fn scatter(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    // One workgroup per scan block (flags' layout): its slots lie in one array and in at most
    // two segments (nodes above `subtree` hold more than SPLIT_BLOCK triangles); uniform in the workgroup.
    let block = linear_workgroup(wid, nwg);
    let n = params.virtual_len;
    let k = params.num_tris;
    let start = block * SPLIT_BLOCK;
    let a = start >> params.levels;
    let i0 = start & (n - 1u);
    if (a >= 3u || i0 >= k) {
        return;
    }
    let lo = vec2<u32>(locate(i0).x, locate(min(i0 + SPLIT_BLOCK - 1u, k - 1u)).x) + a * n;
    let sums = block_sums(lid.x, lo / SPLIT_BLOCK, block);
    for (var c = 0u; c < 4u; c++) {
        move_slot(start + lid.x + c * WG, a, lo.x, sums);
    }
}

// Slot e's triangle to its place in the children's segments (sums: the left slots of the
// blocks from each of the two segments' first block up to e's).
fn move_slot(e: u32, a: u32, first_head: u32, sums: vec2<u32>) {
    let n = params.virtual_len;
    let i = e & (n - 1u);
    if (i >= params.num_tris) {
        return;
    }
    let r = locate(i);
    let x = r.x;
    let lc = left_count(r.y, lp());
    let s = split_scan[e];
    let left = (s >> 31u) != 0u;
    // Left slots of the segment before e: the difference of the two block scans plus the
    // whole blocks in between.
    let head = a * n + x;
    let before = (s & COUNT_MASK) - (split_scan[head] & COUNT_MASK)
        + select(sums.y, sums.x, head == first_head);
    let q = select(i - x - before, before, left);
    next_axis_keys[a * n + x + select(lc + q, q, left)] = axis_keys[e];
}
