// radix_sort: axis_split's one sort. Three arrays of 2^L slots (axis_keys), array a holding
// triangles 0..k as (ordered_bits of the centroid on axis a, triangle), sorted by that key with
// ties in triangle order: an LSD radix sort of 4-bit digits, 8 passes, each stable (so ties keep
// the triangle order they start in). Slots k..2^L of each array are not written: axis_split
// reads none of them. A bitonic network over the padded 3 * 2^L slots took 28 dispatches of
// log^2 work at 1M triangles; this is 9 of linear work (16 past
// Schedule::radix_fused_max_triangles, a count per pass).
// Tile histograms: pass p's at counts[region(p) + (a * 16 + d) * tiles + tile] (bound over
//   split_scan, which axis_split fills only after the sort).
// `count` (one workgroup per TILE slots of one array): the tile's histogram of the pass's digit,
//   before pass 0 only when the scatters count the next pass's (pass_params.mode bit 1), else
//   before every pass.
// `scatter` (the same tiles): each thread holds ITEMS consecutive slots, so serial order within
//   a thread plus a scan across threads is the slot order. A slot goes to: array a's start +
//   the slots of smaller digits in that array + those of its digit in earlier tiles (both from
//   the pass's histograms, summed by the workgroup) + those in earlier threads of its tile (a
//   scan of the per-thread digit counts in workgroup memory) + those earlier in its own thread.
//   With mode bit 1 it also counts the next pass's histograms (no count dispatch for that
//   pass): the slots of one digit land as one run of at most TILE, so in at most two of the
//   next pass's tiles; per (digit, which of the two, next digit) a workgroup count, added to the
//   next region once (regions 1..7 cleared before the sort). Faster where a pass's count is
//   mostly dispatch cost; on 1M triangles the atomic flushes cost more than the count.
// Pass 0 (mode bit 0) makes the keys from the centroids; pass p reads digit p (pass_params.j: the
// shift), from axis_keys into next_axis_keys (the bind groups' parity alternates per pass, so
// pass 7 writes the array axis_split's level 0 reads). Mirrored in src/cpu/radix_sort.rs.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> centroids: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> axis_keys: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> next_axis_keys: array<vec2<u32>>;

const WG: u32 = 256u;
// Slots per thread and per workgroup (sizes.rs RADIX_TILE).
const ITEMS: u32 = 8u;
const TILE: u32 = 2048u;
const DIGITS: u32 = 16u;

fn tiles() -> u32 {
    return (params.num_tris + TILE - 1u) / TILE;
}

// Slot i (< k) of array a as this pass reads it.
fn item(a: u32, i: u32) -> vec2<u32> {
    if ((pass_params.mode & 1u) != 0u) {
        return vec2<u32>(ordered_bits(centroids[i][a]), i);
    }
    return axis_keys[a * params.virtual_len + i];
}

// The workgroup's array and tile (the grid is 3 * tiles() workgroups, folded; x = 3 past it).
fn array_tile(wid: vec3<u32>, nwg: vec3<u32>) -> vec2<u32> {
    let g = linear_workgroup(wid, nwg);
    let t = tiles();
    return select(vec2<u32>(g / t, g % t), vec2<u32>(3u, 0u), g >= 3u * t);
}

fn digit(key: u32) -> u32 {
    return (key >> pass_params.j) & (DIGITS - 1u);
}

// The scatter counts the next pass's histograms.
fn counts_next() -> bool {
    return (pass_params.mode & 2u) != 0u;
}

// First word of pass `shift / 4`'s histograms.
fn region(shift: u32) -> u32 {
    return (shift / 4u) * 3u * DIGITS * tiles();
}

var<workgroup> wg_hist: array<atomic<u32>, DIGITS>;

@compute @workgroup_size(256)
fn count(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let at = array_tile(wid, nwg);
    if (at.x >= 3u) {
        return;
    }
    let a = at.x;
    let tile = at.y;
    let t = tiles();
    if (lid.x < DIGITS) {
        atomicStore(&wg_hist[lid.x], 0u);
    }
    workgroupBarrier();
    for (var c = 0u; c < ITEMS; c++) {
        let i = tile * TILE + c * WG + lid.x;
        if (i < params.num_tris) {
            atomicAdd(&wg_hist[digit(item(a, i).x)], 1u);
        }
    }
    workgroupBarrier();
    if (lid.x < DIGITS) {
        atomicStore(&counts[region(pass_params.j) + (a * DIGITS + lid.x) * t + tile],
            atomicLoad(&wg_hist[lid.x]));
    }
}

// Per-thread digit counts, two 16-bit halves per word: entry (d % 8) * WG + thread holds digit
// d in the low half for d < 8, in the high half for d >= 8 (a tile's total, 2048, fits a half,
// so one scan of the words scans both halves). 8 KiB, where 16 words per thread would fill all
// of WebGPU's 16 KiB.
var<workgroup> wg_cnt: array<u32, 2048>;
var<workgroup> wg_sums: array<u32, WG>;
var<workgroup> wg_part: array<vec2<u32>, WG>;
var<workgroup> wg_base: array<u32, DIGITS>;
// The next pass's counts of this tile's slots: (digit * 2 + which of its run's two tiles) * 16
// + next digit.
var<workgroup> wg_next: array<atomic<u32>, 512>;

fn half_shift(d: u32) -> u32 {
    return (d >> 3u) * 16u;
}

@compute @workgroup_size(256)
fn scatter(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let at = array_tile(wid, nwg);
    if (at.x >= 3u) {
        return;
    }
    let a = at.x;
    let tile = at.y;
    let t = tiles();
    let k = params.num_tris;
    let first = tile * TILE + lid.x * ITEMS;
    atomicStore(&wg_next[lid.x], 0u);
    atomicStore(&wg_next[lid.x + WG], 0u);
    var keys: array<vec2<u32>, ITEMS>;
    var mine: array<u32, 8>;
    for (var c = 0u; c < ITEMS; c++) {
        if (first + c < k) {
            keys[c] = item(a, first + c);
            let d = digit(keys[c].x);
            mine[d & 7u] += 1u << half_shift(d);
        }
    }
    for (var d = 0u; d < 8u; d++) {
        wg_cnt[d * WG + lid.x] = mine[d];
    }
    workgroupBarrier();
    // Exclusive scan of wg_cnt in index order: 8 entries per thread, then across threads.
    var run = 0u;
    var local: array<u32, 8>;
    for (var c = 0u; c < 8u; c++) {
        local[c] = run;
        run += wg_cnt[8u * lid.x + c];
    }
    wg_sums[lid.x] = run;
    workgroupBarrier();
    for (var d = 1u; d < WG; d *= 2u) {
        var add = 0u;
        if (lid.x >= d) {
            add = wg_sums[lid.x - d];
        }
        workgroupBarrier();
        wg_sums[lid.x] += add;
        workgroupBarrier();
    }
    let before = wg_sums[lid.x] - run;
    for (var c = 0u; c < 8u; c++) {
        wg_cnt[8u * lid.x + c] = before + local[c];
    }
    // Digit d's slots in earlier tiles (x) and in the whole array (y): 16 threads per digit.
    let d_sum = lid.x / 16u;
    var acc = vec2<u32>(0u);
    for (var s = lid.x % 16u; s < t; s += 16u) {
        let v = atomicLoad(&counts[region(pass_params.j) + (a * DIGITS + d_sum) * t + s]);
        acc += vec2<u32>(select(0u, v, s < tile), v);
    }
    wg_part[lid.x] = acc;
    workgroupBarrier();
    for (var w = 8u; w > 0u; w >>= 1u) {
        if (lid.x % 16u < w) {
            wg_part[lid.x] += wg_part[lid.x + w];
        }
        workgroupBarrier();
    }
    if (lid.x == 0u) {
        var sum = a * params.virtual_len;
        for (var d = 0u; d < DIGITS; d++) {
            wg_base[d] = sum + wg_part[d * 16u].x;
            sum += wg_part[d * 16u].y;
        }
    }
    workgroupBarrier();
    // The scan at (d, thread) less the scan at (d, thread 0): digit d's slots in earlier
    // threads (the scan is monotone, so the packed difference borrows nothing).
    var seen: array<u32, 8>;
    for (var c = 0u; c < ITEMS; c++) {
        if (first + c < k) {
            let d = digit(keys[c].x);
            let e = (d & 7u) * WG;
            let sh = half_shift(d);
            let earlier = ((wg_cnt[e + lid.x] - wg_cnt[e]) >> sh) & 0xffffu;
            let own = (seen[d & 7u] >> sh) & 0xffffu;
            seen[d & 7u] += 1u << sh;
            let dest = wg_base[d] + earlier + own;
            next_axis_keys[dest] = keys[c];
            if (counts_next()) {
                let run = (wg_base[d] - a * params.virtual_len) / TILE;
                let which = (dest - a * params.virtual_len) / TILE - run;
                let next = (keys[c].x >> (pass_params.j + 4u)) & (DIGITS - 1u);
                atomicAdd(&wg_next[(d * 2u + which) * DIGITS + next], 1u);
            }
        }
    }
    if (!counts_next()) {
        return;
    }
    workgroupBarrier();
    let next_region = region(pass_params.j + 4u);
    for (var b = lid.x; b < 512u; b += WG) {
        let v = atomicLoad(&wg_next[b]);
        if (v != 0u) {
            let d = b / (2u * DIGITS);
            let run = (wg_base[d] - a * params.virtual_len) / TILE;
            let next_tile = run + (b / DIGITS) % 2u;
            atomicAdd(&counts[next_region + (a * DIGITS + b % DIGITS) * t + next_tile], v);
        }
    }
}
