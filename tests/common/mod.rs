//! Shared GPU test harness: one device for the whole test binary, on an explicitly chosen
//! adapter (lavapipe unless SELVEDGE_TEST_ADAPTER names another), logged once. wgpu's default
//! uncaptured-error handler panics, so any validation error fails the test that caused it.

#![allow(dead_code)]

use std::sync::{Arc, OnceLock};

pub mod ccd;

use selvedge::cpu::brute_force;
use selvedge::{Config, Contacts, Detector, Mesh, Pipelines, RawContacts, Topology};

pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub pipelines: Arc<Pipelines>,
    pub info: wgpu::AdapterInfo,
}

/// The tests' adapter: lavapipe, or the one `SELVEDGE_TEST_ADAPTER` names.
pub fn adapter() -> wgpu::Adapter {
    let filter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    pollster::block_on(selvedge::gpu::select_adapter(Some(&filter)))
        .unwrap_or_else(|e| panic!("{e}"))
}

pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        let adapter = adapter();
        let info = adapter.get_info();
        eprintln!("selvedge tests on {}", selvedge::gpu::describe(&info));
        let (device, queue) = pollster::block_on(selvedge::gpu::request_device(
            &adapter,
            selvedge::gpu::LimitsChoice::LargeBuffers,
        ))
        .unwrap();
        let pipelines = Arc::new(pollster::block_on(Pipelines::new(&device)).unwrap());
        Gpu {
            device,
            queue,
            pipelines,
            info,
        }
    })
}

/// `n` triangles round one shared vertex 0, a ring of radius 1e-3 slightly waved in z: at
/// h = 0.01 (far past its size) every edge pair is in contact, over 100,000 edge–edge records
/// at n = 400 under one vertex, past `canonical_order`'s 8,192 per bucket.
pub fn fan(n: u32) -> Mesh {
    let mut positions = vec![[0.0f32, 0.0, 0.0]];
    for i in 0..n {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        positions.push([1e-3 * a.cos(), 1e-3 * a.sin(), 1e-4 * (3.0 * a).sin()]);
    }
    let triangles = (0..n).map(|i| [0, 1 + i, 1 + (i + 1) % n]).collect();
    Mesh::new(positions, triangles)
}

/// One long thin triangle (vertices 0, 1, 2: its edge (0, 1), the mesh's lowest, along x) and
/// `n` separate tiny triangles strung along that edge, h/2 above it and 1.5 h apart (never
/// within h of each other): edge (0, 1) meets 3 n edges within h, every one of those
/// edge-edge records in its canonical_order segment.
pub fn needle(n: u32, h: f32) -> Mesh {
    let (step, size) = (1.5 * h, 0.1 * h);
    let len = step * n as f32;
    let mut positions = vec![[0.0f32, 0.0, 0.0], [len, 0.0, 0.0], [0.5 * len, -5.0, 0.0]];
    let mut triangles = vec![[0, 1, 2]];
    for i in 0..n {
        let (x, z) = (step * (i as f32 + 0.5), 0.5 * h);
        let at = positions.len() as u32;
        positions.extend([[x, 0.0, z], [x + size, 0.0, z], [x, size, z]]);
        triangles.push([at, at + 1, at + 2]);
    }
    Mesh::new(positions, triangles)
}

/// An m × m grid of separate small triangles (each 0.3 of a cell, `3 m²` vertices) in the
/// unit square at height z: many features under one large face, past what one owner's records
/// may hold in `cloth_object_order` (m = 56).
pub fn triangle_grid(m: u32, z: f32) -> Mesh {
    let cell = 1.0 / m as f32;
    let mut soup = Mesh::new(Vec::new(), Vec::new());
    for i in 0..m * m {
        let (x, y) = ((i % m) as f32 * cell, (i / m) as f32 * cell);
        let at = soup.positions.len() as u32;
        soup.positions
            .extend([[x, y, z], [x + 0.3 * cell, y, z], [x, y + 0.3 * cell, z]]);
        soup.triangles.push([at, at + 1, at + 2]);
    }
    soup
}

/// A detector that also reads the triangle pairs back (the tests compare them); the
/// contacts-only default path has tests of its own in tests/gpu.rs.
pub fn detector(mesh: &Mesh, config: Config) -> Detector {
    let g = gpu();
    let config = Config {
        read_pairs: true,
        ..config
    };
    Detector::new(&g.device, &g.queue, g.pipelines.clone(), mesh, config).unwrap()
}

/// GPU contacts: raw (as the narrow phase wrote them) and as `detect` returns them, ordered on
/// the GPU. Checks that order: strictly ascending (so no duplicates), and the same records the
/// host gets by sorting the raw ones.
pub fn gpu_contacts(mesh: &Mesh, config: Config) -> (RawContacts, Contacts) {
    let g = gpu();
    let mut det = detector(mesh, config);
    let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let raw = pollster::block_on(det.read_raw(&g.device, &g.queue)).unwrap();
    let sorted = raw.clone().into_contacts();
    if config.ownership {
        assert!(found.is_canonical(), "GPU order is not canonical");
        assert!(sorted == found, "canonical_order changed the records");
    } else {
        // Without ownership a contact is found once per pair that holds it: ties in the key.
        assert_eq!(
            sorted.pair_keys(),
            found.pair_keys(),
            "canonical_order: pairs"
        );
        assert_eq!(
            sorted.vf_keys(),
            found.vf_keys(),
            "canonical_order: vertex-face"
        );
        assert_eq!(
            sorted.ee_keys(),
            found.ee_keys(),
            "canonical_order: edge-edge"
        );
    }
    (raw, found)
}

/// Each contact once (ownership off finds a contact once per pair that holds it).
pub fn dedup(mut c: Contacts) -> Contacts {
    c.vertex_face.dedup_by_key(|c| (c.vertex, c.face));
    c.edge_edge.dedup_by_key(|c| (c.a, c.b));
    c
}

pub fn cpu_contacts(mesh: &Mesh, h: f32, ownership: bool) -> (RawContacts, Contacts) {
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let mut cpu = selvedge::cpu::CpuPipeline::new(&topo, &mesh.positions, ownership);
    let raw = cpu.frame(&topo, &mesh.positions, h).unwrap();
    (raw.clone(), raw.into_contacts())
}

/// Copies a GPU buffer out as `T`s.
pub fn read<T: bytemuck::Pod>(buffer: &wgpu::Buffer, count: usize) -> Vec<T> {
    let g = gpu();
    let size = (count * std::mem::size_of::<T>()) as u64;
    let bytes = pollster::block_on(selvedge::gpu::copy_and_read(
        &g.device, &g.queue, buffer, size,
    ))
    .unwrap();
    bytemuck::pod_collect_to_vec(&bytes)
}

/// GPU == CPU mirror (exact index sets outside the band) == f64 brute force (outside the band),
/// and the band holds at most 1% of the contacts.
pub fn check_against_oracle(name: &str, mesh: &Mesh, h: f32) {
    check_against_oracle_with(name, mesh, h, true)
}

/// As [`check_against_oracle`]; `band_share` off for degenerate inputs built to touch exactly
/// (quantized coordinates at h = 0 put most contacts at d = h exactly).
pub fn check_against_oracle_with(name: &str, mesh: &Mesh, h: f32, band_share: bool) {
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let band = selvedge::validate::band(&[mesh], h);
    let oracle = brute_force::contacts(mesh, &topo, h as f64, band);
    let (graw, g) = gpu_contacts(mesh, Config::new(h));
    let (_, c) = cpu_contacts(mesh, h, true);
    selvedge::validate::contacts_unique(&graw).unwrap_or_else(|e| panic!("{name} h={h}: GPU {e}"));
    for (who, found) in [("gpu", &g), ("cpu", &c)] {
        let cmp = selvedge::validate::compare_with_oracle(found, &oracle, band);
        assert!(
            cmp.is_exact(),
            "{name} h={h} {who}: {} missing, {} extra (first: {:?} {:?})",
            cmp.missing.len(),
            cmp.extra.len(),
            cmp.missing.first(),
            cmp.extra.first()
        );
        // The band is a few ulps wide: it must hold a small share of the contacts.
        if band_share {
            assert!(
                cmp.borderline <= 2 + cmp.sure / 100,
                "{name} h={h}: {} borderline of {}",
                cmp.borderline,
                cmp.sure
            );
        }
    }
    eprintln!(
        "{name}: {} triangles, h = {h}: {} pairs, {} VF, {} EE; exact vs brute force (band {band:.1e})",
        mesh.num_triangles(),
        g.triangle_pairs.len(),
        g.vertex_face.len(),
        g.edge_edge.len()
    );
    // Pairs use identical f32 operations on both paths: exactly equal.
    assert_eq!(
        g.triangle_pairs, c.triangle_pairs,
        "{name} h={h}: GPU and CPU pairs differ"
    );
}
