// subtree: every level whose nodes own at most ST slots, built inside one workgroup per aligned
// block of ST slots: the same centroid bounds, longest axis, sort and Eq. 1 split as
// centroid_aabb.bounds -> longest_axis -> bitonic_sort -> subdivide, with the block's keys in
// workgroup memory. On a discrete GPU each of those dispatches costs microseconds against
// nanoseconds of work, and the bottom ten levels are 40 of them.
//
// Reads the layout of level `pass.level` (keys, the previous dispatch's output: subdivide's or
// axis_split.scatter's, slots past each node's count ignored), centroids and node_range; writes node_bounds, node_axis, node_range and leaf_tri for every level below.
// The keys of the levels it builds stay in workgroup memory.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> centroids: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> keys: array<vec2<u32>>;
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
