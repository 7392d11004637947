//! Newton's self-collision benchmark scenes: two parallel square sheets a small gap apart, and
//! many small copies of that pair laid out side by side (Newton 1.8's
//! `TriMeshCollisionDetector` benchmark, with its published contact counts as check values).
//!
//! Each sheet is an `n` × `n` grid of vertices in a plane of constant z; every cell is split
//! along the same diagonal ([`Diagonal`]), so the sheet is a regular, shear-biased mesh (unlike
//! [`grid_sheet`](crate::grid_sheet)'s checker pattern).

use selvedge::Mesh;

/// Which diagonal splits every grid cell (vertex (i, j) at (i, j) · spacing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Diagonal {
    /// From (i, j) to (i+1, j+1): triangles (00, 10, 11) and (00, 11, 01).
    Main,
    /// From (i+1, j) to (i, j+1): triangles (00, 10, 01) and (10, 11, 01).
    Anti,
}

/// The scene Newton's check values were measured on: [`Diagonal::Main`] (see the bench's
/// `newton` section: both diagonals give the same counts there, the scene being symmetric).
pub const NEWTON_DIAGONAL: Diagonal = Diagonal::Main;

/// Appends one `n` × `n` sheet at height `z`, its vertex (0, 0) at `origin`, wound
/// counter-clockwise seen from +z.
fn push_sheet(mesh: &mut Mesh, n: usize, spacing: f32, origin: [f32; 3], diagonal: Diagonal) {
    let base = mesh.positions.len() as u32;
    for j in 0..n {
        for i in 0..n {
            mesh.positions.push([
                origin[0] + i as f32 * spacing,
                origin[1] + j as f32 * spacing,
                origin[2],
            ]);
        }
    }
    let n32 = n as u32;
    for j in 0..n32.saturating_sub(1) {
        for i in 0..n32 - 1 {
            let v00 = base + j * n32 + i;
            let (v10, v01) = (v00 + 1, v00 + n32);
            let v11 = v01 + 1;
            match diagonal {
                Diagonal::Main => {
                    mesh.triangles.push([v00, v10, v11]);
                    mesh.triangles.push([v00, v11, v01]);
                }
                Diagonal::Anti => {
                    mesh.triangles.push([v00, v10, v01]);
                    mesh.triangles.push([v10, v11, v01]);
                }
            }
        }
    }
}

/// Two `n` × `n`-vertex sheets of cell `spacing`, the first at z = 0 and the second at z = `gap`,
/// directly above it: 2 n² vertices, 4 (n − 1)² triangles, split along [`NEWTON_DIAGONAL`].
/// Newton's scene is `two_sheets(256, 0.01, 0.006)` at h = 0.012 (260,100 triangles).
///
/// # Panics
/// If the vertex count does not fit `u32` indices.
pub fn two_sheets(n: usize, spacing: f32, gap: f32) -> Mesh {
    two_sheets_with(n, spacing, gap, NEWTON_DIAGONAL)
}

/// [`two_sheets`] with the diagonal chosen.
///
/// # Panics
/// If the vertex count does not fit `u32` indices.
pub fn two_sheets_with(n: usize, spacing: f32, gap: f32, diagonal: Diagonal) -> Mesh {
    sheet_copies_with(n, 1, spacing, gap, diagonal)
}

/// `copies` copies of [`two_sheets`]`(n, spacing, gap)` on a square grid of
/// ⌈√copies⌉ columns, with a whole sheet's width of empty space between neighbours (so copies
/// never touch for any h below that width). Newton's scene is `sheet_copies(16, 1024, 0.01,
/// 0.006)` at h = 0.012 (921,600 triangles, 0.15 of space between copies).
///
/// # Panics
/// If the vertex count does not fit `u32` indices.
pub fn sheet_copies(n: usize, copies: usize, spacing: f32, gap: f32) -> Mesh {
    sheet_copies_with(n, copies, spacing, gap, NEWTON_DIAGONAL)
}

/// [`sheet_copies`] with the diagonal chosen.
///
/// # Panics
/// If the vertex count does not fit `u32` indices.
pub fn sheet_copies_with(
    n: usize,
    copies: usize,
    spacing: f32,
    gap: f32,
    diagonal: Diagonal,
) -> Mesh {
    let vertices = n
        .checked_mul(n)
        .and_then(|v| v.checked_mul(2 * copies))
        .filter(|&v| v <= u32::MAX as usize);
    assert!(
        vertices.is_some(),
        "sheet_copies: {copies} copies of two {n}x{n} sheets need more vertices than u32 indices address"
    );
    let cells = n.saturating_sub(1);
    let mut mesh = Mesh::new(
        Vec::with_capacity(vertices.unwrap_or(0)),
        Vec::with_capacity(4 * cells * cells * copies),
    );
    let columns = (copies as f64).sqrt().ceil().max(1.0) as usize;
    let pitch = 2.0 * cells as f32 * spacing;
    for c in 0..copies {
        let (x, y) = ((c % columns) as f32 * pitch, (c / columns) as f32 * pitch);
        for z in [0.0, gap] {
            push_sheet(&mut mesh, n, spacing, [x, y, z], diagonal);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_match_newtons_scenes() {
        let m = two_sheets(256, 0.01, 0.006);
        assert_eq!(m.num_triangles(), 260_100);
        assert_eq!(m.num_vertices(), 2 * 256 * 256);
        let c = sheet_copies(16, 1024, 0.01, 0.006);
        assert_eq!(c.num_triangles(), 921_600);
        assert_eq!(c.num_vertices(), 1024 * 2 * 256);
    }

    #[test]
    fn sheets_are_stacked_and_wound_up() {
        for d in [Diagonal::Main, Diagonal::Anti] {
            let m = two_sheets_with(3, 0.5, 0.25, d);
            assert_eq!(m.num_triangles(), 16);
            assert!(m.positions[..9].iter().all(|p| p[2] == 0.0));
            assert!(m.positions[9..].iter().all(|p| p[2] == 0.25));
            for t in &m.triangles {
                let [a, b, c] = t.map(|v| m.positions[v as usize]);
                let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
                assert!(cross > 0.0, "{d:?}: triangle {t:?} wound clockwise");
                // One diagonal per cell, the same everywhere.
                let diag = [(a, b), (b, c), (c, a)]
                    .iter()
                    .find(|(p, q)| (p[0] - q[0]).abs() > 0.1 && (p[1] - q[1]).abs() > 0.1)
                    .map(|(p, q)| (q[0] - p[0]) * (q[1] - p[1]) > 0.0)
                    .expect("a diagonal edge");
                assert_eq!(diag, d == Diagonal::Main);
            }
        }
    }

    #[test]
    fn copies_keep_their_distance() {
        let m = sheet_copies(4, 5, 0.1, 0.05);
        assert_eq!(m.num_triangles(), 5 * 4 * 9);
        // Copy 1 starts a sheet's width (0.3) past the end of copy 0 (x = 0.3).
        let first_of = |c: usize| m.positions[c * 32];
        assert_eq!(first_of(1), [0.6, 0.0, 0.0]);
        assert_eq!(first_of(3), [0.0, 0.6, 0.0]);
    }
}
