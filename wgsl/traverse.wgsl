// traverse: one thread per leaf, in heap order (spatially coherent), depth-first from the root
// with a private stack. A thread skips subtrees whose largest leaf rank is <= its own, so each
// overlapping pair is emitted once, by the lower rank. Only nodes that pass are entered or
// stacked. An iteration at a node that passed tests:
// `main`: both children (siblings are adjacent in the heap: independent loads, one cache line).
// `wide`: its four grandchildren (four adjacent nodes, 128 bytes), or a child itself where it
//   is a leaf. A grandchild's box and rank lie within its parent's, so skipping the parent's
//   test loses nothing; it halves a walk's dependent-load iterations and tests 9-22 % fewer
//   nodes (CPU counts, tests/gpu.rs walk_counts_at_scale). An iteration descends two
//   levels and stacks at most 3 nodes: 3 * ceil(L / 2) <= STACK for depth L <= 32. Faster
//   where a frame waits on its walks' latency (small meshes), not where the tree's memory
//   traffic bounds them (1M triangles) nor on lavapipe, whose SIMD lanes pay each
//   iteration's four gathers: Schedule::traverse_wide_max_triangles.
// Writes pairs (min triangle, max triangle) and keeps counting past cap_pairs so the host
// learns the exact size needed (slots are reserved BATCH pairs at a time). Which pairs share a
// vertex (ADJACENT_BIT) the narrow phase marks: it loads both triangles anyway, where here the
// other's load sat on every walk's path (the traverse pass 3-15 % faster without it,
// nvidia-h200/ab_adjacent_in_narrow_phase.txt). Adds the nodes it tested to counters[C_VISITS]
// (one atomic per thread): the tree's cost, for the rebuild policy. A thread whose loop ends
// other than on an empty stack flags FLAG_LOOP_CUT: some adapters end long loops early
// (lavapipe after 65,535 iterations per invocation, reached by a leaf whose box overlaps ~65k
// others), and a pair list cut short must be an error, not a smaller answer.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> nodes: array<Node>;
@group(0) @binding(3) var<storage, read_write> pairs: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> counters: array<atomic<u32>>;

const STACK: u32 = 48u;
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
        other: u32) {
    (*batch)[*nb] = vec2<u32>(min(me, other), max(me, other));
    *nb += 1u;
    if (*nb == BATCH) {
        flush(batch, *nb);
        *nb = 0u;
    }
}

// An internal node that passed: entered next, the one held before it stacked.
fn take(stack: ptr<function, array<u32, STACK>>, sp: ptr<function, u32>, next: ptr<function, u32>,
        c: u32) {
    if (*next != NONE) {
        (*stack)[*sp] = *next;
        *sp += 1u;
    }
    *next = c;
}

fn overlaps(a_lo: vec3<f32>, a_hi: vec3<f32>, b_lo: vec3<f32>, b_hi: vec3<f32>) -> bool {
    return all(a_lo <= b_hi) && all(b_lo <= a_hi);
}

@compute @workgroup_size(64)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    walk(linear_workgroup(wid, nwg) * 64u + lid.x, false);
}

@compute @workgroup_size(64)
fn wide(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    walk(linear_workgroup(wid, nwg) * 64u + lid.x, true);
}

// Leaf i's walk. `wide` is a literal at each call (the two entry points), so neither carries
// the other's loads.
fn walk(i: u32, wide: bool) {
    let k = params.num_tris;
    if (i >= k) {
        return;
    }
    let me = nodes[k - 1u + i];
    var stack: array<u32, STACK>;
    var sp = 0u;
    var n = 0u;
    var visits = 0u;
    var batch: array<vec2<u32>, BATCH>;
    var nb = 0u;
    // The root first; after it every node in `n` passed its test and is internal. A single
    // leaf is its own root and pairs with nothing.
    let root = nodes[0];
    visits += 1u;
    var finished = k < 2u || !(root.rank > me.rank && overlaps(root.lo, root.hi, me.lo, me.hi));
    loop {
        if (finished) {
            break;
        }
        // Leaves are the nodes from k - 1 on. The nodes to test: the two children; `wide`, in
        // place of an internal child its two (g..g+3 where both are internal).
        let l = 2u * n + 1u;
        let g = 2u * l + 1u;
        let ga = wide && l + 1u < k;
        let gb = wide && l + 2u < k;
        let c0 = select(l, g, ga);
        let c1 = select(l + 1u, g + 1u, ga);
        let c2 = select(l + 1u, g + 2u, gb);
        let c3 = g + 3u;
        let n0 = nodes[c0];
        let n1 = nodes[c1];
        var n2 = n0;
        var n3 = n0;
        if (wide) {
            n2 = nodes[c2];
            n3 = nodes[select(c0, c3, gb)];
        }
        visits += select(select(2u, 3u, ga), 4u, gb);
        // Straight-line, not a loop over an array of the four: a private array indexed in a
        // loop made lavapipe's traversal 4x slower.
        let hit = vec4<bool>(n0.rank > me.rank && overlaps(n0.lo, n0.hi, me.lo, me.hi),
            n1.rank > me.rank && overlaps(n1.lo, n1.hi, me.lo, me.hi),
            ga && n2.rank > me.rank && overlaps(n2.lo, n2.hi, me.lo, me.hi),
            gb && n3.rank > me.rank && overlaps(n3.lo, n3.hi, me.lo, me.hi));
        let leaf = vec4<bool>(c0 + 1u >= k, c1 + 1u >= k, c2 + 1u >= k, c3 + 1u >= k);
        if (any(hit & leaf)) {
            if (hit.x && leaf.x) {
                emit(&batch, &nb, me.tri, n0.tri);
            }
            if (hit.y && leaf.y) {
                emit(&batch, &nb, me.tri, n1.tri);
            }
            if (hit.z && leaf.z) {
                emit(&batch, &nb, me.tri, n2.tri);
            }
            if (hit.w && leaf.w) {
                emit(&batch, &nb, me.tri, n3.tri);
            }
        }
        var next = NONE;
        if (hit.x && !leaf.x) {
            take(&stack, &sp, &next, c0);
        }
        if (hit.y && !leaf.y) {
            take(&stack, &sp, &next, c1);
        }
        if (hit.z && !leaf.z) {
            take(&stack, &sp, &next, c2);
        }
        if (hit.w && !leaf.w) {
            take(&stack, &sp, &next, c3);
        }
        if (next != NONE) {
            n = next;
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
