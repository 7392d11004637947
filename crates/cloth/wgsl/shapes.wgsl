// shapes: the step-length clamp, then the scene's analytic obstacles (sphere, ground plane, two walls x = wall_lo and
// x = wall_hi), each keeping free vertices h outside; a vertex pushed by the sphere or the
// ground keeps (1 - friction) of the tangential part of its step. Inputs: params, prev. In/out: pos. One thread per vertex.

@group(0) @binding(0) var<uniform> params: StepParams;
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> prev: array<vec4<f32>>;

// Keeps (1 - friction) of the tangential part (to normal n) of the step prev -> x.
fn rub(x: vec3<f32>, p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let step = x - p;
    return x - (step - n * dot(step, n)) * params.friction;
}

@compute @workgroup_size(64)
fn shapes(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = stride_of(groups);
    for (var i = index_of(gid, groups); i < params.num_verts; i += stride) {
        let x4 = pos[i];
        if x4.w <= 0.0 {
            continue;
        }
        // The whole predicted step (integrate + stretch) is clamped to max_step, so two surfaces
        // close in by at most 2 max_step < h before the detection sees them.
        let p0 = prev[i].xyz;
        var x = x4.xyz;
        let len0 = length(x - p0);
        if len0 > params.max_step {
            x = p0 + (x - p0) * (params.max_step / len0);
        }
        let h = params.h;
        if (params.shapes & SHAPE_SPHERE) != 0u {
            let d = x - params.sphere.xyz;
            let r = params.sphere.w + h;
            let len = length(d);
            if len < r && len > 0.0 {
                x = rub(params.sphere.xyz + d * (r / len), prev[i].xyz, d / len);
            }
        }
        if (params.shapes & SHAPE_WALLS) != 0u {
            x.x = clamp(x.x, params.wall_lo + h, params.wall_hi - h);
        }
        if (params.shapes & SHAPE_GROUND) != 0u && x.y < params.ground_y + h {
            x = rub(vec3<f32>(x.x, params.ground_y + h, x.z), prev[i].xyz, vec3<f32>(0.0, 1.0, 0.0));
        }
        pos[i] = vec4<f32>(x, x4.w);
    }
}
