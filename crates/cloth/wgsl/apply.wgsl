// apply: moves each free vertex by relax x its mean accumulated correction (Jacobi averaging of
// the respond pass), keeping (1 - friction) of the tangential part of its step, and marks it in
// `touched`: bit 0 after a self contact, bit 1 after cloth-object contacts only (the renderer
// shows bit 0). Inputs: params, prev, accum.
// In/out: pos, touched. One thread per vertex.

@group(0) @binding(0) var<uniform> params: StepParams;
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> prev: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> accum: array<i32>;
@group(0) @binding(4) var<storage, read_write> touched: array<u32>;

@compute @workgroup_size(64)
fn apply(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = stride_of(groups);
    for (var i = index_of(gid, groups); i < params.num_verts; i += stride) {
        let raw = accum[4u * i + 3u];
        // Self contacts count 1 each, cloth-object ones 65536 (respond's OBJECT_UNIT).
        let cnt = (raw & 0xffff) + (raw >> 16u);
        let x = pos[i];
        if cnt == 0 || x.w <= 0.0 {
            continue;
        }
        let sum = vec3<f32>(f32(accum[4u * i]), f32(accum[4u * i + 1u]), f32(accum[4u * i + 2u]));
        let d = sum * (params.relax / (params.fixed_scale * f32(cnt)));
        var y = x.xyz + d;
        let len = length(d);
        if len > 0.0 {
            let n = d / len;
            let step = y - prev[i].xyz;
            y = y - (step - n * dot(step, n)) * params.friction;
        }
        pos[i] = vec4<f32>(y, x.w);
        touched[i] = touched[i] | select(2u, 1u, (raw & 0xffff) > 0);
    }
}
