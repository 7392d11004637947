//! The pleated cloth of the peer comparison: an accordion-folded sheet whose neighbouring fold
//! walls are 0.4 cells apart, so at h = half an edge (the peer benchmark's thickness) each wall
//! is within h of both neighbours everywhere (walls ~0.8 h apart): contacts as dense as a
//! pressed garment pleat, from proximity alone.

use crate::{grid_dims_for, grid_sheet, hash_jitter, strip_lengths, Zigzag};
use rayon::prelude::*;
use selvedge::Mesh;
use std::f32::consts::PI;

/// Distance between neighbouring walls, in cells.
const WALL_GAP: f32 = 0.4;
/// Wall length along the fold, in cells.
const WALL_CELLS: f32 = 12.0;
/// Per-component vertex jitter, in cells: keeps parallel walls from being exactly aligned
/// (degenerate, borderline at every vertex) while walls stay 0.3 cells apart at least.
const JITTER: f32 = 0.05;

/// A sheet of about `triangles` triangles on the \[0,1\] x \[0,~1\] grid (cell = 1/nx), folded along
/// x into walls `WALL_CELLS` cells long, 0.4 cells apart, joined by half-circle bends; every
/// vertex jittered by up to 0.05 cells per component (a stateless hash of `seed` and the vertex).
/// Walls never touch: each owns a band of half-width 0.2 cells and the jitter stays inside it.
pub fn pleated_cloth(triangles: usize, seed: u64) -> Mesh {
    let (nx, ny) = grid_dims_for(triangles);
    let cell = 1.0 / nx as f32;
    let mut mesh = grid_sheet(nx, ny, cell);
    let gap = WALL_GAP * cell;
    let walls = ((nx as f32 / WALL_CELLS).floor() as usize).max(1);
    let fold = Zigzag::new(
        strip_lengths(1.0, 0.5 * PI * gap, &vec![1.0; walls], cell),
        gap,
    );
    let pose = fold.pose(PI);
    mesh.positions
        .par_iter_mut()
        .enumerate()
        .for_each(|(i, p)| {
            let [jx, jy, jz] = hash_jitter(seed, i).map(|j| j * JITTER * cell);
            let [x, z] = pose.map(p[0] + jx, jz);
            *p = [x, p[1] + jy, z];
        });
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::median_edge_length;

    #[test]
    fn walls_stack_close_and_the_mesh_keeps_its_size() {
        let mesh = pleated_cloth(36_000, 1);
        assert!(mesh.num_triangles() >= 36_000 && mesh.num_triangles() < 37_000);
        let (nx, _) = grid_dims_for(36_000);
        let cell = 1.0 / nx as f32;
        // Closed: the walls stack up along z, 0.4 cells apart, within about one wall length in x.
        let (lo, hi) = mesh
            .positions
            .iter()
            .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
                (lo.min(p[2]), hi.max(p[2]))
            });
        let walls = (nx as f32 / WALL_CELLS).floor();
        let height = (hi - lo) / cell;
        assert!(
            (height - (walls - 1.0) * WALL_GAP).abs() < 0.5,
            "stack height {height} cells"
        );
        let edge = median_edge_length(&mesh) / cell;
        assert!((0.9..1.1).contains(&edge), "median edge {edge} cells");
    }
}
