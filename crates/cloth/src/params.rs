//! Rust twin of `StepParams` in `wgsl/shared.wgsl` (keep in sync; a test checks the size
//! against naga's layout).

use bytemuck::{Pod, Zeroable};

/// Which analytic shapes the `shapes` stage applies (`SHAPE_*` in WGSL).
pub const SHAPE_SPHERE: u32 = 1;
pub const SHAPE_GROUND: u32 = 2;
pub const SHAPE_WALLS: u32 = 4;

/// Fixed-point units per contact distance h in the response accumulator: 2^18, so a vertex
/// can take 8,000 corrections of h each before an i32 wraps.
pub const FIXED_PER_H: f32 = (1 << 18) as f32;

/// Parameters of one step (`StepParams` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StepParams {
    pub num_verts: u32,
    pub cap_vf: u32,
    pub cap_ee: u32,
    pub shapes: u32,
    pub dt: f32,
    pub damping: f32,
    pub max_step: f32,
    pub h: f32,
    pub gravity: [f32; 4],
    /// Centre xyz, radius w.
    pub sphere: [f32; 4],
    pub ground_y: f32,
    pub wall_lo: f32,
    pub wall_hi: f32,
    pub friction: f32,
    /// Angle of pin group 2 about the x axis through (0, z, w); y: its shift along x.
    pub twist: [f32; 4],
    pub fixed_scale: f32,
    pub obj_offset: u32,
    pub obj_stride: u32,
    pub relax: f32,
    pub cap_ovf: u32,
    pub cap_ofv: u32,
    pub cap_oee: u32,
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<StepParams>() == 128);

/// One colour of constraints (`Colour` in stretch.wgsl), one 256-byte uniform slot each.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct Colour {
    pub first: u32,
    pub count: u32,
    pub _pad: [u32; 2],
}

/// Distance between colour slots: WebGPU's default `minUniformBufferOffsetAlignment`.
pub const COLOUR_SLOT: u64 = 256;

/// A distance constraint (`Constraint` in stretch.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Constraint {
    pub i: u32,
    pub j: u32,
    pub rest: f32,
    pub stiffness: f32,
}
const _: () = assert!(std::mem::size_of::<Constraint>() == 16);
