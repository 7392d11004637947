// longest_axis: the split axis of every internal node of one level.
// Reads node_bounds (centroid_aabb's encoding); writes node_axis[node] in {0, 1, 2}: the axis of
// largest centroid extent, the lowest axis on ties (deterministic). One thread per node.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> node_bounds: array<u32>;
@group(0) @binding(3) var<storage, read_write> node_axis: array<u32>;

@compute @workgroup_size(256)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
) {
    let node = pass_params.first_node + gid.x;
    if (gid.x >= pass_params.node_count || node + 1u >= params.num_tris) {
        return;
    }
    let o = 6u * node;
    let axis = split_axis(array<u32, 6>(node_bounds[o], node_bounds[o + 1u], node_bounds[o + 2u],
        node_bounds[o + 3u], node_bounds[o + 4u], node_bounds[o + 5u]));
    node_axis[node] = axis;
}
