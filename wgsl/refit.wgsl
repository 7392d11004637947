// refit: node boxes from the current positions, bottom-up.
// `leaves` (one thread per leaf): the triangle's box, inflated by h/2 plus an outward pad of
//   pad_rel * (|x| + h/2) so f32 rounding never shrinks it below the exact inflated box; flags
//   non-finite positions (a corrupt caller buffer) instead of building on them.
// `internal` (one thread per node of one level, deepest level first): union of the children.
// Writes nodes[] (see Node in shared/types.wgsl).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> positions: array<f32>;
@group(0) @binding(3) var<storage, read> triangles: array<u32>;
@group(0) @binding(4) var<storage, read> leaf_tri: array<u32>;
@group(0) @binding(5) var<storage, read> node_range: array<vec2<u32>>;
@group(0) @binding(6) var<storage, read_write> nodes: array<Node>;
@group(0) @binding(7) var<storage, read_write> counters: array<atomic<u32>>;

fn vertex(i: u32) -> vec3<f32> {
    let o = params.pos_offset + i * params.pos_stride;
    return vec3<f32>(positions[o], positions[o + 1u], positions[o + 2u]);
}

fn all_finite(p: vec3<f32>) -> bool {
    return is_finite_f32(p.x) && is_finite_f32(p.y) && is_finite_f32(p.z);
}

@compute @workgroup_size(256)
fn leaves(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_workgroup(wid, nwg) * 256u + lid.x;
    let k = params.num_tris;
    if (i >= k) {
        return;
    }
    let node = k - 1u + i;
    let t = leaf_tri[i];
    let a = vertex(triangles[3u * t]);
    let b = vertex(triangles[3u * t + 1u]);
    let c = vertex(triangles[3u * t + 2u]);
    if (!(all_finite(a) && all_finite(b) && all_finite(c))) {
        atomicOr(&counters[C_FLAGS], FLAG_NONFINITE);
    }
    let r = params.half_h;
    let lo0 = min(min(a, b), c);
    let hi0 = max(max(a, b), c);
    let lo = (lo0 - r) - (abs(lo0) + r) * params.pad_rel;
    let hi = (hi0 + r) + (abs(hi0) + r) * params.pad_rel;
    nodes[node] = Node(lo, node_range[node].x, hi, t);
}

@compute @workgroup_size(256)
fn internal(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let i = linear_workgroup(wid, nwg) * 256u + lid.x;
    let node = pass_params.first_node + i;
    if (i >= pass_params.node_count || node + 1u >= params.num_tris) {
        return;
    }
    let l = nodes[2u * node + 1u];
    let r = nodes[2u * node + 2u];
    nodes[node] = Node(min(l.lo, r.lo), r.rank, max(l.hi, r.hi), NONE);
}
