//! The pipeline in a real browser: headless Chromium's WebGPU (SwiftShader on a machine without
//! a GPU) against the CPU path compiled to the same wasm module.
//!
//! ```sh
//! CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
//! CHROMEDRIVER=/usr/bin/chromedriver WASM_BINDGEN_TEST_TIMEOUT=300 \
//!   cargo test -p selvedge-web --target wasm32-unknown-unknown
//! ```
//! (`webdriver.json` beside Cargo.toml passes Chromium its WebGPU flags.)
#![cfg(target_arch = "wasm32")]

use std::cell::RefCell;
use std::rc::Rc;

use selvedge::cpu::CpuPipeline;
use selvedge::{Capacities, Config, Contacts, Detector, Error, Mesh, OverflowPolicy, Topology};
use selvedge_web::{open_gpu, run_scene, Gpu, Report, Scene};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

thread_local! {
    static GPU: RefCell<Option<Rc<Gpu>>> = const { RefCell::new(None) };
}

/// One device (and one compile of every stage, seconds on SwiftShader) for all tests; the
/// runner runs them one after another.
async fn gpu() -> Rc<Gpu> {
    if let Some(g) = GPU.with(|g| g.borrow().clone()) {
        return g;
    }
    let g = Rc::new(open_gpu().await.expect("WebGPU device"));
    GPU.with(|cell| *cell.borrow_mut() = Some(g.clone()));
    g
}

fn cpu_contacts(mesh: &Mesh, h: f32) -> Contacts {
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).expect("topology");
    let mut cpu = CpuPipeline::new(&topo, &mesh.positions, true);
    cpu.frame(&topo, &mesh.positions, h)
        .expect("the CPU path")
        .into_contacts()
}

/// Differences between two contact sets, for a readable failure.
fn diff(gpu: &Contacts, cpu: &Contacts) -> String {
    format!(
        "GPU pairs {} / vf {} / ee {}, CPU pairs {} / vf {} / ee {} (fingerprints {} / {})",
        gpu.triangle_pairs.len(),
        gpu.vertex_face.len(),
        gpu.edge_edge.len(),
        cpu.triangle_pairs.len(),
        cpu.vertex_face.len(),
        cpu.edge_edge.len(),
        gpu.fingerprint(),
        cpu.fingerprint()
    )
}

/// What every record must satisfy, whoever computed it.
fn check_records(mesh: &Mesh, c: &Contacts, h: f32) {
    let slack = 1e-5 * (1.0 + h);
    for p in &c.triangle_pairs {
        assert!(p.a < p.b && (p.b as usize) < mesh.num_triangles(), "{p:?}");
        let (ta, tb) = (mesh.triangles[p.a as usize], mesh.triangles[p.b as usize]);
        assert_eq!(p.adjacent, ta.iter().any(|v| tb.contains(v)), "{p:?}");
    }
    for vf in &c.vertex_face {
        let f = mesh.triangles[vf.face as usize];
        assert!(!f.contains(&vf.vertex), "{vf:?} is in its own face");
        assert!(vf.distance <= h + slack, "{vf:?} beyond h = {h}");
        let w: f32 = vf.barycentric.iter().sum();
        assert!((w - 1.0).abs() < 1e-4, "{vf:?} weights sum to {w}");
    }
    for ee in &c.edge_edge {
        assert!(ee.a < ee.b, "{ee:?}");
        assert!(
            !ee.a.iter().any(|v| ee.b.contains(v)),
            "{ee:?} shares a vertex"
        );
        assert!(ee.distance <= h + slack, "{ee:?} beyond h = {h}");
        assert!(
            (0.0..=1.0).contains(&ee.s) && (0.0..=1.0).contains(&ee.t),
            "{ee:?}"
        );
    }
}

fn assert_agrees(r: &Report) {
    assert!(r.matches(), "GPU and CPU differ: {}", diff(&r.gpu, &r.cpu));
    assert_eq!(r.gpu.fingerprint(), r.cpu.fingerprint());
    check_records(&r.mesh, &r.gpu, r.thickness);
}

#[wasm_bindgen_test]
async fn folded_cloth_gpu_matches_cpu() {
    let g = gpu().await;
    let r = run_scene(&g, Scene::Folded, 3000, 0.5, Config::new)
        .await
        .expect("run");
    assert_agrees(&r);
    // h = cell / 2 between layers 0.1..1.1 cells apart: contacts of both kinds.
    assert!(!r.gpu.vertex_face.is_empty() && !r.gpu.edge_edge.is_empty());
    // Facing layers give pairs that share no vertex.
    assert!(r.gpu.triangle_pairs.iter().any(|p| !p.adjacent));
}

#[wasm_bindgen_test]
async fn crumpled_cloth_gpu_matches_cpu() {
    let g = gpu().await;
    let r = run_scene(&g, Scene::Crumpled, 2000, 1.0, Config::new)
        .await
        .expect("run");
    assert_agrees(&r);
    // 4 to 9 layers at h = one edge: contacts outnumber triangles.
    assert!(r.gpu.vertex_face.len() + r.gpu.edge_edge.len() > r.mesh.num_triangles());
}

#[wasm_bindgen_test]
async fn zero_thickness_finds_no_contacts() {
    let g = gpu().await;
    let r = run_scene(&g, Scene::Folded, 1000, 0.0, Config::new)
        .await
        .expect("run");
    assert_agrees(&r);
    assert!(r.gpu.vertex_face.is_empty() && r.gpu.edge_edge.is_empty());
    // Neighbours' boxes still overlap at h = 0.
    assert!(r.gpu.triangle_pairs.iter().any(|p| p.adjacent));
}

#[wasm_bindgen_test]
async fn tiny_capacities_regrow_to_the_cpu_result() {
    let g = gpu().await;
    let tiny = Capacities {
        pairs: 1,
        vertex_face: 1,
        edge_edge: 1,
        ..Default::default()
    };
    let r = run_scene(&g, Scene::Folded, 2000, 0.5, |h| Config {
        capacities: Some(tiny),
        ..Config::new(h)
    })
    .await
    .expect("run");
    assert_agrees(&r);
    let c = r.capacities;
    assert!(
        c.pairs as usize >= r.gpu.triangle_pairs.len() && c.pairs > 1,
        "{c:?}"
    );
    assert!(c.vertex_face as usize >= r.gpu.vertex_face.len() && c.vertex_face > 1);
    assert!(c.edge_edge as usize >= r.gpu.edge_edge.len() && c.edge_edge > 1);
}

#[wasm_bindgen_test]
async fn overflow_error_reports_the_exact_count() {
    let g = gpu().await;
    let mesh = selvedge_scenes::folded_cloth(1000, 3);
    let h = 0.5 * selvedge_scenes::median_edge_length(&mesh);
    let cpu = cpu_contacts(&mesh, h);
    let config = Config {
        capacities: Some(Capacities {
            pairs: u32::MAX / 64,
            vertex_face: 1,
            edge_edge: u32::MAX / 64,
            ..Default::default()
        }),
        overflow: OverflowPolicy::Error,
        ..Config::new(h)
    };
    // Huge capacities would exceed WebGPU's default buffer limits: expect that error first.
    let err = Detector::new(&g.device, &g.queue, g.pipelines.clone(), &mesh, config)
        .err()
        .expect("capacities past the device limits");
    assert!(matches!(err, Error::DeviceLimit { .. }), "{err}");
    let config = Config {
        capacities: Some(Capacities {
            pairs: 1 << 16,
            vertex_face: 1,
            edge_edge: 1 << 16,
            ..Default::default()
        }),
        ..config
    };
    let mut det =
        Detector::new(&g.device, &g.queue, g.pipelines.clone(), &mesh, config).expect("detector");
    match det.detect(&g.device, &g.queue).await {
        Err(Error::Overflow {
            needed, capacity, ..
        }) => {
            assert_eq!(needed, cpu.vertex_face.len() as u64);
            assert_eq!(capacity, 1);
        }
        other => panic!("expected an overflow, got {other:?}"),
    }
}

#[wasm_bindgen_test]
async fn new_thickness_and_positions_without_rebuilding() {
    let g = gpu().await;
    let mut mesh = selvedge_scenes::folded_cloth(1500, 7);
    let edge = selvedge_scenes::median_edge_length(&mesh);
    let mut det = Detector::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        &mesh,
        // The test compares the triangle pairs too.
        Config {
            read_pairs: true,
            ..Config::new(0.25 * edge)
        },
    )
    .expect("detector");
    let first = det.detect(&g.device, &g.queue).await.expect("detect");
    let cpu = cpu_contacts(&mesh, 0.25 * edge);
    assert!(first.same_sets(&cpu), "{}", diff(&first, &cpu));

    // A larger h finds strictly more.
    det.set_thickness(&g.queue, edge).expect("thickness");
    let wider = det.detect(&g.device, &g.queue).await.expect("detect");
    let cpu = cpu_contacts(&mesh, edge);
    assert!(wider.same_sets(&cpu), "{}", diff(&wider, &cpu));
    assert!(wider.vertex_face.len() > first.vertex_face.len());

    // Squash the stack towards its middle: the refitted tree still gives the CPU's answer.
    let zs = mesh.positions.iter().map(|p| p[2]);
    let mid =
        0.5 * (zs.clone().fold(f32::INFINITY, f32::min) + zs.fold(f32::NEG_INFINITY, f32::max));
    for p in &mut mesh.positions {
        p[2] = mid + 0.8 * (p[2] - mid);
    }
    det.set_positions(&g.queue, &mesh.positions)
        .expect("positions");
    let moved = det.detect(&g.device, &g.queue).await.expect("detect");
    let cpu = cpu_contacts(&mesh, edge);
    assert!(moved.same_sets(&cpu), "{}", diff(&moved, &cpu));
    assert!(moved.vertex_face.len() > wider.vertex_face.len());
    check_records(&mesh, &moved, edge);
}

#[wasm_bindgen_test]
async fn per_stage_gpu_times() {
    let g = gpu().await;
    let r = run_scene(&g, Scene::Folded, 2000, 0.5, Config::new)
        .await
        .expect("run");
    let Some(stages) = r.stages else {
        assert!(!g.has_timestamps);
        return;
    };
    let names: Vec<(&str, &str)> = stages.iter().map(|s| (s.phase, s.stage)).collect();
    for want in [
        ("build", "centroid_aabb"),
        ("build", "r_triangle"),
        ("build", "bitonic_sort"),
        ("frame", "refit"),
        ("frame", "traverse"),
        ("frame", "narrow_phase"),
    ] {
        assert!(names.contains(&want), "{want:?} missing from {names:?}");
    }
    let frame: f64 = stages
        .iter()
        .filter(|s| s.phase == "frame")
        .map(|s| s.time.as_secs_f64())
        .sum();
    assert!(frame > 0.0, "{stages:?}");
}

#[wasm_bindgen_test]
fn scene_names() {
    assert_eq!(Scene::parse("folded"), Ok(Scene::Folded));
    assert_eq!(Scene::parse("crumpled"), Ok(Scene::Crumpled));
    assert!(Scene::parse("quilt").is_err());
}
