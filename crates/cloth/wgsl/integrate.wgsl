// integrate: Verlet prediction. x_prev <- x; x <- x + damping (x - x_prev) + g dt^2, the step
// length clamped to max_step (so no surface moves further than the contact distance h can
// catch between two detections). Pinned vertices (inverse mass 0) follow their kinematic
// target: group 1 stays at rest, group 2 turns by twist.x about the x axis and shifts along x.
// Inputs: params, rest (xyz, w = pin group). In/out: pos, prev. One thread per vertex.

@group(0) @binding(0) var<uniform> params: StepParams;
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> prev: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> rest: array<vec4<f32>>;

fn pin_target(r: vec3<f32>, group: u32) -> vec3<f32> {
    if group != 2u {
        return r;
    }
    let a = params.twist.x;
    let y = r.y - params.twist.z;
    let z = r.z - params.twist.w;
    let c = cos(a);
    let s = sin(a);
    return vec3<f32>(r.x + params.twist.y, params.twist.z + c * y - s * z, params.twist.w + s * y + c * z);
}

@compute @workgroup_size(64)
fn integrate(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = stride_of(groups);
    for (var i = index_of(gid, groups); i < params.num_verts; i += stride) {
        let x = pos[i];
        let xp = prev[i].xyz;
        let group = u32(rest[i].w);
        prev[i] = x;
        if group != 0u {
            pos[i] = vec4<f32>(pin_target(rest[i].xyz, group), x.w);
            continue;
        }
        var v = (x.xyz - xp) * params.damping + params.gravity.xyz * (params.dt * params.dt);
        let len = length(v);
        if len > params.max_step {
            v = v * (params.max_step / len);
        }
        pos[i] = vec4<f32>(x.xyz + v, x.w);
    }
}
