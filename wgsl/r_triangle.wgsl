// r_triangle: representative-triangle ownership (Curtis et al. 2008, the paper's min-index rule):
// every vertex and every edge belongs to its incident triangle of smallest index, so a triangle
// pair tests only the features its two triangles own and each feature pair is tested once.
// `claim` (one thread per triangle): atomicMax(owner, ~t) == ~min(t) over incident triangles;
//   owners start at 0 (cleared in the encoder), which no ~t equals for t < 2^32 - 1.
// `mark` (one thread per triangle): owned[t] bits 0..2 = vertices tri[s], bits 3..5 = edges
//   (tri[s], tri[s+1]) that t owns; all six bits when ownership is off (the A/B test of the rule).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> triangles: array<u32>;
@group(0) @binding(2) var<storage, read> tri_edges: array<u32>;
@group(0) @binding(3) var<storage, read_write> vertex_owner: array<atomic<u32>>;
@group(0) @binding(4) var<storage, read_write> edge_owner: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> owned: array<u32>;

@compute @workgroup_size(256)
fn claim(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let t = linear_workgroup(wid, nwg) * 256u + lid.x;
    if (t >= params.num_tris) {
        return;
    }
    for (var s = 0u; s < 3u; s++) {
        atomicMax(&vertex_owner[triangles[3u * t + s]], ~t);
        atomicMax(&edge_owner[tri_edges[3u * t + s]], ~t);
    }
}

@compute @workgroup_size(256)
fn mark(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let t = linear_workgroup(wid, nwg) * 256u + lid.x;
    if (t >= params.num_tris) {
        return;
    }
    var mask = 0u;
    for (var s = 0u; s < 3u; s++) {
        if (atomicLoad(&vertex_owner[triangles[3u * t + s]]) == ~t) {
            mask |= 1u << s;
        }
        if (atomicLoad(&edge_owner[tri_edges[3u * t + s]]) == ~t) {
            mask |= 8u << s;
        }
    }
    if (params.ownership == 0u) {
        mask = 0x3fu;
    }
    owned[t] = mask;
}
