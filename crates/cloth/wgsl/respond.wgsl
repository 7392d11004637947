// respond: pushes every contact of the frame apart to the contact distance h, straight from the
// detector's GPU lists: self vertex-face and edge-edge (respond_vf, respond_ee) and cloth-object
// vertex-face, face-vertex and edge-edge (respond_ovf, respond_ofv, respond_oee; obstacles do not
// move). Which side a pair belongs on comes from the previous, collision-free positions, so a
// pair that crossed during the step is pushed back, not through. Corrections go to `accum` as
// fixed-point integers (4 per vertex: dx, dy, dz, count): integer adds commute, so the sum is the
// same whatever order the threads run in. `apply` then moves each vertex by its mean correction.
// Record counts come from the detector's counters, clamped to the list capacities. One
// obstacle's buffers are bound (opos, otris): the scenes merge their obstacles into one mesh.
// One thread per record; grid-stride.

// VertexFace, EdgeEdge, Obstacle* and the C_* counter slots come from the core's
// wgsl/shared/types.wgsl, prepended to this file (see kernels.rs).

@group(0) @binding(0) var<uniform> params: StepParams;
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> prev: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> counters: array<u32>;
@group(0) @binding(4) var<storage, read_write> accum: array<atomic<i32>>;
@group(0) @binding(5) var<storage, read> vf: array<VertexFace>;
@group(0) @binding(6) var<storage, read> ee: array<EdgeEdge>;
@group(0) @binding(7) var<storage, read> tris: array<u32>;
@group(0) @binding(8) var<storage, read> ovf: array<ObstacleVertexFace>;
@group(0) @binding(9) var<storage, read> ofv: array<ObstacleFaceVertex>;
@group(0) @binding(10) var<storage, read> oee: array<ObstacleEdgeEdge>;
@group(0) @binding(11) var<storage, read> opos: array<f32>;
@group(0) @binding(12) var<storage, read> otris: array<u32>;

// What a correction adds to a vertex's count: 1 for a self contact, OBJECT_UNIT for a
// cloth-object one (apply averages over both and marks self contacts apart).
const OBJECT_UNIT: i32 = 65536;

fn add_correction(v: u32, w: f32, d: vec3<f32>, unit: i32) {
    if w <= 0.0 {
        return;
    }
    let q = vec3<i32>(round(d * params.fixed_scale));
    atomicAdd(&accum[4u * v], q.x);
    atomicAdd(&accum[4u * v + 1u], q.y);
    atomicAdd(&accum[4u * v + 2u], q.z);
    atomicAdd(&accum[4u * v + 3u], unit);
}

fn tri(f: u32) -> vec3<u32> {
    return vec3<u32>(tris[3u * f], tris[3u * f + 1u], tris[3u * f + 2u]);
}

fn obstacle_vertex(i: u32) -> vec3<f32> {
    let at = params.obj_offset + i * params.obj_stride;
    return vec3<f32>(opos[at], opos[at + 1u], opos[at + 2u]);
}

fn obstacle_tri(f: u32) -> vec3<u32> {
    return vec3<u32>(otris[3u * f], otris[3u * f + 1u], otris[3u * f + 2u]);
}

fn face_normal(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>) -> vec3<f32> {
    let n = cross(b - a, c - a);
    let len = length(n);
    if len <= 0.0 {
        return vec3<f32>(0.0);
    }
    return n / len;
}

// Push direction for a point p against the point q of a face with normal nf: along p - q when
// it points to the side the previous positions (pp, pq) were on, else along that side's normal.
fn vf_direction(p: vec3<f32>, q: vec3<f32>, pp: vec3<f32>, pq: vec3<f32>, nf: vec3<f32>) -> vec3<f32> {
    var side = dot(pp - pq, nf);
    let d = p - q;
    if side == 0.0 {
        side = dot(d, nf);
    }
    let sn = select(-nf, nf, side >= 0.0);
    let len = length(d);
    if len > 1e-4 * params.h && dot(d, sn) > 0.0 {
        return d / len;
    }
    return sn;
}

// Push direction between two closest points, d now and dp before the step.
fn ee_direction(d: vec3<f32>, dp: vec3<f32>) -> vec3<f32> {
    let len = length(d);
    if len > 1e-4 * params.h && dot(d, dp) >= 0.0 {
        return d / len;
    }
    let lp = length(dp);
    if lp > 0.0 {
        return dp / lp;
    }
    return vec3<f32>(0.0);
}

@compute @workgroup_size(64)
fn respond_vf(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let n_rec = min(counters[C_VF], params.cap_vf);
    let stride = stride_of(groups);
    for (var k = index_of(gid, groups); k < n_rec; k += stride) {
        let r = vf[k];
        let t = tri(r.f);
        let p = pos[r.v];
        let a = pos[t.x];
        let b = pos[t.y];
        let c = pos[t.z];
        let q = a.xyz * r.b0 + b.xyz * r.b1 + c.xyz * r.b2;
        let pq = prev[t.x].xyz * r.b0 + prev[t.y].xyz * r.b1 + prev[t.z].xyz * r.b2;
        let nf = face_normal(a.xyz, b.xyz, c.xyz);
        let n = vf_direction(p.xyz, q, prev[r.v].xyz, pq, nf);
        let cv = params.h - dot(p.xyz - q, n);
        let wsum = p.w + r.b0 * r.b0 * a.w + r.b1 * r.b1 * b.w + r.b2 * r.b2 * c.w;
        if cv <= 0.0 || wsum <= 0.0 || dot(n, n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(r.v, p.w, n * (lam * p.w), 1);
        add_correction(t.x, a.w, n * (-lam * r.b0 * a.w), 1);
        add_correction(t.y, b.w, n * (-lam * r.b1 * b.w), 1);
        add_correction(t.z, c.w, n * (-lam * r.b2 * c.w), 1);
    }
}

@compute @workgroup_size(64)
fn respond_ee(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let n_rec = min(counters[C_EE], params.cap_ee);
    let stride = stride_of(groups);
    for (var k = index_of(gid, groups); k < n_rec; k += stride) {
        let r = ee[k];
        let a0 = pos[r.a0];
        let a1 = pos[r.a1];
        let b0 = pos[r.b0];
        let b1 = pos[r.b1];
        let d = mix(a0.xyz, a1.xyz, r.s) - mix(b0.xyz, b1.xyz, r.t);
        let dp = mix(prev[r.a0].xyz, prev[r.a1].xyz, r.s) - mix(prev[r.b0].xyz, prev[r.b1].xyz, r.t);
        let n = ee_direction(d, dp);
        let cv = params.h - dot(d, n);
        let s = r.s;
        let t = r.t;
        let wsum = (1.0 - s) * (1.0 - s) * a0.w + s * s * a1.w + (1.0 - t) * (1.0 - t) * b0.w + t * t * b1.w;
        if cv <= 0.0 || wsum <= 0.0 || dot(n, n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(r.a0, a0.w, n * (lam * (1.0 - s) * a0.w), 1);
        add_correction(r.a1, a1.w, n * (lam * s * a1.w), 1);
        add_correction(r.b0, b0.w, n * (-lam * (1.0 - t) * b0.w), 1);
        add_correction(r.b1, b1.w, n * (-lam * t * b1.w), 1);
    }
}

@compute @workgroup_size(64)
fn respond_ovf(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let n_rec = min(counters[C_OVF], params.cap_ovf);
    let stride = stride_of(groups);
    for (var k = index_of(gid, groups); k < n_rec; k += stride) {
        let r = ovf[k];
        let t = obstacle_tri(r.f);
        let p = pos[r.v];
        let a = obstacle_vertex(t.x);
        let b = obstacle_vertex(t.y);
        let c = obstacle_vertex(t.z);
        let q = a * r.b0 + b * r.b1 + c * r.b2;
        let n = vf_direction(p.xyz, q, prev[r.v].xyz, q, face_normal(a, b, c));
        let cv = params.h - dot(p.xyz - q, n);
        if cv <= 0.0 || dot(n, n) == 0.0 {
            continue;
        }
        add_correction(r.v, p.w, n * cv, OBJECT_UNIT);
    }
}

@compute @workgroup_size(64)
fn respond_ofv(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let n_rec = min(counters[C_OFV], params.cap_ofv);
    let stride = stride_of(groups);
    for (var k = index_of(gid, groups); k < n_rec; k += stride) {
        let r = ofv[k];
        let t = tri(r.f);
        let a = pos[t.x];
        let b = pos[t.y];
        let c = pos[t.z];
        let o = obstacle_vertex(r.v);
        let q = a.xyz * r.b0 + b.xyz * r.b1 + c.xyz * r.b2;
        let pq = prev[t.x].xyz * r.b0 + prev[t.y].xyz * r.b1 + prev[t.z].xyz * r.b2;
        // The obstacle vertex is the point, the cloth face the face: push the face off it.
        let n = vf_direction(o, q, o, pq, face_normal(a.xyz, b.xyz, c.xyz));
        let cv = params.h - dot(o - q, n);
        let wsum = r.b0 * r.b0 * a.w + r.b1 * r.b1 * b.w + r.b2 * r.b2 * c.w;
        if cv <= 0.0 || wsum <= 0.0 || dot(n, n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(t.x, a.w, n * (-lam * r.b0 * a.w), OBJECT_UNIT);
        add_correction(t.y, b.w, n * (-lam * r.b1 * b.w), OBJECT_UNIT);
        add_correction(t.z, c.w, n * (-lam * r.b2 * c.w), OBJECT_UNIT);
    }
}

@compute @workgroup_size(64)
fn respond_oee(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let n_rec = min(counters[C_OEE], params.cap_oee);
    let stride = stride_of(groups);
    for (var k = index_of(gid, groups); k < n_rec; k += stride) {
        let r = oee[k];
        let a0 = pos[r.a0];
        let a1 = pos[r.a1];
        let pb = mix(obstacle_vertex(r.b0), obstacle_vertex(r.b1), r.t);
        let s = r.s;
        let d = mix(a0.xyz, a1.xyz, s) - pb;
        let dp = mix(prev[r.a0].xyz, prev[r.a1].xyz, s) - pb;
        let n = ee_direction(d, dp);
        let cv = params.h - dot(d, n);
        let wsum = (1.0 - s) * (1.0 - s) * a0.w + s * s * a1.w;
        if cv <= 0.0 || wsum <= 0.0 || dot(n, n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(r.a0, a0.w, n * (lam * (1.0 - s) * a0.w), OBJECT_UNIT);
        add_correction(r.a1, a1.w, n * (lam * s * a1.w), OBJECT_UNIT);
    }
}
