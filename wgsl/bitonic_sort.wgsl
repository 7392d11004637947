// bitonic_sort: sorts every node's slots of one level by (centroid on the node's axis, triangle)
// in the same dispatches. Each node owns an aligned block of B = 2^(L - level) slots (padded with
// sentinels that sort last), so only the first log2(B) bitonic stages run and all blocks of the
// level sort at once.
//
// `sort_local` (one workgroup per TILE slots): mode 0 loads triangle ids, makes the keys
//   (ordered bits of the centroid coordinate) and runs every stage up to min(B, TILE) in
//   workgroup memory; mode 1 finishes stage `kk` for steps j < TILE after `merge_global`.
// `merge_global` (one thread per 2^span slots): steps j .. j >> (span - 1) of stage kk, j >= TILE.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> centroids: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> node_axis: array<u32>;
@group(0) @binding(4) var<storage, read_write> keys: array<vec2<u32>>;

const TILE: u32 = 2048u;
const PER_THREAD: u32 = 8u; // TILE / 256

var<workgroup> wg_keys: array<vec2<u32>, TILE>;

fn local_step(base: u32, lid: u32, kk: u32, j: u32) {
    for (var i = 0u; i < PER_THREAD / 2u; i++) {
        let lo = pair_low(lid + i * 256u, j);
        let hi = lo + j;
        let a = wg_keys[lo];
        let b = wg_keys[hi];
        if (key_greater(a, b) == ascending(base + lo, kk, pass_params.seg)) {
            wg_keys[lo] = b;
            wg_keys[hi] = a;
        }
    }
    workgroupBarrier();
}

@compute @workgroup_size(256)
fn sort_local(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let base = linear_workgroup(wid, nwg) * TILE;
    let seg = pass_params.seg;
    let fresh = (pass_params.mode & 1u) == 0u;
    for (var i = 0u; i < PER_THREAD; i++) {
        let p = lid.x + i * 256u;
        let v = base + p;
        var e = vec2<u32>(NONE, NONE);
        if (v < params.virtual_len) {
            e = keys[v];
            if (fresh && e.y != NONE) {
                let node = pass_params.first_node + v / seg;
                var axis = 0u;
                if (node + 1u < params.num_tris) {
                    axis = node_axis[node];
                }
                e.x = ordered_bits(centroids[e.y][axis]);
            }
        }
        wg_keys[p] = e;
    }
    workgroupBarrier();
    if (fresh) {
        let top = min(seg, TILE);
        for (var kk = 2u; kk <= top; kk <<= 1u) {
            for (var j = kk >> 1u; j > 0u; j >>= 1u) {
                local_step(base, lid.x, kk, j);
            }
        }
    } else {
        for (var j = TILE >> 1u; j > 0u; j >>= 1u) {
            local_step(base, lid.x, pass_params.kk, j);
        }
    }
    for (var i = 0u; i < PER_THREAD; i++) {
        let p = lid.x + i * 256u;
        let v = base + p;
        if (v < params.virtual_len) {
            keys[v] = wg_keys[p];
        }
    }
}

// Slots one merge_global thread holds: 2^MERGE_STEPS (sizes.rs MERGE_STEPS).
const MERGE_SLOTS: u32 = 8u;

@compute @workgroup_size(256)
fn merge_global(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    // Steps j, j/2, .., j >> (steps - 1) of stage kk: each thread owns the 2^steps slots that
    // differ only in those distance bits, so one pass over memory does `steps` steps.
    let steps = pass_params.span;
    let per = 1u << steps;
    let q = linear_workgroup(wid, nwg) * 256u + lid.x;
    if (q >= params.virtual_len >> steps) {
        return;
    }
    let low = pass_params.j >> (steps - 1u);
    let first = ((q & ~(low - 1u)) << steps) | (q & (low - 1u));
    // Every slot of the group has the same kk bit (kk > j), so one direction.
    let up = ascending(first, pass_params.kk, pass_params.seg);
    var v: array<vec2<u32>, MERGE_SLOTS>;
    for (var c = 0u; c < MERGE_SLOTS; c++) {
        if (c < per) {
            v[c] = keys[first + c * low];
        }
    }
    for (var d = MERGE_SLOTS / 2u; d > 0u; d >>= 1u) {
        if (d < per) {
            for (var c = 0u; c < MERGE_SLOTS; c++) {
                if (c < per && (c & d) == 0u && key_greater(v[c], v[c + d]) == up) {
                    let t = v[c];
                    v[c] = v[c + d];
                    v[c + d] = t;
                }
            }
        }
    }
    for (var c = 0u; c < MERGE_SLOTS; c++) {
        if (c < per) {
            keys[first + c * low] = v[c];
        }
    }
}
