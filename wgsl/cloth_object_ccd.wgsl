// cloth_object_ccd: continuous tests between the cloth and one obstacle over a step (dispatched
// per obstacle after cloth_object's narrow phase, on its indirect grid over the obstacle's
// pairs). The cloth's tree holds swept boxes (refit over the step's start and end), the
// obstacle's too when it moves within the step (an obstacle without end positions binds its
// positions as both ends); so every pair of features that may meet during the step is in a
// candidate pair, and R-triangle ownership on both meshes tests it once.
// One entry per list (each binds at most eight storage buffers, WebGPU's default limit):
// `vertex_face` (cloth vertex against obstacle face), `face_vertex` (obstacle vertex against
// cloth face), `edge_edge` (cloth edge against obstacle edge, each (low, high), cloth first).
// The test is `impact` (shared/impact.wgsl, the self ccd stage's: never a miss, t never after
// the time of impact); records keep counting past cap_ccd.
// Mirrored in src/cpu/cloth_object_ccd.rs (keep the two in sync).

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> object: ObjectParams;
@group(0) @binding(2) var<storage, read_write> counters: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read> positions: array<f32>;
@group(0) @binding(4) var<storage, read> end_positions: array<f32>;
@group(0) @binding(5) var<storage, read> obstacle_positions: array<f32>;
@group(0) @binding(6) var<storage, read> obstacle_end_positions: array<f32>;
@group(0) @binding(7) var<storage, read> pair_list: array<ObjectPair>;
@group(0) @binding(8) var<storage, read> pair_ranges: array<vec2<u32>>;
@group(0) @binding(9) var<storage, read_write> ovf: array<ObstacleVertexFaceCcd>;
@group(0) @binding(10) var<storage, read_write> ofv: array<ObstacleFaceVertexCcd>;
@group(0) @binding(11) var<storage, read_write> oee: array<ObstacleEdgeEdgeCcd>;

const WG: u32 = 64u;

fn count_add(c: u32) -> u32 {
    let old = atomicAdd(&counters[c], 1u);
    if (old == 0xffffffffu) {
        atomicOr(&counters[C_FLAGS], FLAG_WRAPPED);
    }
    return old;
}

fn cloth_at(i: u32) -> vec3<f32> {
    let o = params.pos_offset + i * params.pos_stride;
    return vec3<f32>(positions[o], positions[o + 1u], positions[o + 2u]);
}

fn cloth_end(i: u32) -> vec3<f32> {
    let o = params.end_offset + i * params.pos_stride;
    return vec3<f32>(end_positions[o], end_positions[o + 1u], end_positions[o + 2u]);
}

fn obstacle_at(i: u32) -> vec3<f32> {
    let o = object.pos_offset + i * object.pos_stride;
    return vec3<f32>(obstacle_positions[o], obstacle_positions[o + 1u],
        obstacle_positions[o + 2u]);
}

fn obstacle_end(i: u32) -> vec3<f32> {
    let o = object.end_offset + i * object.pos_stride;
    return vec3<f32>(obstacle_end_positions[o], obstacle_end_positions[o + 1u],
        obstacle_end_positions[o + 2u]);
}

// A triangle's three vertices (indices in xyz) at the start and the end of the step.
fn cloth_start(t: vec4<u32>) -> array<vec3<f32>, 3> {
    return array<vec3<f32>, 3>(cloth_at(t.x), cloth_at(t.y), cloth_at(t.z));
}

fn cloth_stop(t: vec4<u32>) -> array<vec3<f32>, 3> {
    return array<vec3<f32>, 3>(cloth_end(t.x), cloth_end(t.y), cloth_end(t.z));
}

fn obstacle_start(t: vec4<u32>) -> array<vec3<f32>, 3> {
    return array<vec3<f32>, 3>(obstacle_at(t.x), obstacle_at(t.y), obstacle_at(t.z));
}

fn obstacle_stop(t: vec4<u32>) -> array<vec3<f32>, 3> {
    return array<vec3<f32>, 3>(obstacle_end(t.x), obstacle_end(t.y), obstacle_end(t.z));
}

// A moving vertex against a moving face (p0 against p1 p2 p3): the earliest t and the face's
// weights at t, or t = -1.
fn vertex_face_at(qs: Quad, qe: Quad) -> vec4<f32> {
    let t = impact(qs, qe, true, 2.0 * params.half_h);
    if (t < 0.0) {
        return vec4<f32>(-1.0, 0.0, 0.0, 0.0);
    }
    let m = lerp_quad(qs, qe, t);
    return vec4<f32>(t, point_triangle(m.p0, m.p1, m.p2, m.p3).yzw);
}

// This thread's pair of the obstacle's range, or none past its end.
fn pair_of(wid: vec3<u32>, nwg: vec3<u32>, lid: vec3<u32>) -> vec2<u32> {
    let range = pair_ranges[object.obstacle];
    let i = range.x + linear_workgroup(wid, nwg) * WG + lid.x;
    return vec2<u32>(i, u32(i < range.y));
}

@compute @workgroup_size(64)
fn vertex_face(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let at = pair_of(wid, nwg, lid);
    if (at.y == 0u) {
        return;
    }
    let pr = pair_list[at.x];
    let so = obstacle_start(pr.obstacle);
    let eo = obstacle_stop(pr.obstacle);
    let ic = array<u32, 3>(pr.cloth.x, pr.cloth.y, pr.cloth.z);
    let mc = pr.tris.z & 0xffu;
    for (var s = 0u; s < 3u; s++) {
        if ((mc & (1u << s)) == 0u) {
            continue;
        }
        let r = vertex_face_at(Quad(cloth_at(ic[s]), so[0], so[1], so[2]),
            Quad(cloth_end(ic[s]), eo[0], eo[1], eo[2]));
        if (r.x < 0.0) {
            continue;
        }
        let slot = count_add(C_OVF_CCD);
        if (slot < object.cap_ccd) {
            ovf[slot] = ObstacleVertexFaceCcd(ic[s], object.obstacle, pr.tris.y, r.x, r.y, r.z,
                r.w, 0u);
        }
    }
}

@compute @workgroup_size(64)
fn face_vertex(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let at = pair_of(wid, nwg, lid);
    if (at.y == 0u) {
        return;
    }
    let pr = pair_list[at.x];
    let sc = cloth_start(pr.cloth);
    let ec = cloth_stop(pr.cloth);
    let io = array<u32, 3>(pr.obstacle.x, pr.obstacle.y, pr.obstacle.z);
    let mo = pr.tris.z >> 8u;
    for (var s = 0u; s < 3u; s++) {
        if ((mo & (1u << s)) == 0u) {
            continue;
        }
        let r = vertex_face_at(Quad(obstacle_at(io[s]), sc[0], sc[1], sc[2]),
            Quad(obstacle_end(io[s]), ec[0], ec[1], ec[2]));
        if (r.x < 0.0) {
            continue;
        }
        let slot = count_add(C_OFV_CCD);
        if (slot < object.cap_ccd) {
            ofv[slot] = ObstacleFaceVertexCcd(pr.tris.x, object.obstacle, io[s], r.x, r.y, r.z,
                r.w, 0u);
        }
    }
}

@compute @workgroup_size(64)
fn edge_edge(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let at = pair_of(wid, nwg, lid);
    if (at.y == 0u) {
        return;
    }
    let pr = pair_list[at.x];
    let ic = array<u32, 3>(pr.cloth.x, pr.cloth.y, pr.cloth.z);
    let io = array<u32, 3>(pr.obstacle.x, pr.obstacle.y, pr.obstacle.z);
    let sc = cloth_start(pr.cloth);
    let ec = cloth_stop(pr.cloth);
    let so = obstacle_start(pr.obstacle);
    let eo = obstacle_stop(pr.obstacle);
    let mc = pr.tris.z & 0xffu;
    let mo = pr.tris.z >> 8u;
    for (var s = 0u; s < 3u; s++) {
        if ((mc & (8u << s)) == 0u) {
            continue;
        }
        let s1 = (s + 1u) % 3u;
        let a0 = ic[s];
        let a1 = ic[s1];
        for (var u = 0u; u < 3u; u++) {
            if ((mo & (8u << u)) == 0u) {
                continue;
            }
            let u1 = (u + 1u) % 3u;
            let b0 = io[u];
            let b1 = io[u1];
            let qs = Quad(sc[s], sc[s1], so[u], so[u1]);
            let qe = Quad(ec[s], ec[s1], eo[u], eo[u1]);
            let t = impact(qs, qe, false, 2.0 * params.half_h);
            if (t < 0.0) {
                continue;
            }
            let m = lerp_quad(qs, qe, t);
            let r = segment_segment(m.p0, m.p1, m.p2, m.p3);
            // Each edge as (low, high); its parameter follows. The cloth edge stays first.
            let ps = select(r.y, 1.0 - r.y, a0 > a1);
            let pu = select(r.z, 1.0 - r.z, b0 > b1);
            let slot = count_add(C_OEE_CCD);
            if (slot < object.cap_ccd) {
                oee[slot] = ObstacleEdgeEdgeCcd(min(a0, a1), max(a0, a1), object.obstacle,
                    min(b0, b1), max(b0, b1), t, ps, pu);
            }
        }
    }
}
