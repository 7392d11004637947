// subdivide: splits every internal node of one level between its children by the paper's Eq. 1
// (the left child gets the count that keeps the tree complete) and lays the children's slots
// out for the next level. One thread per slot of the next level (a gather, so every slot is
// written exactly once and padding becomes sentinels).
// Reads keys (this level, sorted), node_range[node]; writes next_keys, node_range[child], and
// leaf_tri[child - (k - 1)] for children holding one triangle.

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> pass_params: PassParams;
@group(0) @binding(2) var<storage, read> keys: array<vec2<u32>>;
@group(0) @binding(3) var<storage, read_write> next_keys: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> node_range: array<vec2<u32>>;
@group(0) @binding(5) var<storage, read_write> leaf_tri: array<u32>;

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let v = linear_workgroup(wid, nwg) * 256u + lid.x;
    if (v >= params.virtual_len) {
        return;
    }
    let seg = pass_params.seg;
    let half = seg >> 1u;
    let child_seg = v / half;
    let q = v % half;
    let s = child_seg >> 1u;
    let node = pass_params.first_node + s;
    var out = vec2<u32>(NONE, NONE);
    if (node + 1u < params.num_tris) {
        let range = node_range[node];
        let lc = left_count(range.y, params.levels - pass_params.level);
        let is_left = (child_seg & 1u) == 0u;
        let count = select(range.y - lc, lc, is_left);
        let src = select(lc + q, q, is_left);
        if (q < count) {
            out = vec2<u32>(0u, keys[s * seg + src].y);
            if (q == 0u) {
                let child = 2u * node + select(2u, 1u, is_left);
                node_range[child] = vec2<u32>(range.x + select(lc, 0u, is_left), count);
                if (count == 1u) {
                    leaf_tri[child + 1u - params.num_tris] = out.y;
                }
            }
        }
    }
    next_keys[v] = out;
}
