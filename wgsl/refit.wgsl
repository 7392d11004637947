// refit: node boxes from the current positions, bottom-up.
// `chunk` (one dispatch per 9 levels, deepest first): a leaf's box is its triangle's, inflated by
//   h/2 plus an outward pad of pad_rel * (|x| + h/2) so f32 rounding never shrinks it below the
//   exact inflated box (non-finite positions, a corrupt caller buffer, are flagged instead of
//   built on); an internal node's box is the union of its children's. With CCD (cap_ccd > 0) a
//   leaf's box covers its triangle at the start and at the end of the step (the swept box: by
//   linear motion the triangle stays inside it), before the same inflation.
// Writes nodes[] (see Node in shared/types.wgsl).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> positions: array<f32>;
@group(0) @binding(3) var<storage, read> triangles: array<u32>;
@group(0) @binding(4) var<storage, read> leaf_tri: array<u32>;
@group(0) @binding(5) var<storage, read> node_range: array<vec2<u32>>;
@group(0) @binding(6) var<storage, read_write> nodes: array<Node>;
@group(0) @binding(7) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(8) var<storage, read> end_positions: array<f32>;

fn vertex(i: u32) -> vec3<f32> {
    let o = params.pos_offset + i * params.pos_stride;
    return vec3<f32>(positions[o], positions[o + 1u], positions[o + 2u]);
}

fn end_vertex(i: u32) -> vec3<f32> {
    let o = params.end_offset + i * params.pos_stride;
    return vec3<f32>(end_positions[o], end_positions[o + 1u], end_positions[o + 2u]);
}

fn all_finite(p: vec3<f32>) -> bool {
    return is_finite_f32(p.x) && is_finite_f32(p.y) && is_finite_f32(p.z);
}

// `swept` is a literal at each call (the two entry points), so the static refit carries no CCD
// branch: on lavapipe the untaken uniform branch cost 10-50% of the refit.
fn leaf(node: u32, swept: bool) -> Node {
    let t = leaf_tri[node + 1u - params.num_tris];
    let a = vertex(triangles[3u * t]);
    let b = vertex(triangles[3u * t + 1u]);
    let c = vertex(triangles[3u * t + 2u]);
    if (!(all_finite(a) && all_finite(b) && all_finite(c))) {
        atomicOr(&counters[C_FLAGS], FLAG_NONFINITE);
    }
    var lo0 = min(min(a, b), c);
    var hi0 = max(max(a, b), c);
    if (swept) {
        let a1 = end_vertex(triangles[3u * t]);
        let b1 = end_vertex(triangles[3u * t + 1u]);
        let c1 = end_vertex(triangles[3u * t + 2u]);
        if (!(all_finite(a1) && all_finite(b1) && all_finite(c1))) {
            atomicOr(&counters[C_FLAGS], FLAG_NONFINITE);
        }
        lo0 = min(lo0, min(min(a1, b1), c1));
        hi0 = max(hi0, max(max(a1, b1), c1));
    }
    let r = params.half_h;
    let lo = (lo0 - r) - (abs(lo0) + r) * params.pad_rel;
    let hi = (hi0 + r) + (abs(hi0) + r) * params.pad_rel;
    return Node(lo, node_range[node].x, hi, t);
}

fn union_of(l: Node, r: Node) -> Node {
    return Node(min(l.lo, r.lo), r.rank, max(l.hi, r.hi), NONE);
}

var<workgroup> wg_nodes: array<Node, 256>;

// Workgroup w owns positions [256w, 256w + 256) of level `pass.level` and their ancestors
// `pass.span - 1` levels up (256 >> s positions at step s), kept in workgroup memory: one
// dispatch per 9 levels instead of one per level, which is what a frame's refit costs on a
// discrete GPU (a few microseconds per dispatch, next to nanoseconds of work per node).
@compute @workgroup_size(256)
fn chunk(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    refit_chunk(lid, wid, nwg, false);
}

// The same over swept boxes (with CCD: the step's start and end positions).
@compute @workgroup_size(256)
fn chunk_swept(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    refit_chunk(lid, wid, nwg, true);
}

fn refit_chunk(lid: vec3<u32>, wid: vec3<u32>, nwg: vec3<u32>, swept: bool) {
    let w = linear_workgroup(wid, nwg);
    let k = params.num_tris;
    let last = 2u * k - 2u;
    for (var s = 0u; s < pass_params.span; s++) {
        let level = pass_params.level - s;
        let node = (1u << level) - 1u + ((w * 256u) >> s) + lid.x;
        let live = lid.x < (256u >> s) && node <= last;
        var out: Node;
        if (live) {
            if (node + 1u >= k) {
                out = leaf(node, swept);
            } else if (s == 0u) {
                // Children of the chunk's deepest level: written by the previous dispatch.
                out = union_of(nodes[2u * node + 1u], nodes[2u * node + 2u]);
            } else {
                out = union_of(wg_nodes[2u * lid.x], wg_nodes[2u * lid.x + 1u]);
            }
        }
        workgroupBarrier();
        if (live) {
            wg_nodes[lid.x] = out;
            nodes[node] = out;
        }
        workgroupBarrier();
    }
}
