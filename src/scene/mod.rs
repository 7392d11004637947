//! Deterministic, seeded procedural cloth scenes for tests and benchmarks.
//!
//! Every generator is a pure function of its arguments (a ChaCha8 RNG seeded from `seed`, no
//! global state), so a failing test or a benchmark number can be reproduced from
//! (generator, size, seed) alone. Cloth scenes are sized by a target triangle count and built on
//! one regular grid, so their edge length is uniform and the thickness `h` can be chosen relative
//! to it (see [`median_edge_length`]).

// mod animation;

// pub use animation::{Animation, Crumpling, FastFlap, FoldClosing};

use crate::mesh::Mesh;
use glam::Vec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::f32::consts::{PI, TAU};

/// Gap between neighbouring layers of [`folded_cloth`], in cells.
const FOLD_GAP: f32 = 0.6;
/// Most layers [`folded_cloth`] stacks (3 = a Z/S shape with two bends).
const FOLD_LAYERS: u32 = 3;
/// Bound on the smooth displacement of each fold layer along its normal, in cells. Two layers
/// moving towards each other by this much still leave a gap of 0.6 - 2 * 0.2 = 0.2 cells.
const FOLD_WAVE: f32 = 0.2;
/// Per-component vertex jitter of [`folded_cloth`], in cells (uniform in +-this).
const FOLD_JITTER: f32 = 0.05;

/// Salts so that generators called with the same seed draw unrelated random streams.
const SALT_FOLD: u64 = 0x5EED_F01D_0000_0001;
const SALT_CRUMPLE: u64 = 0x5EED_C0FF_EE00_0002;
const SALT_SOUP: u64 = 0x5EED_50A9_0000_0003;

fn rng_for(seed: u64, salt: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ salt)
}

/// Regular grid sheet in the XY plane (z = 0): (nx+1)*(ny+1) vertices, 2*nx*ny triangles, cell
/// size `cell`. Vertex (i, j) is at index j*(nx+1)+i. Each quad is split along a diagonal that
/// alternates in a checker pattern, so the sheet has no preferred shear direction (and no row of
/// parallel diagonals that would make edge-edge tests systematically degenerate). Triangles wind
/// counter-clockwise seen from +z.
///
/// # Panics
/// If the vertex count does not fit `u32` indices.
pub fn grid_sheet(nx: u32, ny: u32, cell: f32) -> Mesh {
    let (cols, rows) = (nx as usize + 1, ny as usize + 1);
    assert!(
        cols.checked_mul(rows).is_some_and(|n| n <= u32::MAX as usize),
        "grid_sheet: a {nx}x{ny} grid needs more vertices than u32 indices address"
    );
    let positions = (0..rows)
        .flat_map(|j| (0..cols).map(move |i| [i as f32 * cell, j as f32 * cell, 0.0]))
        .collect();
    let stride = nx + 1;
    let mut triangles = Vec::with_capacity(2 * nx as usize * ny as usize);
    for j in 0..ny {
        for i in 0..nx {
            let v00 = j * stride + i;
            let (v10, v01) = (v00 + 1, v00 + stride);
            let v11 = v01 + 1;
            if (i + j) % 2 == 0 {
                triangles.push([v00, v10, v11]);
                triangles.push([v00, v11, v01]);
            } else {
                triangles.push([v00, v10, v01]);
                triangles.push([v10, v11, v01]);
            }
        }
    }
    Mesh::new(positions, triangles)
}

/// Grid dimensions (nx, ny) for about `triangles` triangles: 2*nx*ny is the smallest count
/// >= `triangles` among nearly square grids (nx <= ny <= nx + max(1, nx/16)), so sizes requested
/// by benchmarks are met without stretching cells. Never returns a zero dimension.
pub fn grid_dims_for(triangles: usize) -> (u32, u32) {
    let quads = triangles.div_ceil(2).max(1);
    let s = ((quads as f64).sqrt().floor() as usize).max(1);
    let lo = s.saturating_sub(s / 16 + 2).max(1);
    let mut best = (s + 1, s + 1);
    for nx in lo..=s + 1 {
        let ny = quads.div_ceil(nx);
        if ny < nx || ny - nx > (nx / 16).max(1) {
            continue;
        }
        let (total, skew) = (nx * ny, ny - nx);
        let (best_total, best_skew) = (best.0 * best.1, best.1 - best.0);
        if (total, skew) < (best_total, best_skew) {
            best = (nx, ny);
        }
    }
    let to_u32 = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
    (to_u32(best.0), to_u32(best.1))
}

/// One sinusoid of a smooth random field over the (rest) sheet.
#[derive(Clone, Copy, Debug)]
struct Wave {
    k: [f32; 2],
    phase: f32,
    amp: f32,
}

impl Wave {
    /// A wave of the given wavelength and amplitude with seeded direction and phase.
    fn random(rng: &mut ChaCha8Rng, wavelength: f32, amp: f32) -> Self {
        let angle = rng.random_range(0.0..TAU);
        let k = TAU / wavelength;
        Self { k: [k * angle.cos(), k * angle.sin()], phase: rng.random_range(0.0..TAU), amp }
    }

    fn eval(&self, x: f32, y: f32) -> f32 {
        self.amp * (self.k[0] * x + self.k[1] * y + self.phase).sin()
    }
}

/// Point and unit tangent (both in the x-z plane) at arc length `s` along a zigzag of `layers`
/// flat strips of length `len`, joined by half circles of radius `r`, stacked 2r apart in z.
fn zigzag(s: f32, layers: u32, len: f32, r: f32) -> ([f32; 2], [f32; 2]) {
    let period = len + PI * r;
    let k = ((s / period).floor().max(0.0) as u32).min(layers - 1);
    let local = s - k as f32 * period;
    let dir = if k % 2 == 0 { 1.0 } else { -1.0 };
    let x_start = if k % 2 == 0 { 0.0 } else { len };
    let z0 = 2.0 * r * k as f32;
    if local <= len || k + 1 == layers {
        ([x_start + dir * local, z0], [dir, 0.0])
    } else {
        let phi = (local - len) / r;
        let x_end = x_start + dir * len;
        (
            [x_end + dir * r * phi.sin(), z0 + r * (1.0 - phi.cos())],
            [dir * phi.cos(), phi.sin()],
        )
    }
}

/// A sheet of about `triangles` triangles, spanning [0,1] x [0,~1] before folding (cell = 1/nx),
/// folded along x into a Z/S shape of up to three stacked layers 0.6 cells apart, joined by tight
/// half-circle bends. This is the scene whose contacts are known in advance: layer-to-layer
/// distances sit in roughly [0.1, 1.1] cells, so `h = cell` finds contacts between all facing
/// layers, `h = 0.25 * cell` finds some, and `h = 0` finds none.
///
/// Distances vary because each layer is displaced along its normal by a smooth seeded field
/// (at most 0.2 cells) and every vertex is jittered by up to 0.05 cells per component. Layers never
/// touch or interpenetrate and no two vertices come closer than about 0.1 cells.
pub fn folded_cloth(triangles: usize, seed: u64) -> Mesh {
    let (nx, ny) = grid_dims_for(triangles);
    let cell = 1.0 / nx as f32;
    let mut mesh = grid_sheet(nx, ny, cell);
    let mut rng = rng_for(seed, SALT_FOLD);
    let r = 0.5 * FOLD_GAP * cell;
    let bend = PI * r;
    // As many layers as fit with each flat strip at least one cell long (tiny grids stay flat).
    let layers = (1..=FOLD_LAYERS)
        .rev()
        .find(|&k| (1.0 - (k - 1) as f32 * bend) / k as f32 >= cell)
        .unwrap_or(1);
    let len = (1.0 - (layers - 1) as f32 * bend) / layers as f32;
    // Wavelengths are a fraction of the sheet, so the field is smooth at any resolution.
    let waves: Vec<Wave> = (0..3)
        .map(|_| {
            let wavelength = rng.random_range(0.1..0.35);
            Wave::random(&mut rng, wavelength, 1.0 / 3.0)
        })
        .collect();
    for p in &mut mesh.positions {
        let (s, y) = (p[0], p[1]);
        let ([px, pz], [tx, tz]) = zigzag(s, layers, len, r);
        // tanh pushes the field towards its bounds so that narrow gaps are not vanishingly rare.
        let field: f32 = waves.iter().map(|w| w.eval(s, y)).sum();
        let w = FOLD_WAVE * cell * (2.0 * field).tanh();
        let (nx_, nz_) = (-tz, tx);
        let mut jitter = || rng.random_range(-FOLD_JITTER..FOLD_JITTER) * cell;
        let (jx, jy, jz) = (jitter(), jitter(), jitter());
        *p = [px + w * nx_ + jx, y + jy, pz + w * nz_ + jz];
    }
    mesh
}

/// A crumpled sheet: the [0,1] x [0,~1] grid displaced along z by a sum of seeded smooth waves
/// (octaves from 0.35 of the sheet down to about 6 cells) and compressed laterally by a seeded
/// factor in [0.3, 0.5] about its centre. The wave slopes are set so the surface keeps roughly its
/// rest area, which makes steep pleats whose walls are a few edge lengths apart: contacts far
/// outnumber triangles at `h` = edge length. It stays a height field over the compressed
/// rectangle, so it never self-intersects (no contacts at `h = 0`).
pub fn crumpled_cloth(triangles: usize, seed: u64) -> Mesh {
    const PER_OCTAVE: usize = 2;
    let (nx, ny) = grid_dims_for(triangles);
    let cell = 1.0 / nx as f32;
    let mut mesh = grid_sheet(nx, ny, cell);
    let mut rng = rng_for(seed, SALT_CRUMPLE);
    let squeeze: f32 = rng.random_range(0.3..0.5);
    let lambda_max = 0.35_f32;
    let lambda_min = (6.0 * cell).min(lambda_max);
    let octaves = ((lambda_max / lambda_min).log2().floor() as usize + 1).min(8);
    let n_waves = octaves * PER_OCTAVE;
    // RMS slope (over the compressed plane) that restores the rest area: 1/squeeze = sqrt(1+s^2).
    let slope = (1.0 / (squeeze * squeeze) - 1.0).sqrt();
    // Each sinusoid a*sin(k.x) has RMS slope a*k/(squeeze*sqrt 2); split the total evenly.
    let wave_slope = slope * (2.0 / n_waves as f32).sqrt();
    let waves: Vec<Wave> = (0..n_waves)
        .map(|i| {
            let octave = (i / PER_OCTAVE) as i32;
            let wavelength = lambda_max * 0.5_f32.powi(octave) * rng.random_range(0.8..1.25);
            let amp = wave_slope * squeeze * wavelength / TAU;
            Wave::random(&mut rng, wavelength, amp)
        })
        .collect();
    let (cx, cy) = (0.5, 0.5 * ny as f32 * cell);
    mesh.positions.par_iter_mut().for_each(|p| {
        let (x, y) = (p[0], p[1]);
        let z: f32 = waves.iter().map(|w| w.eval(x, y)).sum();
        *p = [cx + squeeze * (x - cx), cy + squeeze * (y - cy), z];
    });
    mesh
}

/// Random triangle soup: `n` independent triangles with edges of about `size` (near-equilateral,
/// randomly oriented) centred at seeded random points of the unit cube; each triangle has its own
/// three vertices. No shared topology means every close pair is a genuine candidate, which makes
/// this the unbiased workload for broad-phase tests.
///
/// # Panics
/// If `3 * n` does not fit `u32` indices.
pub fn random_triangles(n: usize, size: f32, seed: u64) -> Mesh {
    assert!(
        n.checked_mul(3).is_some_and(|v| v <= u32::MAX as usize),
        "random_triangles: {n} triangles need more vertices than u32 indices address"
    );
    let mut rng = rng_for(seed, SALT_SOUP);
    let circumradius = size / 3.0_f32.sqrt();
    let mut positions = Vec::with_capacity(3 * n);
    for _ in 0..n {
        let centre = Vec3::new(rng.random(), rng.random(), rng.random());
        let z: f32 = rng.random_range(-1.0..1.0);
        let azimuth: f32 = rng.random_range(0.0..TAU);
        let rxy = (1.0 - z * z).max(0.0).sqrt();
        let normal = Vec3::new(rxy * azimuth.cos(), rxy * azimuth.sin(), z);
        let (u, v) = normal.any_orthonormal_pair();
        let start: f32 = rng.random_range(0.0..TAU);
        for corner in 0..3 {
            let angle = start + corner as f32 * (TAU / 3.0) + rng.random_range(-0.3..0.3);
            let radius = circumradius * rng.random_range(0.8..1.2);
            positions.push((centre + radius * (angle.cos() * u + angle.sin() * v)).to_array());
        }
    }
    let triangles = (0..n as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    Mesh::new(positions, triangles)
}

/// Median edge length of `mesh` (each triangle's three edges; out-of-range indices are skipped),
/// the natural unit for choosing the thickness `h` of a scene. 0 for a mesh without triangles.
pub fn median_edge_length(mesh: &Mesh) -> f32 {
    let pos = |i: u32| mesh.positions.get(i as usize).map(|&p| Vec3::from(p));
    let mut lengths: Vec<f32> = mesh
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |e| (t[e], t[(e + 1) % 3])))
        .filter_map(|(a, b)| Some(pos(a)?.distance(pos(b)?)))
        .collect();
    if lengths.is_empty() {
        return 0.0;
    }
    let mid = lengths.len() / 2;
    *lengths.select_nth_unstable_by(mid, f32::total_cmp).1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_valid(mesh: &Mesh) {
        let n = mesh.positions.len() as u32;
        assert!(mesh.triangles.iter().flatten().all(|&v| v < n), "index out of range");
        assert!(mesh.positions.iter().flatten().all(|c| c.is_finite()), "non-finite position");
    }

    fn dist(a: [f32; 3], b: [f32; 3]) -> f32 {
        Vec3::from(a).distance(Vec3::from(b))
    }

    #[test]
    fn grid_sheet_layout_and_winding() {
        let m = grid_sheet(3, 2, 0.5);
        assert_eq!(m.positions.len(), 12);
        assert_eq!(m.triangles.len(), 12);
        assert_eq!(m.positions[2 * 4 + 3], [1.5, 1.0, 0.0]);
        assert_valid(&m);
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| Vec3::from(m.positions[i as usize]));
            assert!((b - a).cross(c - a).z > 0.0, "triangle {t:?} is not CCW from +z");
        }
        assert!((median_edge_length(&m) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn grid_dims_near_target_and_square() {
        for target in [0, 1, 2, 3, 10, 100, 999, 2000, 12_345, 100_000, 1_000_000] {
            let (nx, ny) = grid_dims_for(target);
            let count = 2 * nx as usize * ny as usize;
            assert!(nx >= 1 && ny >= nx && ny - nx <= (nx / 16).max(1), "{target}: {nx}x{ny}");
            assert!(count >= target, "{target}: {count}");
            assert!(count <= target + target / 20 + 8, "{target}: {count}");
        }
    }

    #[test]
    fn generators_valid_sized_and_deterministic() {
        type Gen = fn(u64) -> Mesh;
        let gens: [(&str, Gen); 3] = [
            ("folded", |s| folded_cloth(1500, s)),
            ("crumpled", |s| crumpled_cloth(1500, s)),
            ("soup", |s| random_triangles(1500, 0.02, s)),
        ];
        for (name, gen) in gens {
            let a = gen(7);
            assert_valid(&a);
            let t = a.triangles.len();
            assert!((1500..=1600).contains(&t), "{name}: {t} triangles");
            assert_eq!(a, gen(7), "{name}: not deterministic");
            assert_ne!(a.positions, gen(8).positions, "{name}: seed ignored");
            assert!(median_edge_length(&a) > 0.0, "{name}");
        }
    }

    #[test]
    fn folded_cloth_has_close_layers_but_no_coincident_vertices() {
        let m = folded_cloth(2000, 3);
        let (nx, _) = grid_dims_for(2000);
        let cell = 1.0 / nx as f32;
        let cols = nx as usize + 1;
        let (mut min_any, mut cross_close) = (f32::MAX, 0usize);
        for a in 0..m.positions.len() {
            for b in a + 1..m.positions.len() {
                let d = dist(m.positions[a], m.positions[b]);
                min_any = min_any.min(d);
                // Far apart along the sheet (other layer) but close in space.
                if (a % cols).abs_diff(b % cols) >= 3 && d < cell {
                    cross_close += 1;
                }
            }
        }
        assert!(min_any > 0.05 * cell, "vertices {min_any} apart (cell {cell})");
        assert!(cross_close > m.positions.len(), "only {cross_close} cross-layer close pairs");
    }

    #[test]
    fn crumpled_cloth_is_compressed_and_dense() {
        let m = crumpled_cloth(2000, 5);
        let (nx, _) = grid_dims_for(2000);
        let cols = nx as usize + 1;
        let (lo, hi) = m.positions.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| {
            (lo.min(p[0]), hi.max(p[0]))
        });
        assert!(hi - lo <= 0.5 + 1e-4 && hi - lo >= 0.3 - 1e-4, "x extent {}", hi - lo);
        // Vertex pairs that are not grid neighbours yet within one edge length: many per vertex.
        let h = median_edge_length(&m);
        let mut close = 0usize;
        for a in 0..m.positions.len() {
            for b in a + 1..m.positions.len() {
                let (di, dj) = ((a % cols).abs_diff(b % cols), (a / cols).abs_diff(b / cols));
                if di.max(dj) >= 2 && dist(m.positions[a], m.positions[b]) < h {
                    close += 1;
                }
            }
        }
        assert!(close > m.positions.len(), "only {close} close pairs");
    }

    #[test]
    fn random_triangles_have_requested_size() {
        let m = random_triangles(500, 0.01, 1);
        let e = median_edge_length(&m);
        assert!((0.006..0.014).contains(&e), "median edge {e}");
        assert!(m.positions.iter().flatten().all(|&c| (-0.02..1.02).contains(&c)));
    }
}
