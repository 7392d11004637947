// Shared by every cloth stage: the step parameters (Rust twin `StepParams` in src/params.rs,
// keep in sync) and grid-stride helpers. Positions are vec4<f32>: xyz, w = inverse mass (0: pinned).

struct StepParams {
    num_verts: u32,
    cap_vf: u32,
    cap_ee: u32,
    shapes: u32,
    dt: f32,
    damping: f32,
    max_step: f32,
    h: f32,
    gravity: vec4<f32>,
    // xyz centre, w radius.
    sphere: vec4<f32>,
    ground_y: f32,
    wall_lo: f32,
    wall_hi: f32,
    friction: f32,
    // x: angle of pin group 2 about the x axis through (0, z, w); y: its shift along x.
    twist: vec4<f32>,
    // Fixed-point units per unit length of the response accumulator.
    fixed_scale: f32,
    obj_offset: u32,
    obj_stride: u32,
    relax: f32,
    cap_ovf: u32,
    cap_ofv: u32,
    cap_oee: u32,
    _pad: u32,
}

const SHAPE_SPHERE: u32 = 1u;
const SHAPE_GROUND: u32 = 2u;
const SHAPE_WALLS: u32 = 4u;

const WG: u32 = 64u;

// Threads in the whole dispatch (grid-stride loops decouple it from the data size).
fn stride_of(groups: vec3<u32>) -> u32 {
    return groups.x * groups.y * WG;
}

fn index_of(gid: vec3<u32>, groups: vec3<u32>) -> u32 {
    return gid.x + gid.y * groups.x * WG;
}
