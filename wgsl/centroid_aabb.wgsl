// centroid_aabb: triangle centroids, the level-0 sort layout, and per-node centroid bounds.
//
// `centroids` (one thread per slot of the padded layout, grid-stride):
//   reads positions, triangles; writes centroids[t] = p0 + p1 + p2 (3x the centroid: same
//   order, one rounding fewer), keys[v] = (0, v) for v < k and sentinels up to 2^L (for the
//   per-level sort: with axis_split, whose arrays reach subtree directly, keys is a stub and
//   stays unwritten), the root's range, and the single leaf when k = 1.
// `bounds` (one thread per slot of level `pass.level`): reads the level's layout and atomically
//   widens node_bounds[node] (ordered-bit encoding; min stored complemented so zero-clear works).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> positions: array<f32>;
@group(0) @binding(3) var<storage, read> triangles: array<u32>;
@group(0) @binding(4) var<storage, read_write> centroids: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> keys: array<vec2<u32>>;
@group(0) @binding(6) var<storage, read_write> node_range: array<vec2<u32>>;
@group(0) @binding(7) var<storage, read_write> leaf_tri: array<u32>;

fn vertex(i: u32) -> vec3<f32> {
    let o = params.pos_offset + i * params.pos_stride;
    return vec3<f32>(positions[o], positions[o + 1u], positions[o + 2u]);
}

@compute @workgroup_size(256)
fn centroids_main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let k = params.num_tris;
    let stride = nwg.x * 256u;
    let per_level = arrayLength(&keys) >= params.virtual_len;
    for (var v = gid.x; v < params.virtual_len; v += stride) {
        if (v < k) {
            let a = vertex(triangles[3u * v]);
            let b = vertex(triangles[3u * v + 1u]);
            let c = vertex(triangles[3u * v + 2u]);
            centroids[v] = vec4<f32>((a + b) + c, 0.0);
        }
        if (per_level) {
            keys[v] = select(vec2<u32>(NONE, NONE), vec2<u32>(0u, v), v < k);
        }
    }
    if (gid.x == 0u) {
        node_range[0] = vec2<u32>(0u, k);
        if (k == 1u) {
            leaf_tri[0] = 0u;
        }
    }
}

@group(0) @binding(8) var<storage, read_write> node_bounds: array<atomic<u32>>;

var<workgroup> wg_bounds: array<array<u32, 6>, 256>;

@compute @workgroup_size(256)
fn bounds(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let v = linear_workgroup(wid, nwg) * 256u + lid.x;
    let seg = pass_params.seg;
    var e = vec2<u32>(NONE, NONE);
    if (v < params.virtual_len) {
        e = keys[v];
    }
    // Encoded so that "widen" is atomicMax on every component and zero means empty.
    var enc = array<u32, 6>(0u, 0u, 0u, 0u, 0u, 0u);
    if (e.y != NONE) {
        enc = encode_bounds(centroids[e.y].xyz);
    }
    // Nodes are aligned blocks of `seg` slots, so a workgroup holds one node (seg >= 256) or
    // whole nodes: a segmented tree reduction, then one atomic per node per component.
    wg_bounds[lid.x] = enc;
    workgroupBarrier();
    let span = min(seg, 256u);
    for (var s = 1u; s < span; s <<= 1u) {
        if ((lid.x & (2u * s - 1u)) == 0u) {
            wg_bounds[lid.x] = widen(wg_bounds[lid.x], wg_bounds[lid.x + s]);
        }
        workgroupBarrier();
    }
    let node = pass_params.first_node + v / seg;
    if ((lid.x & (span - 1u)) == 0u && v < params.virtual_len && node + 1u < params.num_tris) {
        for (var i = 0u; i < 6u; i++) {
            if (wg_bounds[lid.x][i] != 0u) {
                atomicMax(&node_bounds[6u * node + i], wg_bounds[lid.x][i]);
            }
        }
    }
}
