//! The scenes, generated in code: `drape` (a square cloth falls on a sphere and folds over
//! itself), `fold` (half a cloth stands up, falls over and lands on the other half), `crumple`
//! (a sheet on the ground squeezed between two walls until its folds press together) and `twist`
//! (a band held at both ends, one end turned and pushed towards the other). Each is a pure
//! function of (name, triangles, seed). Sizes are grids of about `triangles` triangles; the
//! contact distance h is 0.4 cells, and no vertex moves more than 0.3 h per step.

use glam::Vec3;
use selvedge::Mesh;
use selvedge_scenes::{grid_dims_for, grid_sheet};

use crate::params::{StepParams, FIXED_PER_H, SHAPE_GROUND, SHAPE_SPHERE, SHAPE_WALLS};

pub const SCENES: [&str; 4] = ["drape", "fold", "crumple", "twist"];

/// h in cells: below the 0.71-cell gap between a vertex and the nearest face it is not on.
const H_CELLS: f32 = 0.4;
/// Largest step of a vertex, in h: two surfaces close by at most 0.6 h between detections.
const STEP_H: f32 = 0.3;

/// Walls closing in (crumple): start half-gap, end half-gap, speed in max steps per step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walls {
    pub start: f32,
    pub end: f32,
    pub speed: f32,
}

/// One end of a band turning (twist): radians per step, shift per step, limits, axis (y, z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Twist {
    pub rate: f32,
    pub max_angle: f32,
    pub shift_rate: f32,
    pub max_shift: f32,
    pub axis: [f32; 2],
}

/// A scene: the cloth, how it is held, what it meets, and a camera.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: &'static str,
    /// The cloth at step 0.
    pub mesh: Mesh,
    /// The flat sheet the constraints take their rest lengths from.
    pub rest: Vec<[f32; 3]>,
    /// Per vertex: 0 free, 1 held still, 2 held by the twisting end.
    pub pin_group: Vec<u32>,
    pub cell: f32,
    pub h: f32,
    pub sphere: Option<([f32; 3], f32)>,
    pub ground: Option<f32>,
    pub walls: Option<Walls>,
    pub twist: Option<Twist>,
    pub bend: f32,
    pub friction: f32,
    /// Obstacles act through the analytic `shapes` stage instead of the detector's
    /// cloth-object contacts (the default: false, contacts).
    pub analytic: bool,
    /// Each step stops short of its earliest self impact (CCD from the step's start to its
    /// end, after the response: the model's guard against tunneling; default false).
    pub ccd: bool,
    pub steps_per_frame: u32,
    pub eye: Vec3,
    pub target: Vec3,
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A value in [-1, 1) from (seed, index).
fn jitter(seed: u64, i: usize) -> f32 {
    let h = splitmix64(seed ^ (i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    (h >> 40) as f32 / (1u64 << 23) as f32 - 1.0
}

/// The grid's (u, v) coordinates per vertex (u across nx cells, v across ny).
fn uv(mesh: &Mesh) -> impl Iterator<Item = (f32, f32)> + '_ {
    mesh.positions.iter().map(|p| (p[0], p[1]))
}

impl Scene {
    /// A scene over the grid `flat` (whose positions are the rest lengths' source) starting
    /// at `positions`: nothing pinned, no obstacles, h = 0.4 cells; the scenes override the rest.
    fn base(name: &'static str, flat: Mesh, positions: Vec<[f32; 3]>, cell: f32) -> Self {
        let n = flat.positions.len();
        Self {
            name,
            rest: flat.positions,
            mesh: Mesh::new(positions, flat.triangles),
            pin_group: vec![0; n],
            cell,
            h: H_CELLS * cell,
            sphere: None,
            ground: None,
            walls: None,
            twist: None,
            bend: 0.02,
            friction: 0.0,
            analytic: false,
            ccd: false,
            steps_per_frame: 8,
            eye: Vec3::new(1.0, 0.8, 1.4),
            target: Vec3::ZERO,
        }
    }

    /// # Errors
    /// An unknown name.
    pub fn new(name: &str, triangles: usize, seed: u64) -> Result<Self, String> {
        match name {
            "drape" => Ok(drape(triangles, seed)),
            "fold" => Ok(fold(triangles, seed)),
            "crumple" => Ok(crumple(triangles, seed)),
            "twist" => Ok(twist(triangles, seed)),
            other => Err(format!("unknown scene {other:?} (one of {SCENES:?})")),
        }
    }

    pub fn max_step(&self) -> f32 {
        STEP_H * self.h
    }

    /// Step parameters at step `step` (moving walls and the twisting end follow it).
    pub fn params_at(&self, step: u32) -> StepParams {
        let s = step as f32;
        let mut shapes = 0;
        // With contacts (not analytic), the obstacles' mesh in the detector does the work.
        let mut p = StepParams {
            num_verts: self.mesh.num_vertices() as u32,
            dt: 1.0 / 240.0,
            damping: 0.995,
            max_step: self.max_step(),
            h: self.h,
            gravity: [0.0, -9.81, 0.0, 0.0],
            friction: self.friction,
            fixed_scale: FIXED_PER_H / self.h,
            relax: 1.0,
            ..Default::default()
        };
        if let Some((c, r)) = self.sphere {
            shapes |= SHAPE_SPHERE;
            p.sphere = [c[0], c[1], c[2], r];
        }
        if let Some(g) = self.ground {
            shapes |= SHAPE_GROUND;
            p.ground_y = g;
        }
        if let Some((lo, hi)) = self.walls_at(step) {
            shapes |= SHAPE_WALLS;
            p.wall_lo = lo;
            p.wall_hi = hi;
        }
        if let Some(t) = self.twist {
            p.twist = [
                (t.rate * s).min(t.max_angle),
                -(t.shift_rate * s).min(t.max_shift),
                t.axis[0],
                t.axis[1],
            ];
        }
        p.shapes = if self.analytic { shapes } else { 0 };
        p
    }

    /// The walls' x positions at `step`.
    pub fn walls_at(&self, step: u32) -> Option<(f32, f32)> {
        self.walls.map(|w| {
            let half = (w.start - w.speed * self.max_step() * step as f32).max(w.end);
            (-half, half)
        })
    }

    /// The obstacles as one triangle mesh at `step` (for pictures and for the detector's
    /// cloth-object contacts): a sphere, a ground square, walls.
    pub fn obstacle_mesh(&self, step: u32) -> Mesh {
        let mut m = Mesh::new(Vec::new(), Vec::new());
        if let Some((c, r)) = self.sphere {
            append(&mut m, &uv_sphere(Vec3::from(c), r, 48, 24));
        }
        if let Some(g) = self.ground {
            let e = 1.5;
            append(
                &mut m,
                &quad([-e, g, -e], [e, g, -e], [e, g, e], [-e, g, e]),
            );
        }
        if let Some((lo, hi)) = self.walls_at(step) {
            let (y0, y1, e) = (self.ground.unwrap_or(0.0), 0.12, 0.7);
            append(
                &mut m,
                &quad([lo, y0, -e], [lo, y0, e], [lo, y1, e], [lo, y1, -e]),
            );
            append(
                &mut m,
                &quad([hi, y0, -e], [hi, y1, -e], [hi, y1, e], [hi, y0, e]),
            );
        }
        m
    }
}

fn append(m: &mut Mesh, other: &Mesh) {
    let base = m.positions.len() as u32;
    m.positions.extend_from_slice(&other.positions);
    m.triangles
        .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
}

fn quad(a: [f32; 3], b: [f32; 3], c: [f32; 3], d: [f32; 3]) -> Mesh {
    Mesh::new(vec![a, b, c, d], vec![[0, 1, 2], [0, 2, 3]])
}

/// A UV sphere, outward winding.
pub fn uv_sphere(c: Vec3, r: f32, slices: u32, stacks: u32) -> Mesh {
    let mut positions = Vec::new();
    for j in 0..=stacks {
        let phi = std::f32::consts::PI * j as f32 / stacks as f32;
        for i in 0..slices {
            let th = std::f32::consts::TAU * i as f32 / slices as f32;
            let p = c + r * Vec3::new(phi.sin() * th.cos(), phi.cos(), phi.sin() * th.sin());
            positions.push(p.to_array());
        }
    }
    let mut triangles = Vec::new();
    let at = |i: u32, j: u32| j * slices + i % slices;
    for j in 0..stacks {
        for i in 0..slices {
            let (a, b, c2, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if j > 0 {
                triangles.push([a, b, d]);
            }
            if j + 1 < stacks {
                triangles.push([b, c2, d]);
            }
        }
    }
    // The pole rings (j = 0, j = stacks) are one point repeated; the triangles skip the
    // degenerate ones there.
    Mesh::new(positions, triangles)
}

/// A grid of about `triangles` triangles with nx:ny about `aspect`, as (sheet, nx, ny).
fn sheet(triangles: usize, aspect: f32) -> (Mesh, u32, u32) {
    let (nx, ny) = if aspect == 1.0 {
        grid_dims_for(triangles)
    } else {
        let ny = ((triangles as f32 / (2.0 * aspect)).sqrt().round() as u32).max(2);
        let nx = (triangles as u32).div_ceil(2 * ny).max(2);
        (nx, ny)
    };
    // grid_sheet spans [0,1] in x with cell 1/nx; v runs to ny/nx.
    (grid_sheet(nx, ny, 1.0 / nx as f32), nx, ny)
}

fn drape(triangles: usize, seed: u64) -> Scene {
    let (flat, nx, _) = sheet(triangles, 1.0);
    let cell = 1.0 / nx as f32;
    let h = H_CELLS * cell;
    let r = 0.22;
    let y0 = r + h + 3.0 * cell;
    let ly = flat.positions.iter().map(|p| p[1]).fold(0.0, f32::max);
    let positions = uv(&flat)
        .enumerate()
        .map(|(i, (u, v))| [u - 0.5, y0 + 0.05 * h * jitter(seed, i), v - 0.5 * ly])
        .collect();
    Scene {
        sphere: Some(([0.0, 0.0, 0.0], r)),
        ground: Some(-0.3),
        friction: 0.05,
        eye: Vec3::new(1.0, 0.75, 1.35),
        target: Vec3::new(0.0, -0.1, 0.0),
        ..Scene::base("drape", flat, positions, cell)
    }
}

fn fold(triangles: usize, seed: u64) -> Scene {
    let (flat, nx, _) = sheet(triangles, 1.0);
    let cell = 1.0 / nx as f32;
    let h = H_CELLS * cell;
    let lean = 0.3f32;
    let ly = flat.positions.iter().map(|p| p[1]).fold(0.0, f32::max);
    let y0 = 1.5 * h;
    let positions = uv(&flat)
        .enumerate()
        .map(|(i, (u, v))| {
            let z = v - 0.5 * ly;
            let j = 0.05 * h * jitter(seed, i);
            if u <= 0.5 {
                [u - 0.5, y0 + j, z]
            } else {
                let a = u - 0.5;
                [-a * lean.sin() + j, y0 + a * lean.cos(), z]
            }
        })
        .collect();
    Scene {
        ground: Some(0.0),
        bend: 0.005,
        friction: 0.3,
        eye: Vec3::new(0.9, 0.9, 1.3),
        target: Vec3::new(-0.2, 0.05, 0.0),
        ..Scene::base("fold", flat, positions, cell)
    }
}

fn crumple(triangles: usize, seed: u64) -> Scene {
    let (flat, nx, _) = sheet(triangles, 1.0);
    let cell = 1.0 / nx as f32;
    let h = H_CELLS * cell;
    let ly = flat.positions.iter().map(|p| p[1]).fold(0.0, f32::max);
    let positions = uv(&flat)
        .enumerate()
        .map(|(i, (u, v))| {
            let bump = 0.03 * (std::f32::consts::PI * u).sin() * (1.0 + 0.3 * (9.0 * v).sin());
            [
                u - 0.5,
                1.5 * h + bump + 0.05 * h * jitter(seed, i),
                v - 0.5 * ly,
            ]
        })
        .collect();
    Scene {
        ground: Some(0.0),
        walls: Some(Walls {
            start: 0.5 + 1.5 * h,
            end: 0.18,
            speed: 0.3,
        }),
        bend: 0.05,
        friction: 0.3,
        eye: Vec3::new(0.35, 1.25, 0.95),
        target: Vec3::new(0.0, 0.0, 0.0),
        ..Scene::base("crumple", flat, positions, cell)
    }
}

fn twist(triangles: usize, seed: u64) -> Scene {
    let (flat, nx, ny) = sheet(triangles, 4.0);
    let width = 0.3;
    let cell = width / ny as f32;
    let h = H_CELLS * cell;
    let length = nx as f32 * cell;
    let cy = 0.5;
    let positions: Vec<[f32; 3]> = uv(&flat)
        .enumerate()
        .map(|(i, (u, v))| {
            let (x, y) = (u * length - 0.5 * length, v * length - 0.5 * width);
            [x, cy + y, 0.05 * h * jitter(seed, i)]
        })
        .collect();
    let pin_group = uv(&flat)
        .map(|(u, _)| match u {
            u if u <= 0.0 => 1,
            u if u >= 1.0 - 0.25 / nx as f32 => 2,
            _ => 0,
        })
        .collect();
    let rest = flat
        .positions
        .iter()
        .map(|p| [p[0] * length, p[1] * length, 0.0])
        .collect();
    let max_step = STEP_H * h;
    Scene {
        rest,
        pin_group,
        twist: Some(Twist {
            rate: max_step / (0.5 * width),
            max_angle: 3.0 * std::f32::consts::PI,
            shift_rate: 0.15 * max_step,
            max_shift: 0.4 * length,
            axis: [cy, 0.0],
        }),
        eye: Vec3::new(0.3, 0.9, 1.6),
        target: Vec3::new(0.0, 0.45, 0.0),
        ..Scene::base("twist", flat, positions, cell)
    }
}
