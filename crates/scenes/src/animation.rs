//! Procedural (physics-free) motion of fixed-topology meshes: the per-frame workloads for tree
//! refits and rebuilds, contact sets that change over time, and motion large enough that
//! discrete checks tunnel. Every frame is a pure function of the frame number.

use super::{grid_dims_for, grid_sheet, Crumple, Zigzag};
use rayon::prelude::*;
use selvedge::Mesh;
use std::f32::consts::PI;

/// Motion of a fixed-topology mesh over frames. `positions(frame)` is deterministic, so runs
/// can be replayed frame by frame and compared.
pub trait Animation: Send + Sync {
    /// Rest mesh: the topology, with the frame-0 positions.
    fn mesh(&self) -> &Mesh;
    /// Writes the positions at `frame` into `out` (cleared first; one per vertex of `mesh()`).
    fn positions(&self, frame: u32, out: &mut Vec<[f32; 3]>);
    /// Short identifier for reports.
    fn name(&self) -> &'static str;
}

/// Fraction of the motion done at `frame` (`frames` >= 1): 0 at frame 0, 1 from `frames` on.
fn progress(frame: u32, frames: u32) -> f32 {
    frame.min(frames) as f32 / frames.max(1) as f32
}

/// Gap between the two halves of [`FoldClosing`] once closed, in cells.
const CLOSED_GAP: f32 = 0.5;

/// A flat sheet of about `triangles` triangles spanning \[0,1\] x \[0,~1\] folding closed over
/// `frames` frames: the half x > 0.5 bends up around the line x = 0.5 (a bend of fixed arc length,
/// so the sheet is never stretched) until, from frame `frames` on, it lies 0.5 cells above the
/// other half as a U. Contacts appear only near the end, so this tests contact sets growing from
/// none. Vertices of the two halves end exactly above each other (the grid is symmetric about
/// x = 0.5), so facing edges are parallel: the degenerate case for edge-edge distances.
pub struct FoldClosing {
    grid: Vec<[f32; 3]>,
    rest: Mesh,
    fold: Zigzag,
    frames: u32,
}

impl FoldClosing {
    /// `frames` = 0 is taken as 1 (flat at frame 0, closed from frame 1).
    pub fn new(triangles: usize, frames: u32) -> Self {
        let (nx, ny) = grid_dims_for(triangles);
        let cell = 1.0 / nx as f32;
        let Mesh {
            positions: grid,
            triangles,
        } = grid_sheet(nx, ny, cell);
        let spacing = CLOSED_GAP * cell;
        // Two equal strips around a bend centred on x = 0.5 (bend arc length: pi * spacing / 2).
        let half = 0.5 * (1.0 - 0.5 * PI * spacing);
        let mut this = Self {
            grid,
            rest: Mesh::new(Vec::new(), triangles),
            fold: Zigzag::new(vec![half, half], spacing),
            frames: frames.max(1),
        };
        let mut rest = Vec::new();
        this.positions(0, &mut rest);
        this.rest.positions = rest;
        this
    }
}

impl Animation for FoldClosing {
    fn mesh(&self) -> &Mesh {
        &self.rest
    }

    fn positions(&self, frame: u32, out: &mut Vec<[f32; 3]>) {
        let pose = self.fold.pose(PI * progress(frame, self.frames));
        out.clear();
        out.par_extend(self.grid.par_iter().map(|&[x, y, _]| {
            let [x, z] = pose.map(x, 0.0);
            [x, y, z]
        }));
    }

    fn name(&self) -> &'static str {
        "fold_closing"
    }
}

/// A sheet crumpling progressively over `frames` frames, from flat to exactly
/// [`crumpled_cloth`](super::crumpled_cloth)`(triangles, seed)` (same topology): its x fold
/// closes over the first half, then the folded slab folds along y. Rather than a straight
/// interpolation of positions (which would flatten folded layers through each other), every
/// frame is a partly closed fold, so no frame self-intersects while contacts grow from none to
/// many.
pub struct Crumpling {
    grid: Vec<[f32; 3]>,
    rest: Mesh,
    crumple: Crumple,
    frames: u32,
}

impl Crumpling {
    /// `frames` = 0 is taken as 1 (flat at frame 0, crumpled from frame 1).
    pub fn new(triangles: usize, frames: u32, seed: u64) -> Self {
        let (nx, ny) = grid_dims_for(triangles);
        let Mesh {
            positions: grid,
            triangles,
        } = grid_sheet(nx, ny, 1.0 / nx as f32);
        let crumple = Crumple::new(nx, ny, seed);
        let mut rest = Vec::new();
        crumple.place(&grid, 0.0, &mut rest);
        Self {
            grid,
            rest: Mesh::new(rest, triangles),
            crumple,
            frames: frames.max(1),
        }
    }
}

impl Animation for Crumpling {
    fn mesh(&self) -> &Mesh {
        &self.rest
    }

    fn positions(&self, frame: u32, out: &mut Vec<[f32; 3]>) {
        self.crumple
            .place(&self.grid, progress(frame, self.frames), out);
    }

    fn name(&self) -> &'static str {
        "crumpling"
    }
}

/// Flap amplitude along z, in world units (the sheets are 1 x ~1).
const FLAP_AMPLITUDE: f32 = 2.0;
/// sin(2 pi frame / 4), exact.
const FLAP_PHASE: [f32; 4] = [0.0, 1.0, 0.0, -1.0];
/// Height of the flap's rest plane above the static sheet, in cells.
const FLAP_GAP: f32 = 0.5;

/// A fast flap: two sheets of about `triangles / 2` triangles each, a static one at z = 0 and a
/// flap resting 0.5 cells above it that oscillates along z with amplitude 2.0 (world units, twice
/// the sheet size) and a period of 4 frames: z offset 0, +2, 0, -2, ... So the flap is in contact
/// at even frames, far away at odd ones, and passes through the static sheet between frames
/// (per-frame motion of many cell sizes): this tests stale trees and discrete tunneling.
///
/// Deviation: the gap is 0.5 *cells*, not 0.5 world units, so that even frames have contacts at
/// `h` ~ edge length. The flap is also shifted by a quarter cell in x and y so that its vertices
/// are not exactly above the static sheet's.
pub struct FastFlap {
    rest: Mesh,
    /// Index of the flap's first vertex; the static sheet's come before.
    flap_start: usize,
}

impl FastFlap {
    /// # Panics
    /// If the two sheets together need more vertices than u32 indices address.
    pub fn new(triangles: usize) -> Self {
        let (nx, ny) = grid_dims_for(triangles.div_ceil(2));
        let cell = 1.0 / nx as f32;
        let sheet = grid_sheet(nx, ny, cell);
        let flap_start = sheet.positions.len();
        let offset = u32::try_from(flap_start)
            .ok()
            .filter(|&n| n.checked_mul(2).is_some())
            .expect("FastFlap: two sheets need more vertices than u32 indices address");
        let mut positions = sheet.positions.clone();
        positions.extend(
            sheet
                .positions
                .iter()
                .map(|&[x, y, _]| [x + 0.25 * cell, y + 0.25 * cell, FLAP_GAP * cell]),
        );
        let mut triangles = sheet.triangles.clone();
        triangles.extend(sheet.triangles.iter().map(|t| t.map(|v| v + offset)));
        Self {
            rest: Mesh::new(positions, triangles),
            flap_start,
        }
    }
}

impl Animation for FastFlap {
    fn mesh(&self) -> &Mesh {
        &self.rest
    }

    fn positions(&self, frame: u32, out: &mut Vec<[f32; 3]>) {
        let dz = FLAP_AMPLITUDE * FLAP_PHASE[(frame % 4) as usize];
        let (base, flap) = self.rest.positions.split_at(self.flap_start);
        out.clear();
        out.extend_from_slice(base);
        out.extend(flap.iter().map(|&[x, y, z]| [x, y, z + dz]));
    }

    fn name(&self) -> &'static str {
        "fast_flap"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crumpled_cloth;
    use glam::Vec3;

    fn dist(a: [f32; 3], b: [f32; 3]) -> f32 {
        Vec3::from(a).distance(Vec3::from(b))
    }

    #[test]
    fn frames_have_one_position_per_vertex_and_repeat() {
        let anims: Vec<Box<dyn Animation>> = vec![
            Box::new(FoldClosing::new(800, 10)),
            Box::new(Crumpling::new(800, 10, 4)),
            Box::new(FastFlap::new(800)),
        ];
        for anim in &anims {
            let n = anim.mesh().positions.len();
            assert!(anim
                .mesh()
                .triangles
                .iter()
                .flatten()
                .all(|&v| (v as usize) < n));
            let (mut a, mut b) = (Vec::new(), Vec::new());
            anim.positions(0, &mut a);
            assert_eq!(
                a,
                anim.mesh().positions,
                "{}: frame 0 is not the rest mesh",
                anim.name()
            );
            for frame in [1, 3, 5, 10, 17] {
                anim.positions(frame, &mut a);
                anim.positions(frame, &mut b);
                assert_eq!(a.len(), n, "{}", anim.name());
                assert_eq!(a, b, "{}: frame {frame} not deterministic", anim.name());
                assert!(a.iter().flatten().all(|c| c.is_finite()), "{}", anim.name());
            }
        }
    }

    #[test]
    fn fold_closes_to_half_a_cell() {
        let anim = FoldClosing::new(200, 8);
        let (nx, _) = grid_dims_for(200);
        let (cell, cols) = (1.0 / nx as f32, nx as usize + 1);
        // Smallest distance between a vertex left of the fold and one right of it.
        let gap = |frame| {
            let mut p = Vec::new();
            anim.positions(frame, &mut p);
            let side = |i: usize| (i % cols) as f32 * cell - 0.5;
            let mut best = f32::MAX;
            for a in (0..p.len()).filter(|&a| side(a) < -1.5 * cell) {
                for b in (0..p.len()).filter(|&b| side(b) > 1.5 * cell) {
                    best = best.min(dist(p[a], p[b]));
                }
            }
            best
        };
        let closed = gap(8);
        assert!(
            (closed - 0.5 * cell).abs() < 0.01 * cell,
            "closed gap {closed}, cell {cell}"
        );
        assert!(gap(4) > 2.0 * cell && (gap(9) - closed).abs() < 1e-6);
    }

    #[test]
    fn crumpling_ends_at_crumpled_cloth() {
        let anim = Crumpling::new(600, 6, 9);
        let mut p = Vec::new();
        anim.positions(6, &mut p);
        assert_eq!(p, crumpled_cloth(600, 9).positions);
        assert!(anim.mesh().positions.iter().all(|q| q[2].abs() < 1e-3));
    }

    #[test]
    fn flap_jumps_through_the_static_sheet() {
        let anim = FastFlap::new(400);
        let n = anim.mesh().positions.len() / 2;
        let mut p = Vec::new();
        for (frame, dz) in [(1, 2.0), (2, 0.0), (3, -2.0), (4, 0.0)] {
            anim.positions(frame, &mut p);
            assert_eq!(p[..n], anim.mesh().positions[..n]);
            assert!((p[n][2] - anim.mesh().positions[n][2] - dz).abs() < 1e-6);
        }
    }
}
