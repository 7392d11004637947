//! CCD harness: GPU and CPU-mirror impacts over a step, and the check against the f64
//! reference (`brute_force::ccd`): every certain hit reported, at a time consistent with it.

use glam::DVec3;
use selvedge::cpu::brute_force::ccd::{all_pairs, Toi};
use selvedge::cpu::CpuPipeline;
use selvedge::{Config, Contacts, Detector, Mesh, Topology};

use super::gpu;

/// A reported t may be this much before the reference's earliest impact (the margin lets an
/// interval just before contact through; README, "CCD"), for coordinates of magnitude ~1 ...
pub const T_EARLY: f64 = 1e-3;
/// Random and far-from-origin motions check only that t is never late (a wildly rotating pair
/// can use up the test budget and be reported at the start of an earlier interval).
pub const ANY_EARLIER: f64 = f64::INFINITY;
/// ... and this much after its witness (the reference's and the stage's dyadic resolutions).
pub const T_LATE: f64 = 2e-6;

/// `detect` with CCD from `start` to `end` at thickness h.
pub fn gpu_ccd(start: &Mesh, end: &[[f32; 3]], h: f32) -> Contacts {
    let g = gpu();
    let config = Config {
        ccd: true,
        ..Config::new(h)
    };
    let mut det = Detector::new(&g.device, &g.queue, g.pipelines.clone(), start, config).unwrap();
    det.write_end_positions(&g.queue, end).unwrap();
    let c = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(c.is_canonical(), "CCD lists not canonical");
    // Ordered on the GPU (canonical_order's `*_ccd` pass), not by a host sort.
    assert_eq!(det.host_sorts(), 0, "detect ordered the lists on the host");
    c
}

/// Discrete contacts at one set of positions (to show what CCD adds).
pub fn gpu_discrete(mesh: &Mesh, h: f32) -> Contacts {
    let g = gpu();
    let mut det = Detector::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        mesh,
        Config::new(h),
    )
    .unwrap();
    pollster::block_on(det.detect(&g.device, &g.queue)).unwrap()
}

/// The CPU mirror's frame over the same step.
pub fn cpu_ccd(start: &Mesh, end: &[[f32; 3]], h: f32) -> Contacts {
    let topo = Topology::new(start.num_vertices(), &start.triangles).unwrap();
    let mut cpu = CpuPipeline::new(&topo, &start.positions, true);
    cpu.frame_ccd(&topo, &start.positions, end, h)
        .unwrap()
        .into_contacts()
}

pub fn f64s(p: &[[f32; 3]]) -> Vec<DVec3> {
    p.iter()
        .map(|q| DVec3::new(q[0] as f64, q[1] as f64, q[2] as f64))
        .collect()
}

pub use selvedge::cpu::brute_force::ccd::Reference;

/// The reference over every feature pair of the mesh (small meshes only).
pub fn reference(start: &Mesh, end: &[[f32; 3]], h: f32) -> Reference {
    let topo = Topology::new(start.num_vertices(), &start.triangles).unwrap();
    all_pairs(
        &f64s(&start.positions),
        &f64s(end),
        &start.triangles,
        &topo.edges,
        h as f64,
    )
}

/// What the check measured: certain hits, reported records the reference calls misses.
#[derive(Debug, Default)]
pub struct Tally {
    pub hits: usize,
    pub false_vf: usize,
    pub false_ee: usize,
    /// The largest (reference's earliest impact - reported t) over the hits.
    pub max_early: f64,
}

/// One list against the reference's: (certain hits, each reported at a consistent t; reported
/// records the reference calls misses; the largest earliness).
pub fn check_list<K: Ord + Copy + std::hash::Hash + std::fmt::Debug>(
    what: &str,
    got: &[(K, f32)],
    want: &[(K, Toi)],
    early: f64,
) -> (usize, usize, f64) {
    let find = |k: &K| got.binary_search_by(|g| g.0.cmp(k)).ok().map(|i| got[i].1);
    let mut hits = 0;
    let mut max_early = 0.0f64;
    for (k, toi) in want {
        if let Toi::Hit { lo, t } = *toi {
            hits += 1;
            let got_t = find(k).unwrap_or_else(|| panic!("{what} {k:?} missed (reference t {t})"));
            let got_t = got_t as f64;
            max_early = max_early.max(lo - got_t);
            assert!(
                got_t <= t + T_LATE && got_t >= lo - early,
                "{what} {k:?}: t {got_t}, reference [{lo}, {t}]"
            );
        }
    }
    let known: std::collections::HashSet<K> = want.iter().map(|w| w.0).collect();
    let false_pos = got.iter().filter(|g| !known.contains(&g.0)).count();
    (hits, false_pos, max_early)
}

/// Asserts that `got` holds every certain hit of `want`, at a consistent t.
pub fn check_no_miss(name: &str, got: &Contacts, want: &Reference) -> Tally {
    check_no_miss_within(name, got, want, T_EARLY)
}

/// [`check_no_miss`], a reported t allowed `early` before the reference's.
pub fn check_no_miss_within(name: &str, got: &Contacts, want: &Reference, early: f64) -> Tally {
    let vf: Vec<_> = got
        .vertex_face_ccd
        .iter()
        .map(|c| ((c.vertex, c.face), c.t))
        .collect();
    let ee: Vec<_> = got
        .edge_edge_ccd
        .iter()
        .map(|c| ([c.a[0], c.a[1], c.b[0], c.b[1]], c.t))
        .collect();
    let (h1, false_vf, e1) = check_list(&format!("{name}: vertex-face"), &vf, &want.0, early);
    let (h2, false_ee, e2) = check_list(&format!("{name}: edge-edge"), &ee, &want.1, early);
    Tally {
        hits: h1 + h2,
        false_vf,
        false_ee,
        max_early: e1.max(e2),
    }
}

/// `p` moved by `d`.
pub fn shift(p: &[[f32; 3]], d: [f32; 3]) -> Vec<[f32; 3]> {
    p.iter()
        .map(|q| [q[0] + d[0], q[1] + d[1], q[2] + d[2]])
        .collect()
}

/// An n x n grid of quads (two triangles each) of side `size` in the plane z = 0 from `origin`.
pub fn sheet(n: u32, size: f32, origin: [f32; 3], first: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let cell = size / n as f32;
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            p.push([
                origin[0] + i as f32 * cell,
                origin[1] + j as f32 * cell,
                origin[2],
            ]);
        }
    }
    let id = |i: u32, j: u32| first + j * (n + 1) + i;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (p, t)
}

/// A seeded soup of small triangles in the unit cube, each vertex moving up to `reach`.
pub fn random_soup(seed: u64, triangles: u32, reach: f32) -> (Mesh, Vec<[f32; 3]>) {
    let mut s = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut rnd = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut p = Vec::new();
    let mut end = Vec::new();
    for _ in 0..triangles {
        let c = [rnd(), rnd(), rnd()];
        for _ in 0..3 {
            let q = [0, 1, 2].map(|i| c[i] + 0.3 * (rnd() - 0.5));
            end.push([0, 1, 2].map(|i| q[i] + reach * 2.0 * (rnd() - 0.5)));
            p.push(q);
        }
    }
    let t = (0..triangles)
        .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    (Mesh::new(p, t), end)
}
