// subtree: every level whose nodes own at most ST slots, built inside one workgroup per node of
// its first level, in one dispatch. On a discrete GPU a dispatch costs microseconds against
// nanoseconds of work, and the bottom ten levels are 40 of them per-level. Two entry points, one
// tree (the same centroid bounds, longest axis, sort order and Eq. 1 split as
// centroid_aabb.bounds -> longest_axis -> bitonic_sort -> subdivide):
// `main` (after the per-level sort) reads the padded layout of level `pass.level` (subdivide's
//   output, slots past each node's count ignored) and sorts every level again with a bitonic
//   network on the block's keys in workgroup memory (8 KiB of keys, 6 KiB of bounds).
// `from_axes` (after axis_split) reads axis_split's three per-axis sorted arrays (AxisKeys: node
//   n's triangles at [x, x + count) of each, x and count from node_range) and splits as
//   axis_split does, with no sort: a node's bounds are the first and last key of each list, its
//   left child the first left_count entries of its axis list, and one stable partition of all
//   three lists per level keeps every child's lists sorted. 4 workgroup barriers per level
//   against the bitonic network's 1-55.
// Both write node_bounds, node_axis, node_range and leaf_tri for every level they build.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> centroids: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> keys: array<vec2<u32>>;
@group(0) @binding(8) var<storage, read> axis_keys: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> node_bounds: array<u32>;
@group(0) @binding(5) var<storage, read_write> node_axis: array<u32>;
@group(0) @binding(6) var<storage, read_write> node_range: array<vec2<u32>>;
@group(0) @binding(7) var<storage, read_write> leaf_tri: array<u32>;

const ST: u32 = 1024u;
const PER: u32 = 4u; // ST / 256: thread t owns slots PER*t .. PER*t + 3 for bounds and keys

// 8 KiB of keys plus 6 KiB of bounds: inside WebGPU's default 16 KiB of workgroup storage.
var<workgroup> wk: array<vec2<u32>, ST>;
var<workgroup> wb: array<array<u32, 6>, 256>;

fn encode(tri: u32) -> array<u32, 6> {
    if (tri == NONE) {
        return array<u32, 6>(0u, 0u, 0u, 0u, 0u, 0u);
    }
    return encode_bounds(centroids[tri].xyz);
}

fn store_bounds(node: u32, e: array<u32, 6>, axis: u32) {
    for (var i = 0u; i < 6u; i++) {
        node_bounds[6u * node + i] = e[i];
    }
    node_axis[node] = axis;
}

// A block wider than the whole layout (2^L < ST) holds slots past it; their "nodes" would be
// heap indices of deeper levels.
fn in_level(slot: u32) -> bool {
    return slot < params.virtual_len;
}

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let t = lid.x;
    let block = linear_workgroup(wid, nwg);
    let base = block * ST;
    let k = params.num_tris;
    for (var i = 0u; i < PER; i++) {
        let p = t + i * 256u;
        var e = vec2<u32>(NONE, NONE);
        let v = base + p;
        // Slots past a node's count are padding (axis_split.scatter leaves them unwritten).
        let seg0 = 1u << (params.levels - pass_params.level);
        let node0 = (1u << pass_params.level) - 1u + v / seg0;
        if (v < params.virtual_len && v % seg0 < node_range[node0].y) {
            e = keys[v];
        }
        wk[p] = e;
    }
    workgroupBarrier();

    for (var level = pass_params.level; level < params.levels; level++) {
        let lp = params.levels - level;
        let seg = 1u << lp;
        // Heap index of the block's first node at this level.
        let first = (1u << level) - 1u + base / seg;

        // Centroid bounds and axis. A thread's four slots lie in one node once seg >= 4; at
        // seg = 2 they are two whole nodes and the thread finishes them alone.
        var axis = array<u32, PER>(0u, 0u, 0u, 0u);
        if (seg == 2u) {
            for (var h = 0u; h < 2u; h++) {
                let node = first + 2u * t + h;
                let e = widen(encode(wk[PER * t + 2u * h].y), encode(wk[PER * t + 2u * h + 1u].y));
                if (in_level(base + PER * t + 2u * h) && node + 1u < k) {
                    axis[2u * h] = split_axis(e);
                    axis[2u * h + 1u] = axis[2u * h];
                    store_bounds(node, e, axis[2u * h]);
                }
            }
        } else {
            var e = encode(wk[PER * t].y);
            for (var i = 1u; i < PER; i++) {
                e = widen(e, encode(wk[PER * t + i].y));
            }
            wb[t] = e;
            workgroupBarrier();
            let span = seg / PER; // threads per node
            for (var s = 1u; s < span; s <<= 1u) {
                if ((t & (2u * s - 1u)) == 0u) {
                    wb[t] = widen(wb[t], wb[t + s]);
                }
                workgroupBarrier();
            }
            let lead = t & ~(span - 1u);
            let node = first + lead / span;
            if (in_level(base + PER * lead) && node + 1u < k) {
                let a = split_axis(wb[lead]);
                for (var i = 0u; i < PER; i++) {
                    axis[i] = a;
                }
                if (t == lead) {
                    store_bounds(node, wb[lead], a);
                }
            }
        }
        // Sort keys: the centroid on the node's axis (axis 0 where the node is no internal
        // node, as bitonic_sort.sort_local does).
        for (var i = 0u; i < PER; i++) {
            let p = PER * t + i;
            let tri = wk[p].y;
            if (tri != NONE) {
                wk[p].x = ordered_bits(centroids[tri][axis[i]]);
            }
        }
        workgroupBarrier();

        // Bitonic sort of every aligned block of seg slots, ascending.
        for (var kk = 2u; kk <= seg; kk <<= 1u) {
            for (var j = kk >> 1u; j > 0u; j >>= 1u) {
                for (var i = 0u; i < 2u; i++) {
                    let lo = pair_low(t + i * 256u, j);
                    let hi = lo + j;
                    let a = wk[lo];
                    let b = wk[hi];
                    if (key_greater(a, b) == ascending(lo, kk, seg)) {
                        wk[lo] = b;
                        wk[hi] = a;
                    }
                }
                workgroupBarrier();
            }
        }

        // Eq. 1 split into the next level's layout (a gather, as subdivide.main).
        let half = seg >> 1u;
        var out = array<vec2<u32>, PER>();
        for (var i = 0u; i < PER; i++) {
            let v = t + i * 256u;
            let child_seg = v / half;
            let q = v % half;
            let sl = child_seg >> 1u;
            let node = first + sl;
            out[i] = vec2<u32>(NONE, NONE);
            if (in_level(base + v) && node + 1u < k) {
                let range = node_range[node];
                let lc = left_count(range.y, lp);
                let is_left = (child_seg & 1u) == 0u;
                let count = select(range.y - lc, lc, is_left);
                let src = select(lc + q, q, is_left);
                if (q < count) {
                    out[i] = vec2<u32>(0u, wk[sl * seg + src].y);
                    if (q == 0u) {
                        let child = 2u * node + select(2u, 1u, is_left);
                        node_range[child] = vec2<u32>(range.x + select(lc, 0u, is_left), count);
                        if (count == 1u) {
                            leaf_tri[child + 1u - k] = out[i].y;
                        }
                    }
                }
            }
        }
        workgroupBarrier();
        for (var i = 0u; i < PER; i++) {
            wk[t + i * 256u] = out[i];
        }
        // node_range of the next level is read back by other threads of this workgroup.
        storageBarrier();
        workgroupBarrier();
    }
}

// `from_axes`: the block node's triangles in each axis's order, list a at [a * ST, a * ST + count)
// (12 KiB), each thread's left flags (bit a * PER + i: its position PER * t + i of list a) and
// the scan of their counts, packed.
var<workgroup> wl: array<u32, 3072>;
var<workgroup> wflag: array<u32, 256>;
var<workgroup> wsum: array<u32, 256>;
var<workgroup> wexcl: array<u32, 256>;

// Bits per list in a packed count: a level's left entries per list are at most ST - 1 (every
// internal node keeps one entry on the right; leaves count as right), so each field < 2^10.
const FIELD: u32 = 10u;

fn field(v: u32, a: u32) -> u32 {
    return (v >> (FIELD * a)) & ((1u << FIELD) - 1u);
}

struct Part {
    axis: u32,
    lc: u32,
    pivot: vec2<u32>,
}

// The internal node at local position x (count c, heap index node) as axis_split.split_of sees
// it; `lead` (the thread holding x) writes its bounds, axis and children (x0: the block node's
// first sorted position).
fn split_node(x: u32, c: u32, node: u32, lp: u32, x0: u32, lead: bool) -> Part {
    let last = x + c - 1u;
    var enc: array<u32, 6>;
    for (var a = 0u; a < 3u; a++) {
        enc[a] = ~ordered_bits(centroids[wl[a * ST + x]][a]);
        enc[a + 3u] = ordered_bits(centroids[wl[a * ST + last]][a]);
    }
    let axis = split_axis(enc);
    let lc = left_count(c, lp);
    let pt = wl[axis * ST + x + lc];
    if (lead) {
        store_bounds(node, enc, axis);
        let k = params.num_tris;
        node_range[2u * node + 1u] = vec2<u32>(x0 + x, lc);
        node_range[2u * node + 2u] = vec2<u32>(x0 + x + lc, c - lc);
        if (lc == 1u) {
            leaf_tri[2u * node + 2u - k] = wl[axis * ST + x];
        }
        if (c - lc == 1u) {
            leaf_tri[2u * node + 3u - k] = pt;
        }
    }
    return Part(axis, lc, vec2<u32>(ordered_bits(centroids[pt][axis]), pt));
}

@compute @workgroup_size(256)
fn from_axes(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let t = lid.x;
    let n = params.virtual_len;
    // The grid is the level's 2^level nodes (n / ST workgroups), each with at most ST triangles.
    let root = (1u << pass_params.level) - 1u + linear_workgroup(wid, nwg);
    let range = node_range[root];
    let x0 = range.x;
    let count0 = range.y;
    for (var a = 0u; a < 3u; a++) {
        for (var i = 0u; i < PER; i++) {
            let p = t + i * 256u;
            if (p < count0) {
                wl[a * ST + p] = axis_keys[a * n + x0 + p].y;
            }
        }
    }
    workgroupBarrier();

    // The node holding each of the thread's positions PER * t + i at the current level: its
    // first local position, count and heap index (count < 2: a leaf, or no triangle).
    var sx = array<u32, PER>(0u, 0u, 0u, 0u);
    var sc = array<u32, PER>(count0, count0, count0, count0);
    var sn = array<u32, PER>(root, root, root, root);
    for (var level = pass_params.level; level < params.levels; level++) {
        let lp = params.levels - level;
        var tri: array<array<u32, PER>, 3>;
        var lcs = array<u32, PER>(0u, 0u, 0u, 0u);
        var flags = 0u;
        var part = Part(0u, 0u, vec2<u32>(0u));
        for (var i = 0u; i < PER; i++) {
            let p = PER * t + i;
            if (p >= count0) {
                break;
            }
            for (var a = 0u; a < 3u; a++) {
                tri[a][i] = wl[a * ST + p];
            }
            let x = sx[i];
            if (sc[i] < 2u) {
                continue;
            }
            // A thread's positions share a node until the nodes hold fewer than PER.
            if (i == 0u || x != sx[i - 1u]) {
                part = split_node(x, sc[i], sn[i], lp, x0, p == x);
            }
            lcs[i] = part.lc;
            for (var a = 0u; a < 3u; a++) {
                var left = p < x + part.lc;
                if (a != part.axis) {
                    let e = tri[a][i];
                    left = key_greater(part.pivot, vec2<u32>(ordered_bits(centroids[e][part.axis]), e));
                }
                flags |= select(0u, 1u, left) << (a * PER + i);
            }
        }
        var own = 0u;
        for (var a = 0u; a < 3u; a++) {
            own |= countOneBits((flags >> (a * PER)) & 15u) << (FIELD * a);
        }
        wflag[t] = flags;
        wsum[t] = own;
        workgroupBarrier();
        // Exclusive scan of the packed counts: 16 serial runs of 16, then the runs before.
        if (t < 16u) {
            var run = 0u;
            for (var s = 0u; s < 16u; s++) {
                run += wsum[16u * t + s];
                wsum[16u * t + s] = run;
            }
        }
        workgroupBarrier();
        var excl = wsum[t] - own;
        for (var g = 0u; g < t / 16u; g++) {
            excl += wsum[16u * g + 15u];
        }
        wexcl[t] = excl;
        workgroupBarrier();
        // Every read of wl above is done: move each entry to its place in its child's segment
        // (a left one after the left entries before it in its node, a right one after lc and
        // the right ones before it); leaves and positions past count0 stay.
        for (var i = 0u; i < PER; i++) {
            let p = PER * t + i;
            if (p >= count0) {
                break;
            }
            let x = sx[i];
            let h = x / PER;
            for (var a = 0u; a < 3u; a++) {
                var dest = p;
                if (sc[i] >= 2u) {
                    let mine = (flags >> (a * PER)) & 15u;
                    let at_p = field(excl, a) + countOneBits(mine & ((1u << i) - 1u));
                    let head = (wflag[h] >> (a * PER)) & 15u;
                    let at_x = field(wexcl[h], a) + countOneBits(head & ((1u << (x % PER)) - 1u));
                    let before = at_p - at_x;
                    let left = ((mine >> i) & 1u) != 0u;
                    dest = select(x + lcs[i] + (p - x - before), x + before, left);
                }
                wl[a * ST + dest] = tri[a][i];
            }
        }
        for (var i = 0u; i < PER; i++) {
            if (sc[i] >= 2u) {
                let lc = lcs[i];
                if (PER * t + i < sx[i] + lc) {
                    sc[i] = lc;
                    sn[i] = 2u * sn[i] + 1u;
                } else {
                    sx[i] += lc;
                    sc[i] -= lc;
                    sn[i] = 2u * sn[i] + 2u;
                }
            }
        }
        workgroupBarrier();
    }
}
