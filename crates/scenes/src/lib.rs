//! Deterministic, seeded procedural cloth scenes for tests and benchmarks.
//!
//! Every generator is a pure function of its arguments (a ChaCha8 RNG seeded from `seed` plus a
//! stateless per-vertex hash, no global state), so a failing test or a benchmark number can be
//! reproduced from (generator, size, seed) alone. Cloth scenes are sized by a target triangle count
//! and built on one regular grid spanning \[0,1\] x \[0,~1\] (cell = 1/nx), so edge lengths are uniform
//! and the thickness `h` can be chosen relative to them (see [`median_edge_length`]).
//!
//! The folded scenes stack layers with the accordion map `Zigzag`: a fold whose layers climb
//! monotonically can't cross itself, so contacts come from proximity, never from interpenetration.

mod animation;
pub mod mesh_io;
pub mod newton;
mod pleat;

pub use animation::{Animation, Crumpling, FastFlap, FoldClosing};
pub use newton::{sheet_copies, two_sheets, Diagonal};
pub use pleat::pleated_cloth;

use glam::Vec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use selvedge::Mesh;
use std::f32::consts::{PI, TAU};

/// Gap between neighbouring layers of the folded scenes, in cells.
const FOLD_GAP: f32 = 0.6;
/// Layers of [`folded_cloth`] (3 = a Z/S shape with two bends).
const FOLD_LAYERS: usize = 3;
/// Bound on the smooth displacement of a sheet along its normal, in cells. Two facing layers
/// moving towards each other by this much keep a gap of 0.6 - 2 * 0.2 = 0.2 cells.
const FOLD_WAVE: f32 = 0.2;
/// Per-component vertex jitter of the folded scenes, in cells (uniform in +-this).
const FOLD_JITTER: f32 = 0.05;
/// Largest slope of the large-scale height warp of [`crumpled_cloth`]; it tilts the stack so the
/// tree isn't axis-aligned, and bounds how much it narrows the gaps (by 1/sqrt(1 + 0.5^2)).
const WARP_SLOPE: f32 = 0.5;

/// Salts so that generators called with the same seed draw unrelated random streams.
const SALT_FOLD: u64 = 0x5EED_F01D_0000_0001;
const SALT_CRUMPLE: u64 = 0x5EED_C0FF_EE00_0002;
const SALT_SOUP: u64 = 0x5EED_50A9_0000_0003;

fn rng_for(seed: u64, salt: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ salt)
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Three values in [-1, 1) from (seed, vertex index): stateless, so vertices can be placed in
/// parallel and an animation reproduces the same jitter at every frame.
pub(crate) fn hash_jitter(seed: u64, index: usize) -> [f32; 3] {
    let mut h = splitmix64(seed ^ (index as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    std::array::from_fn(|_| {
        h = splitmix64(h);
        (h >> 40) as f32 / (1u64 << 23) as f32 - 1.0
    })
}

/// Regular grid sheet in the XY plane (z = 0): (nx+1)*(ny+1) vertices, 2*nx*ny triangles, cell
/// size `cell`. Vertex (i, j) is at index j*(nx+1)+i. Each quad is split along a diagonal that
/// alternates in a checker pattern, so the sheet has no preferred shear direction (and no rows of
/// parallel diagonals that would make edge-edge tests systematically degenerate). Triangles wind
/// counter-clockwise seen from +z.
///
/// # Panics
/// If the vertex count does not fit `u32` indices.
pub fn grid_sheet(nx: u32, ny: u32, cell: f32) -> Mesh {
    let (cols, rows) = (nx as usize + 1, ny as usize + 1);
    assert!(
        cols.checked_mul(rows)
            .is_some_and(|n| n <= u32::MAX as usize),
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
/// at least `triangles` among nearly square grids (nx <= ny <= nx + max(1, nx/16)), so sizes requested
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
        if (nx * ny, ny - nx) < (best.0 * best.1, best.1 - best.0) {
            best = (nx, ny);
        }
    }
    let to_u32 = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
    (to_u32(best.0), to_u32(best.1))
}

/// One sinusoid of a smooth random field over the plane.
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
        Self {
            k: [k * angle.cos(), k * angle.sin()],
            phase: rng.random_range(0.0..TAU),
            amp,
        }
    }

    fn eval(&self, x: f32, y: f32) -> f32 {
        self.amp * (self.k[0] * x + self.k[1] * y + self.phase).sin()
    }
}

/// Three waves with wavelengths a fraction of the sheet (smooth at any resolution), summing to
/// at most 1 in magnitude.
fn sheet_waves(rng: &mut ChaCha8Rng) -> Vec<Wave> {
    (0..3)
        .map(|_| {
            let wavelength = rng.random_range(0.1..0.35);
            Wave::random(rng, wavelength, 1.0 / 3.0)
        })
        .collect()
}

/// Smooth normal offset of the sheet at rest point (s, y), in cells, |offset| < [`FOLD_WAVE`].
/// tanh pushes the field towards its bounds so that narrow gaps are not vanishingly rare.
fn sheet_offset(waves: &[Wave], s: f32, y: f32) -> f32 {
    let field: f32 = waves.iter().map(|w| w.eval(s, y)).sum();
    FOLD_WAVE * (2.0 * field).tanh()
}

/// A planar accordion centre line: flat strips of the given lengths that, when closed, stack
/// `spacing` apart, joined by bends whose arc length is that of a half circle of diameter
/// `spacing`. Strips alternate direction and bends alternate turning left and right, so the line
/// climbs monotonically along its first normal; each strip and bend owns a disjoint band of
/// half-width `spacing / 2`, so offsetting points by less than that along the normal (the map
/// [`Pose::map`]) never makes two of them meet. Partly opened (bend angle < π), it is a
/// staircase that stays embedded too, which is what lets animations fold without crossing.
#[derive(Clone, Debug)]
pub(crate) struct Zigzag {
    lengths: Vec<f32>,
    spacing: f32,
}

/// A piece of a posed [`Zigzag`]: starts at arc length `s0`, point `p0`, heading `h0`, with
/// constant curvature `kappa` (0 for a strip).
#[derive(Clone, Copy, Debug)]
struct Segment {
    s0: f32,
    p0: [f32; 2],
    h0: f32,
    kappa: f32,
}

impl Segment {
    /// Point and heading at arc length `a` past the start. Uses the chord form
    /// (length a * sinc(turn / 2)) so that nearly straight bends stay exact in f32.
    fn at(&self, a: f32) -> ([f32; 2], f32) {
        let turn = self.kappa * a;
        let half = 0.5 * turn;
        let sinc = if half.abs() < 1e-4 {
            1.0 - half * half / 6.0
        } else {
            half.sin() / half
        };
        let chord = a * sinc;
        let (sm, cm) = (self.h0 + half).sin_cos();
        (
            [self.p0[0] + chord * cm, self.p0[1] + chord * sm],
            self.h0 + turn,
        )
    }
}

/// A [`Zigzag`] with its bends turned by a given angle.
#[derive(Clone, Debug)]
pub(crate) struct Pose(Vec<Segment>);

impl Zigzag {
    pub(crate) fn new(lengths: Vec<f32>, spacing: f32) -> Self {
        Self { lengths, spacing }
    }

    /// Arc length of each bend.
    fn bend_len(&self) -> f32 {
        0.5 * PI * self.spacing
    }

    /// The centre line with every bend turned by `theta`: 0 is a straight line, π the closed
    /// stack (first strip along +x at height 0, the next along -x at height `spacing`, ...).
    pub(crate) fn pose(&self, theta: f32) -> Pose {
        let bend = self.bend_len();
        let kappa = theta / bend;
        let mut segments = Vec::with_capacity(2 * self.lengths.len());
        let mut cur = Segment {
            s0: 0.0,
            p0: [0.0; 2],
            h0: 0.0,
            kappa: 0.0,
        };
        for (k, &len) in self.lengths.iter().enumerate() {
            segments.push(cur);
            if k + 1 == self.lengths.len() {
                break;
            }
            let (p, h) = cur.at(len);
            let turn = if k % 2 == 0 { kappa } else { -kappa };
            cur = Segment {
                s0: cur.s0 + len,
                p0: p,
                h0: h,
                kappa: turn,
            };
            segments.push(cur);
            let (p, h) = cur.at(bend);
            cur = Segment {
                s0: cur.s0 + bend,
                p0: p,
                h0: h,
                kappa: 0.0,
            };
        }
        Pose(segments)
    }
}

impl Pose {
    /// The point at arc length `s`, offset by `v` along the left normal. Arc lengths past either
    /// end continue the end strips straight.
    pub(crate) fn map(&self, s: f32, v: f32) -> [f32; 2] {
        let i = self.0.partition_point(|seg| seg.s0 <= s).saturating_sub(1);
        let Some(seg) = self.0.get(i) else {
            return [s, v];
        };
        let (p, h) = seg.at(s - seg.s0);
        let (sh, ch) = h.sin_cos();
        [p[0] - v * sh, p[1] + v * ch]
    }
}

/// Splits `total` arc length into strips proportional to `weights`, separated by bends of arc
/// length `bend`, using fewer strips (the first weights) until each is at least `min_len`.
pub(crate) fn strip_lengths(total: f32, bend: f32, weights: &[f32], min_len: f32) -> Vec<f32> {
    for n in (2..=weights.len()).rev() {
        let w = &weights[..n];
        let sum: f32 = w.iter().sum();
        let avail = total - (n - 1) as f32 * bend;
        let lengths: Vec<f32> = w.iter().map(|x| avail * x / sum).collect();
        if lengths.iter().all(|&l| l >= min_len) {
            return lengths;
        }
    }
    vec![total]
}

/// A sheet of about `triangles` triangles, spanning \[0,1\] x \[0,~1\] before folding (cell = 1/nx),
/// folded along x into a Z/S shape of three stacked layers 0.6 cells apart, joined by tight
/// half-circle bends. This is the scene whose contacts are known in advance: layer-to-layer
/// distances lie in about [0.1, 1.1] cells, so `h = cell` finds contacts between all facing
/// layers, `h = 0.25 * cell` finds some, and `h = 0` finds none.
///
/// Distances vary because the sheet is offset along its normal by a smooth seeded field (at most
/// 0.2 cells) and every vertex is jittered by up to 0.05 cells per component. Layers never touch
/// and no two vertices come closer than about 0.1 cells. Tiny grids (nx < 6) fold less or not at
/// all, since every layer must be at least one cell long.
pub fn folded_cloth(triangles: usize, seed: u64) -> Mesh {
    let (nx, ny) = grid_dims_for(triangles);
    let cell = 1.0 / nx as f32;
    let mut mesh = grid_sheet(nx, ny, cell);
    let mut rng = rng_for(seed, SALT_FOLD);
    let gap = FOLD_GAP * cell;
    let fold = Zigzag::new(
        strip_lengths(1.0, 0.5 * PI * gap, &[1.0; FOLD_LAYERS], cell),
        gap,
    );
    let pose = fold.pose(PI);
    let waves = sheet_waves(&mut rng);
    let jitter_seed: u64 = rng.random();
    mesh.positions
        .par_iter_mut()
        .enumerate()
        .for_each(|(i, p)| {
            let [jx, jy, jz] = hash_jitter(jitter_seed, i).map(|j| j * FOLD_JITTER * cell);
            let (s, y) = (p[0], p[1]);
            let [x, z] = pose.map(s + jx, sheet_offset(&waves, s, y) * cell + jz);
            *p = [x, y + jy, z];
        });
    mesh
}

/// Seeded strip weights for one axis of [`crumpled_cloth`]: the axis is compressed by a factor
/// drawn from [0.3, 0.5], i.e. folded into 2 or 3 strips of unequal (+-30%) length, so the bends
/// of successive layers don't line up.
fn crumple_weights(rng: &mut ChaCha8Rng) -> Vec<f32> {
    let squeeze: f32 = rng.random_range(0.3..0.5);
    let strips = (1.0 / squeeze).round() as usize;
    (0..strips).map(|_| rng.random_range(0.7..1.3)).collect()
}

/// The crumple of [`crumpled_cloth`] as a function of progress, shared with the
/// [`Crumpling`] animation so its last frame is exactly that mesh.
#[derive(Clone, Debug)]
struct Crumple {
    cell: f32,
    /// Folds the sheet along x into a stack of layers `FOLD_GAP` cells apart.
    x_fold: Zigzag,
    /// Folds that stack, as a slab, along y; its spacing is the slab thickness plus one gap.
    y_fold: Zigzag,
    /// Height of the slab's mid-plane above its lowest layer.
    z_mid: f32,
    sheet: Vec<Wave>,
    warp: Vec<Wave>,
    jitter_seed: u64,
}

impl Crumple {
    fn new(nx: u32, ny: u32, seed: u64) -> Self {
        let cell = 1.0 / nx as f32;
        let mut rng = rng_for(seed, SALT_CRUMPLE);
        let gap = FOLD_GAP * cell;
        let weights = crumple_weights(&mut rng);
        let x_fold = Zigzag::new(
            strip_lengths(1.0, 0.5 * PI * gap, &weights, 2.0 * cell),
            gap,
        );
        let x_layers = x_fold.lengths.len();
        // Slab half-thickness (x_layers - 1) * gap / 2 plus the sheet's largest offset
        // (0.2 + 0.05 cells) stays below half this spacing (by 0.1 cells, so the inner sheets of
        // the coarsely sampled y bends keep clear), so the y fold is embedded too.
        let y_spacing = x_layers as f32 * gap + 0.1 * cell;
        let weights = crumple_weights(&mut rng);
        let y_len = ny as f32 * cell;
        let y_fold = Zigzag::new(
            strip_lengths(y_len, 0.5 * PI * y_spacing, &weights, 2.0 * cell),
            y_spacing,
        );
        let sheet = sheet_waves(&mut rng);
        let warp = (0..3)
            .map(|_| {
                let wavelength = rng.random_range(0.1..0.3);
                Wave::random(&mut rng, wavelength, WARP_SLOPE / 3.0 * wavelength / TAU)
            })
            .collect();
        let jitter_seed = rng.random();
        let z_mid = 0.5 * (x_layers - 1) as f32 * gap;
        Self {
            cell,
            x_fold,
            y_fold,
            z_mid,
            sheet,
            warp,
            jitter_seed,
        }
    }

    /// Places the rest grid `grid` at progress `t` in [0, 1] into `out`: the x fold closes over
    /// the first half (while the sheet offsets grow in), the y fold over the second half, and the
    /// height warp grows throughout. Each stage is embedded, so every frame is.
    fn place(&self, grid: &[[f32; 3]], t: f32, out: &mut Vec<[f32; 3]>) {
        let t = t.clamp(0.0, 1.0);
        let x_pose = self.x_fold.pose(PI * (2.0 * t).min(1.0));
        let y_pose = self.y_fold.pose(PI * (2.0 * t - 1.0).max(0.0));
        let noise = (2.0 * t).min(1.0) * self.cell;
        out.clear();
        out.par_extend(grid.par_iter().enumerate().map(|(i, &[s, y, _])| {
            let [jx, jy, jz] = hash_jitter(self.jitter_seed, i).map(|j| j * FOLD_JITTER * noise);
            let v = sheet_offset(&self.sheet, s, y) * noise + jz;
            let [x, z] = x_pose.map(s + jx, v);
            let [y, z] = y_pose.map(y + jy, z - self.z_mid);
            let lift: f32 = self.warp.iter().map(|w| w.eval(x, y)).sum();
            [x, y, z + self.z_mid + t * lift]
        }));
    }
}

/// A crumpled sheet of about `triangles` triangles: the \[0,1\] x \[0,~1\] grid compressed by a seeded
/// factor in [0.3, 0.5] along each of x and y by folding it onto itself (an x accordion of 2-3
/// unequal layers, then the resulting slab folded along y into 2-3 more), with the smooth seeded
/// normal offsets and jitter of [`folded_cloth`], and finally bent by a large-scale smooth height
/// warp (slope <= 0.5).
///
/// Deviation from "displace by waves, then compress": a height field never folds onto itself,
/// so compressing one brings only its own neighbours closer (no contacts between far-apart parts
/// of the sheet at `h` = edge length). Folding does, while staying intersection-free: 4 to 9
/// layers about 0.1..1.2 cells apart, so contacts far outnumber triangles at `h` = edge length
/// and there are none at `h = 0`.
pub fn crumpled_cloth(triangles: usize, seed: u64) -> Mesh {
    let (nx, ny) = grid_dims_for(triangles);
    let mut mesh = grid_sheet(nx, ny, 1.0 / nx as f32);
    let mut out = Vec::with_capacity(mesh.positions.len());
    Crumple::new(nx, ny, seed).place(&mesh.positions, 1.0, &mut out);
    mesh.positions = out;
    mesh
}

/// Random triangle soup: `n` independent triangles with edges of about `size` (near-equilateral,
/// randomly oriented) centred at seeded random points of the unit cube; each triangle has its own
/// three vertices. Without shared topology every close pair is a genuine candidate, which makes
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
    let triangles = (0..n as u32)
        .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
        .collect();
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
        assert!(
            mesh.triangles.iter().flatten().all(|&v| v < n),
            "index out of range"
        );
        assert!(
            mesh.positions.iter().flatten().all(|c| c.is_finite()),
            "non-finite position"
        );
    }

    fn dist(a: [f32; 3], b: [f32; 3]) -> f32 {
        Vec3::from(a).distance(Vec3::from(b))
    }

    /// (smallest distance between vertices, number of vertex pairs at least 3 grid steps apart
    /// but closer than `near`), by brute force over a grid mesh with `cols` columns.
    fn pair_stats(m: &Mesh, cols: usize, near: f32) -> (f32, usize) {
        let (mut min_any, mut far_near) = (f32::MAX, 0);
        for a in 0..m.positions.len() {
            for b in a + 1..m.positions.len() {
                let d = dist(m.positions[a], m.positions[b]);
                min_any = min_any.min(d);
                let (di, dj) = ((a % cols).abs_diff(b % cols), (a / cols).abs_diff(b / cols));
                if di.max(dj) >= 3 && d < near {
                    far_near += 1;
                }
            }
        }
        (min_any, far_near)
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
            assert!(
                (b - a).cross(c - a).z > 0.0,
                "triangle {t:?} is not CCW from +z"
            );
        }
        assert!((median_edge_length(&m) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn grid_dims_near_target_and_square() {
        for target in [0, 1, 2, 3, 10, 100, 999, 2000, 12_345, 100_000, 1_000_000] {
            let (nx, ny) = grid_dims_for(target);
            let count = 2 * nx as usize * ny as usize;
            assert!(
                nx >= 1 && ny >= nx && ny - nx <= (nx / 16).max(1),
                "{target}: {nx}x{ny}"
            );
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
        // Tiny sizes still give valid meshes.
        for t in [0, 1, 2, 8, 30] {
            assert_valid(&folded_cloth(t, 1));
            assert_valid(&crumpled_cloth(t, 1));
        }
    }

    #[test]
    fn folded_cloth_has_close_layers_but_no_coincident_vertices() {
        let m = folded_cloth(2000, 3);
        let (nx, _) = grid_dims_for(2000);
        let cell = 1.0 / nx as f32;
        let (min_any, cross_close) = pair_stats(&m, nx as usize + 1, cell);
        assert!(
            min_any > 0.05 * cell,
            "vertices {min_any} apart (cell {cell})"
        );
        assert!(
            cross_close > m.positions.len() / 4,
            "only {cross_close} cross-layer close pairs"
        );
        let (_, cross_touch) = pair_stats(&m, nx as usize + 1, 0.25 * cell);
        assert!(
            cross_touch < cross_close / 4,
            "{cross_touch} pairs within 0.25 cell"
        );
    }

    #[test]
    fn crumpled_cloth_is_compressed_and_dense() {
        let m = crumpled_cloth(2000, 5);
        let (nx, _) = grid_dims_for(2000);
        let cell = 1.0 / nx as f32;
        let extent = |axis: usize| {
            let (lo, hi) = m
                .positions
                .iter()
                .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
                    (lo.min(p[axis]), hi.max(p[axis]))
                });
            hi - lo
        };
        assert!(
            extent(0) < 0.8 && extent(1) < 0.8,
            "{} x {}",
            extent(0),
            extent(1)
        );
        let h = median_edge_length(&m);
        assert!(
            (0.8 * cell..1.2 * cell).contains(&h),
            "median edge {h}, cell {cell}"
        );
        let (min_any, far_near) = pair_stats(&m, nx as usize + 1, h);
        assert!(
            min_any > 0.05 * cell,
            "vertices {min_any} apart (cell {cell})"
        );
        assert!(
            far_near > m.positions.len() / 3,
            "only {far_near} close far-apart pairs"
        );
    }

    #[test]
    fn random_triangles_have_requested_size() {
        let m = random_triangles(500, 0.01, 1);
        let e = median_edge_length(&m);
        assert!((0.006..0.014).contains(&e), "median edge {e}");
        assert!(m
            .positions
            .iter()
            .flatten()
            .all(|&c| (-0.02..1.02).contains(&c)));
    }

    #[test]
    fn zigzag_closes_into_a_stack() {
        let z = Zigzag::new(vec![1.0, 2.0, 1.5], 0.2);
        let pose = z.pose(PI);
        let bend = z.bend_len();
        let close =
            |a: [f32; 2], b: [f32; 2]| (a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4;
        assert!(close(pose.map(0.5, 0.0), [0.5, 0.0]));
        // Second strip runs back along -x one spacing up; its left normal points down.
        assert!(close(pose.map(1.0 + bend + 0.5, 0.0), [0.5, 0.2]));
        assert!(close(pose.map(1.0 + bend + 0.5, 0.05), [0.5, 0.15]));
        assert!(close(pose.map(3.0 + 2.0 * bend + 0.25, 0.0), [-0.75, 0.4]));
        let flat = z.pose(0.0);
        assert!(close(flat.map(2.7, 0.1), [2.7, 0.1]));
    }
}
