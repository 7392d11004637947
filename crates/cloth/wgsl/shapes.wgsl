// shapes: the scene's analytic obstacles (sphere, ground plane, two walls x = wall_lo and
// x = wall_hi), each keeping free vertices h outside; a vertex pushed by the ground keeps
// (1 - friction) of its tangential step. Inputs: params, prev. In/out: pos. One thread per vertex.

@group(0) @binding(0) var<uniform> params: StepParams;
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> prev: array<vec4<f32>>;

@compute @workgroup_size(64)
fn shapes(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = stride_of(groups);
    for (var i = index_of(gid, groups); i < params.num_verts; i += stride) {
        let x4 = pos[i];
        if x4.w <= 0.0 {
            continue;
        }
        var x = x4.xyz;
        let h = params.h;
        if (params.shapes & SHAPE_SPHERE) != 0u {
            let d = x - params.sphere.xyz;
            let r = params.sphere.w + h;
            let len = length(d);
            if len < r && len > 0.0 {
                x = params.sphere.xyz + d * (r / len);
            }
        }
        if (params.shapes & SHAPE_WALLS) != 0u {
            x.x = clamp(x.x, params.wall_lo + h, params.wall_hi - h);
        }
        if (params.shapes & SHAPE_GROUND) != 0u && x.y < params.ground_y + h {
            let p = prev[i].xyz;
            x = vec3<f32>(mix(x.x, p.x, params.friction), params.ground_y + h, mix(x.z, p.z, params.friction));
        }
        pos[i] = vec4<f32>(x, x4.w);
    }
}
