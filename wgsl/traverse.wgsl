// traverse: one thread per leaf, in heap order (spatially coherent), depth-first from the root
// with a private stack (the complete tree's depth L <= 32 bounds it). A thread skips subtrees
// whose largest leaf rank is <= its own, so each overlapping pair is emitted once, by the lower
// rank. Both children of a node are tested together (siblings are adjacent in the heap, so
// their two loads are independent and share cache lines), and only children that pass are
// entered or stacked: half the loop iterations of a node per iteration, each a dependent load. Writes pairs (min triangle, max triangle | ADJACENT_BIT if they share a vertex) and
// keeps counting past cap_pairs so the host learns the exact size needed (slots are reserved
// BATCH pairs at a time). Adds the nodes it tested to counters[C_VISITS] (one atomic per
// thread): the tree's cost, for the rebuild policy. A thread whose loop ends other than on an
// empty stack flags FLAG_LOOP_CUT: some adapters end long loops early (lavapipe after 65,535
// iterations per invocation, reached by a leaf whose box overlaps ~65k others), and a pair
// list cut short must be an error, not a smaller answer.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> nodes: array<Node>;
@group(0) @binding(2) var<storage, read> triangles: array<u32>;
@group(0) @binding(3) var<storage, read_write> pairs: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> counters: array<atomic<u32>>;

const STACK: u32 = 32u;
// Pairs a thread gathers before reserving their slots: one atomic on the shared pair counter
// per BATCH pairs, not per pair (a leaf of dense cloth finds a dozen or more).
const BATCH: u32 = 8u;

// counters[c] += n, flagging a wrap past 2^32 - 1 so a count is never silently small. Returns
// the old value, the first slot reserved. (Here, not in shared/types.wgsl: it names `counters`.)
fn count_add(c: u32, n: u32, flag: u32) -> u32 {
    let old = atomicAdd(&counters[c], n);
    if (old > 0xffffffffu - n) {
        atomicOr(&counters[C_FLAGS], flag);
    }
    return old;
}

fn flush(batch: ptr<function, array<vec2<u32>, BATCH>>, nb: u32) {
    if (nb == 0u) {
        return;
    }
    let base = count_add(C_PAIRS, nb, FLAG_WRAPPED);
    for (var j = 0u; j < nb; j++) {
        if (base + j < params.cap_pairs) {
            pairs[base + j] = (*batch)[j];
        }
    }
}

// A leaf's pair into the batch, flushed when full.
fn emit(batch: ptr<function, array<vec2<u32>, BATCH>>, nb: ptr<function, u32>, me: u32,
        my_tri: vec3<u32>, other: u32) {
    let adjacent = select(0u, ADJACENT_BIT, shares_vertex(my_tri, tri(other)));
    (*batch)[*nb] = vec2<u32>(min(me, other), max(me, other) | adjacent);
    *nb += 1u;
    if (*nb == BATCH) {
        flush(batch, *nb);
        *nb = 0u;
    }
}

fn overlaps(a_lo: vec3<f32>, a_hi: vec3<f32>, b_lo: vec3<f32>, b_hi: vec3<f32>) -> bool {
    return all(a_lo <= b_hi) && all(b_lo <= a_hi);
}

fn tri(t: u32) -> vec3<u32> {
    return vec3<u32>(triangles[3u * t], triangles[3u * t + 1u], triangles[3u * t + 2u]);
}

fn shares_vertex(a: vec3<u32>, b: vec3<u32>) -> bool {
    return any(a == b.xxx) || any(a == b.yyy) || any(a == b.zzz);
}

@compute @workgroup_size(64)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_workgroup(wid, nwg) * 64u + lid.x;
    let k = params.num_tris;
    if (i >= k) {
        return;
    }
    let me = nodes[k - 1u + i];
    let my_tri = tri(me.tri);
    var stack: array<u32, STACK>;
    var sp = 0u;
    var n = 0u;
    var visits = 0u;
    var batch: array<vec2<u32>, BATCH>;
    var nb = 0u;
    // The root first; after it every node in `n` passed its test, and the loop tests its two
    // children. A single leaf is its own root and pairs with nothing.
    let root = nodes[0];
    visits += 1u;
    var finished = k < 2u || !(root.rank > me.rank && overlaps(root.lo, root.hi, me.lo, me.hi));
    loop {
        if (finished) {
            break;
        }
        let l = 2u * n + 1u;
        let a = nodes[l];
        let b = nodes[l + 1u];
        visits += 2u;
        let hit_a = a.rank > me.rank && overlaps(a.lo, a.hi, me.lo, me.hi);
        let hit_b = b.rank > me.rank && overlaps(b.lo, b.hi, me.lo, me.hi);
        // Leaves are the nodes from k - 1 on.
        let inner_a = l + 1u < k;
        let inner_b = l + 2u < k;
        if (hit_a && !inner_a) {
            emit(&batch, &nb, me.tri, my_tri, a.tri);
        }
        if (hit_b && !inner_b) {
            emit(&batch, &nb, me.tri, my_tri, b.tri);
        }
        let go_a = hit_a && inner_a;
        let go_b = hit_b && inner_b;
        if (go_a) {
            if (go_b) {
                stack[sp] = l + 1u;
                sp += 1u;
            }
            n = l;
            continue;
        }
        if (go_b) {
            n = l + 1u;
            continue;
        }
        if (sp == 0u) {
            finished = true;
            break;
        }
        sp -= 1u;
        n = stack[sp];
    }
    flush(&batch, nb);
    count_add(C_VISITS, visits, FLAG_VISITS_WRAPPED);
    if (!finished) {
        atomicOr(&counters[C_FLAGS], FLAG_LOOP_CUT);
    }
}
