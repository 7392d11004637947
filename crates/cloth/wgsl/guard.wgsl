// guard (Scene::ccd): the step stops short of its earliest impact. After the response, a second
// detector with CCD at thickness 0 finds the earliest time t at which any two of the cloth's
// features (or a cloth feature and an obstacle's) may touch on the straight path from prev (the step's start) to pos; the whole cloth
// then moves SAFETY * t of its step. That path is a prefix of the checked one, ending before
// its earliest impact, so the cloth's step tunnels nowhere (IPC's CCD-filtered step, in one
// round).
// `earliest` (one thread per impact record, grid-stride): the smallest t of both impact lists,
//   as an atomic max of its complemented bits (0 = no impact). Lists that overflowed, a
//   traversal cut short or a wrapped counter count as an impact at t = 0: the step is undone
//   rather than trusted.
// `earliest_object` (with an obstacle: the cloth-object impact lists, the same way). The
//   obstacle stands where the step leaves it: the guard stops the cloth, not kinematic walls,
//   so the cloth's own motion is what it checks (a wall's sweep through a resting cloth is the
//   proximity response's and the step clamp's to handle).
// `stop_short` (one thread per vertex): pos = prev + (pos - prev) * SAFETY * t when there was one.
// Inputs: guard params, the guard detector's counters and impact lists. In/out: pos, earliest.

struct GuardParams {
    num_verts: u32,
    cap_pairs: u32,
    cap_ccd: u32,
    cap_object_pairs: u32,
    cap_object_ccd: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> guard: GuardParams;
@group(0) @binding(1) var<storage, read> counters: array<u32>;
@group(0) @binding(2) var<storage, read> vf_ccd: array<VertexFaceCcd>;
@group(0) @binding(3) var<storage, read> ee_ccd: array<EdgeEdgeCcd>;
@group(0) @binding(4) var<storage, read_write> first: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> prev: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ovf_ccd: array<ObstacleVertexFaceCcd>;
@group(0) @binding(8) var<storage, read> ofv_ccd: array<ObstacleFaceVertexCcd>;
@group(0) @binding(9) var<storage, read> oee_ccd: array<ObstacleEdgeEdgeCcd>;

// Share of the way to the earliest impact a stopped step takes.
const SAFETY: f32 = 0.8;

fn note(t: f32) {
    atomicMax(&first[0], ~bitcast<u32>(max(t, 0.0)));
}

@compute @workgroup_size(64)
fn earliest(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = stride_of(groups);
    let start = index_of(gid, groups);
    let nvf = counters[C_VF_CCD];
    let nee = counters[C_EE_CCD];
    let short = counters[C_PAIRS] > guard.cap_pairs || nvf > guard.cap_ccd || nee > guard.cap_ccd
        || (counters[C_FLAGS] & (FLAG_LOOP_CUT | FLAG_WRAPPED)) != 0u;
    if short && start == 0u {
        note(0.0);
    }
    for (var i = start; i < min(nvf, guard.cap_ccd); i += stride) {
        note(vf_ccd[i].t);
    }
    for (var i = start; i < min(nee, guard.cap_ccd); i += stride) {
        note(ee_ccd[i].t);
    }
}

@compute @workgroup_size(64)
fn earliest_object(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = stride_of(groups);
    let start = index_of(gid, groups);
    let cap = guard.cap_object_ccd;
    let nvf = counters[C_OVF_CCD];
    let nfv = counters[C_OFV_CCD];
    let nee = counters[C_OEE_CCD];
    let short = counters[C_OPAIRS] > guard.cap_object_pairs || max(max(nvf, nfv), nee) > cap
        || (counters[C_FLAGS] & FLAG_WRAPPED) != 0u;
    if short && start == 0u {
        note(0.0);
    }
    for (var i = start; i < min(nvf, cap); i += stride) {
        note(ovf_ccd[i].t);
    }
    for (var i = start; i < min(nfv, cap); i += stride) {
        note(ofv_ccd[i].t);
    }
    for (var i = start; i < min(nee, cap); i += stride) {
        note(oee_ccd[i].t);
    }
}

@compute @workgroup_size(64)
fn stop_short(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let code = atomicLoad(&first[0]);
    if code == 0u {
        return;
    }
    let s = SAFETY * bitcast<f32>(~code);
    let stride = stride_of(groups);
    for (var i = index_of(gid, groups); i < guard.num_verts; i += stride) {
        let x = pos[i];
        let x0 = prev[i].xyz;
        pos[i] = vec4<f32>(x0 + (x.xyz - x0) * s, x.w);
    }
}
