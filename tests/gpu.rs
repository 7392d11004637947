//! GPU tests on lavapipe: each stage against its CPU mirror (exact), tree validators on GPU
//! output, end to end against the f64 brute force, R-triangle properties, overflow, the engine
//! vertex-buffer path, and small snapshots.

mod common;

use common::*;
use selvedge::cpu::{self, brute_force};
use selvedge::low_level::sizes::Capacities;
use selvedge::low_level::types::{Node, NONE};
use selvedge::{validate, Config, Error, Mesh, OverflowPolicy, PassMode, Schedule, Topology};
use selvedge_scenes as scene;

fn build(mesh: &Mesh, h: f32) -> selvedge::Detector {
    let g = gpu();
    let mut det = detector(mesh, Config::new(h));
    let mut encoder = g.device.create_command_encoder(&Default::default());
    det.record_build(&mut encoder, PassMode::Fused, None);
    det.record_frame(&mut encoder, None);
    g.queue.submit([encoder.finish()]);
    det
}

fn meshes() -> Vec<(String, Mesh)> {
    let mut out = vec![];
    for k in [2usize, 3, 7, 8, 9, 100, 255, 256, 257, 1000] {
        out.push((
            format!("random {k}"),
            scene::random_triangles(k, 0.2, k as u64),
        ));
    }
    out.push(("folded 3000".into(), scene::folded_cloth(3000, 1)));
    out.push(("crumpled 2000".into(), scene::crumpled_cloth(2000, 2)));
    out
}

#[test]
fn sort_matches_cpu_at_every_level() {
    let g = gpu();
    for (name, mesh) in meshes() {
        let det = detector(&mesh, Config::new(0.01));
        let tree = cpu::build(&mesh.positions, &mesh.triangles, det.plan());
        for level in 0..det.plan().shape.levels {
            let mut encoder = g.device.create_command_encoder(&Default::default());
            det.record_build_until(&mut encoder, PassMode::Fused, None, Some(level));
            g.queue.submit([encoder.finish()]);
            let n = det.plan().shape.virtual_len as usize;
            let keys: Vec<[u32; 2]> = read(&det.buffers().keys[(level % 2) as usize], n);
            assert_eq!(
                keys, tree.sorted_levels[level as usize],
                "{name}: level {level}"
            );
        }
    }
}

#[test]
fn tree_matches_cpu_and_validates() {
    for (name, mesh) in meshes() {
        let det = build(&mesh, 0.01);
        let shape = det.plan().shape;
        let b = det.buffers();
        let tree = cpu::build(&mesh.positions, &mesh.triangles, det.plan());
        let node_range: Vec<[u32; 2]> = read(&b.node_range, shape.nodes as usize);
        let leaf_tri: Vec<u32> = read(&b.leaf_tri, shape.triangles as usize);
        let node_axis: Vec<u32> = read(&b.node_axis, shape.internal_nodes() as usize);
        let node_bounds: Vec<u32> = read(&b.node_bounds, 6 * shape.internal_nodes() as usize);
        assert_eq!(node_bounds, tree.node_bounds, "{name}: centroid bounds");
        assert_eq!(node_axis, tree.node_axis, "{name}: axes");
        assert_eq!(node_range, tree.node_range, "{name}: ranges");
        assert_eq!(leaf_tri, tree.leaf_tri, "{name}: leaves");
        validate::tree_topology(&shape, &node_range, &leaf_tri)
            .unwrap_or_else(|e| panic!("{name}: {e}"));

        let nodes: Vec<Node> = read(&b.nodes, shape.nodes as usize);
        let (cpu_nodes, _) = cpu::refit(&mesh.positions, &mesh.triangles, &tree, det.plan(), 0.01);
        assert_eq!(nodes, cpu_nodes, "{name}: refit boxes");
        validate::tree_boxes(&nodes, &mesh.positions, &mesh.triangles)
            .unwrap_or_else(|e| panic!("{name}: {e}"));

        let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
        let owned: Vec<u32> = read(&b.owned, shape.triangles as usize);
        let cpu_owned = cpu::r_triangle::owned(
            topo.num_vertices,
            topo.edges.len(),
            &topo.triangles,
            &topo.tri_edges,
            true,
        );
        assert_eq!(owned, cpu_owned, "{name}: ownership");
    }
}

#[test]
fn refit_matches_cpu_over_three_chunks() {
    // Past 2^18 slots the refit climbs in three chunks (levels 18..10, 9..1, 0), so the
    // middle chunk starts from nodes another dispatch wrote; smaller meshes never reach that.
    let mesh = scene::random_triangles(140_000, 0.2, 7);
    let det = build(&mesh, 0.01);
    assert_eq!(det.plan().refit.len(), 3);
    let shape = det.plan().shape;
    let tree = cpu::build(&mesh.positions, &mesh.triangles, det.plan());
    let nodes: Vec<Node> = read(&det.buffers().nodes, shape.nodes as usize);
    let (cpu_nodes, finite) = cpu::refit(&mesh.positions, &mesh.triangles, &tree, det.plan(), 0.01);
    assert!(finite);
    assert!(nodes == cpu_nodes, "refit boxes differ from the CPU mirror");
    validate::tree_boxes(&nodes, &mesh.positions, &mesh.triangles).unwrap();
}

#[test]
fn schedules_build_the_same_tree_and_contacts() {
    // Fewest dispatches (subtree + nine refit levels each) against one dispatch per level and
    // stage: same nodes, bit for bit, and the same contacts.
    for (name, mesh) in [
        ("random 257", scene::random_triangles(257, 0.2, 257)),
        ("folded 3000", scene::folded_cloth(3000, 1)),
        ("crumpled 2000", scene::crumpled_cloth(2000, 2)),
    ] {
        let h = scene::median_edge_length(&mesh) * 0.5;
        let per_level = Config {
            schedule: Schedule::PER_LEVEL,
            ..Config::new(h)
        };
        let a = build(&mesh, h);
        let g = gpu();
        let mut b = detector(&mesh, per_level);
        let mut encoder = g.device.create_command_encoder(&Default::default());
        b.record_build(&mut encoder, PassMode::Fused, None);
        b.record_frame(&mut encoder, None);
        g.queue.submit([encoder.finish()]);
        assert!(a.plan().build_dispatches() < b.plan().build_dispatches());
        assert!(a.plan().frame_dispatches() < b.plan().frame_dispatches());
        let n = a.plan().shape.nodes as usize;
        let na: Vec<Node> = read(&a.buffers().nodes, n);
        let nb: Vec<Node> = read(&b.buffers().nodes, n);
        assert!(na == nb, "{name}: nodes differ between schedules");
        let (_, ca) = gpu_contacts(&mesh, Config::new(h));
        let (_, cb) = gpu_contacts(&mesh, per_level);
        assert_eq!(ca, cb, "{name}: contacts");
    }
}

#[test]
fn rebuild_policy_for_callers_who_record_frames() {
    let mesh = scene::folded_cloth(2000, 1);
    let mut det = build(&mesh, 0.01);
    let g = gpu();
    let c = pollster::block_on(det.counts(&g.device)).unwrap();
    assert!(c.visits > 0);
    assert!(
        !det.observe_visits(c.visits),
        "the first frame sets the baseline"
    );
    assert!(!det.observe_visits(2 * c.visits));
    assert!(
        det.observe_visits(2 * c.visits + 2),
        "past twice the baseline"
    );
    assert_eq!(det.rebuilds_requested(), 1);
    // A new build resets the baseline.
    let mut encoder = g.device.create_command_encoder(&Default::default());
    det.record_build(&mut encoder, PassMode::Fused, None);
    g.queue.submit([encoder.finish()]);
    assert!(!det.observe_visits(10 * c.visits));
}

#[test]
fn traversal_and_narrow_phase_match_cpu() {
    for (name, mesh) in meshes() {
        let h = scene::median_edge_length(&mesh) * 0.5;
        let (_, g) = gpu_contacts(&mesh, Config::new(h));
        let (_, c) = cpu_contacts(&mesh, h, true);
        assert_eq!(g.triangle_pairs, c.triangle_pairs, "{name}");
        assert_eq!(g.vf_keys(), c.vf_keys(), "{name}");
        assert_eq!(g.ee_keys(), c.ee_keys(), "{name}");
    }
}

/// Both traversals (two children, or four grandchildren, per iteration) give the CPU mirror's
/// pairs and its node-test count, and the four-node walk tests fewer nodes on cloth.
#[test]
fn both_traversals_match_the_cpu_mirror() {
    let g = gpu();
    for (name, mesh) in meshes() {
        let h = scene::median_edge_length(&mesh) * 0.5;
        let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
        let mut visits = vec![];
        for wide in [false, true] {
            let schedule = Schedule {
                traverse_wide_max_triangles: Some(if wide { u32::MAX } else { 0 }),
                ..Schedule::default()
            };
            let mut det = detector(
                &mesh,
                Config {
                    schedule,
                    ..Config::new(h)
                },
            );
            assert_eq!(det.plan().traverse_wide, wide);
            let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
            let counts = pollster::block_on(det.counts(&g.device)).unwrap();
            let mut cpu = cpu::CpuPipeline::new(&topo, &mesh.positions, true);
            cpu.plan.traverse_wide = wide;
            let raw = cpu.frame(&topo, &mesh.positions, h).unwrap();
            let want = raw.into_contacts();
            assert_eq!(
                found.triangle_pairs, want.triangle_pairs,
                "{name} wide {wide}"
            );
            assert_eq!(found.vf_keys(), want.vf_keys(), "{name} wide {wide}");
            assert_eq!(counts.visits as u64, cpu.visits, "{name} wide {wide}");
            visits.push(cpu.visits);
        }
        if name.starts_with("folded") || name.starts_with("crumpled") {
            assert!(visits[1] < visits[0], "{name}: {visits:?}");
        }
        // By adapter: lavapipe (a CPU adapter) walks two nodes per iteration.
        let det = detector(&mesh, Config::new(h));
        let cpu_adapter = g.info.device_type == wgpu::DeviceType::Cpu;
        assert_eq!(det.plan().traverse_wide, !cpu_adapter, "{name}");
    }
}

/// The CPU mirror's node tests per leaf of both walks on the folded 36k cloth, Newton's 260k
/// sheets and the folded 1M cloth (`traverse.wgsl`'s 9-22 % fewer for the wide walk): the same
/// pairs, fewer tests. CPU only:
/// `cargo test --release --test gpu walk_counts_at_scale -- --ignored --nocapture`.
#[test]
#[ignore]
fn walk_counts_at_scale() {
    let folded = |k| {
        let m = scene::folded_cloth(k, 1);
        let h = scene::median_edge_length(&m) * 0.5;
        (m, h)
    };
    for (name, (mesh, h)) in [
        ("folded 36k", folded(36_000)),
        (
            "Newton's sheets",
            (scene::two_sheets(256, 0.01, 0.006), 0.012),
        ),
        ("folded 1M", folded(1_000_000)),
    ] {
        let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
        let mut cpu = cpu::CpuPipeline::new(&topo, &mesh.positions, true);
        let mut got = vec![];
        for wide in [false, true] {
            cpu.plan.traverse_wide = wide;
            let raw = cpu.frame(&topo, &mesh.positions, h).unwrap();
            got.push((raw.pairs.len(), cpu.visits));
        }
        let per_leaf = |v: u64| v as f64 / topo.triangles.len() as f64;
        println!(
            "{name}: {} pairs; node tests per leaf {:.1} (two-node walk), {:.1} (four-node walk)",
            got[0].0,
            per_leaf(got[0].1),
            per_leaf(got[1].1)
        );
        assert_eq!(got[0].0, got[1].0, "{name}");
        assert!(got[1].1 < got[0].1, "{name}");
    }
}

/// The densest output a pair list can give: a soup whose every pair is in contact in all 15
/// tests (h past the unit cube's diagonal; isolated triangles own all their features), 6 VF and
/// 9 EE per pair, 384 VF and 576 EE per 64-pair workgroup (what a narrow phase that stages or
/// aggregates its records per workgroup must survive): the CPU path's, each contact once.
#[test]
fn narrow_phase_with_every_test_a_hit_matches_cpu() {
    let mesh = scene::random_triangles(300, 0.2, 11);
    let h = 2.0;
    let (raw, g) = gpu_contacts(&mesh, Config::new(h));
    let (_, c) = cpu_contacts(&mesh, h, true);
    let pairs = 300 * 299 / 2;
    assert_eq!(raw.pairs.len(), pairs);
    assert_eq!(g.vertex_face.len(), 6 * pairs);
    assert_eq!(g.edge_edge.len(), 9 * pairs);
    assert_eq!(g.vf_keys(), c.vf_keys());
    assert_eq!(g.ee_keys(), c.ee_keys());
}

#[test]
fn end_to_end_sizes_and_thicknesses() {
    check_against_oracle("empty", &Mesh::default(), 0.1);
    check_against_oracle("one", &scene::random_triangles(1, 0.2, 1), 0.1);
    for (name, mesh) in meshes() {
        let e = scene::median_edge_length(&mesh);
        for h in [0.0, 0.1 * e, 0.5 * e, e] {
            check_against_oracle(&name, &mesh, h);
        }
    }
}

#[test]
fn end_to_end_cloth_sizes() {
    for k in [511usize, 512, 513, 4096, 4500] {
        let mesh = scene::folded_cloth(k, k as u64);
        let e = scene::median_edge_length(&mesh);
        check_against_oracle(&format!("folded {k}"), &mesh, 0.5 * e);
    }
    let mesh = scene::crumpled_cloth(4000, 3);
    check_against_oracle(
        "crumpled 4000",
        &mesh,
        0.3 * scene::median_edge_length(&mesh),
    );
}

#[test]
fn ownership_tests_each_feature_pair_once() {
    for (name, mesh) in [
        ("folded", scene::folded_cloth(2000, 4)),
        ("crumpled", scene::crumpled_cloth(1500, 5)),
    ] {
        let h = scene::median_edge_length(&mesh) * 0.5;
        let (owned_raw, owned) = gpu_contacts(&mesh, Config::new(h));
        let (all_raw, all) = gpu_contacts(
            &mesh,
            Config {
                ownership: false,
                ..Config::new(h)
            },
        );
        let all = dedup(all);
        validate::contacts_unique(&owned_raw).unwrap();
        assert!(
            all_raw.duplicates() > 0,
            "{name}: without ownership features repeat"
        );
        assert!(
            owned.same_sets(&all),
            "{name}: ownership changed the contact set"
        );
        assert!(
            !owned.vertex_face.is_empty() && !owned.edge_edge.is_empty(),
            "{name}: scene has contacts"
        );
    }
}

#[test]
fn overflow_reports_exact_count_or_regrows() {
    let g = gpu();
    let mesh = scene::crumpled_cloth(1500, 9);
    let h = scene::median_edge_length(&mesh);
    let small = Capacities {
        pairs: 64,
        vertex_face: 16,
        edge_edge: 16,
        ..Default::default()
    };
    let (_, want) = gpu_contacts(&mesh, Config::new(h));
    let mut det = detector(
        &mesh,
        Config {
            capacities: Some(small),
            overflow: OverflowPolicy::Error,
            ..Config::new(h)
        },
    );
    match pollster::block_on(det.detect(&g.device, &g.queue)) {
        Err(Error::Overflow {
            needed, capacity, ..
        }) => {
            assert_eq!(capacity, 64);
            assert_eq!(needed, want.triangle_pairs.len() as u64);
        }
        other => panic!("expected overflow, got {other:?}"),
    }
    let mut det = detector(
        &mesh,
        Config {
            capacities: Some(small),
            ..Config::new(h)
        },
    );
    let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(got.same_sets(&want));
    assert!(det.capacities().pairs >= want.triangle_pairs.len() as u32);
}

#[test]
fn engine_vertex_buffer_with_stride() {
    use wgpu::util::DeviceExt;
    let g = gpu();
    let mesh = scene::folded_cloth(1000, 6);
    let h = scene::median_edge_length(&mesh) * 0.5;
    // An interleaved vertex: 2 floats of something else, the position, 3 floats of normal.
    let words: Vec<f32> = mesh
        .positions
        .iter()
        .flat_map(|p| [9.0, 9.0, p[0], p[1], p[2], 0.0, 0.0, 1.0])
        .collect();
    let buffer = g
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("engine vertices"),
            contents: bytemuck::cast_slice(&words),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
        });
    let mut det = selvedge::Detector::with_vertex_buffer(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        selvedge::VertexBuffer {
            buffer: &buffer,
            offset_bytes: 8,
            stride_bytes: 32,
            num_vertices: mesh.num_vertices(),
        },
        &mesh.triangles,
        Config {
            read_pairs: true,
            ..Config::new(h)
        },
    )
    .unwrap();
    let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let (_, want) = gpu_contacts(&mesh, Config::new(h));
    assert!(got.same_sets(&want));
}

#[test]
fn bad_input_is_a_typed_error() {
    let g = gpu();
    let ok = scene::folded_cloth(200, 1);
    let new = |m: &Mesh, c: Config| {
        selvedge::Detector::new(&g.device, &g.queue, g.pipelines.clone(), m, c)
    };
    let mut bad = ok.clone();
    bad.triangles[5][1] = 10_000;
    assert!(matches!(
        new(&bad, Config::new(0.1)),
        Err(Error::IndexOutOfRange { triangle: 5, .. })
    ));
    let mut bad = ok.clone();
    bad.positions[3][2] = f32::NAN;
    assert!(matches!(
        new(&bad, Config::new(0.1)),
        Err(Error::NonFinitePosition { vertex: 3, .. })
    ));
    for h in [-1.0, f32::NAN, f32::INFINITY] {
        assert!(matches!(
            new(&ok, Config::new(h)),
            Err(Error::BadThickness(_))
        ));
    }
}

/// The CPU path checks its inputs as the GPU path does: a negative h shrank its boxes while h²
/// stayed positive (a silent subset), and a NaN came back only as a flag.
#[test]
fn the_cpu_path_refuses_bad_input() {
    let mesh = scene::folded_cloth(200, 1);
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let mut cpu = cpu::CpuPipeline::new(&topo, &mesh.positions, true);
    for h in [-0.01, f32::NAN, f32::INFINITY] {
        assert!(matches!(
            cpu.frame(&topo, &mesh.positions, h),
            Err(Error::BadThickness(_))
        ));
    }
    let mut nan = mesh.positions.clone();
    nan[7][0] = f32::NAN;
    assert!(matches!(
        cpu.frame(&topo, &nan, 0.01),
        Err(Error::NonFinitePosition { vertex: 7, .. })
    ));
    assert!(matches!(
        cpu.frame_ccd(&topo, &mesh.positions, &nan, 0.01),
        Err(Error::NonFinitePosition { vertex: 7, .. })
    ));
    assert!(matches!(
        cpu.frame(&topo, &mesh.positions[1..], 0.01),
        Err(Error::PositionCount { .. })
    ));
    let ok = cpu.frame(&topo, &mesh.positions, 0.01).unwrap();
    assert!(!ok.pairs.is_empty());
}

#[test]
fn nonfinite_in_engine_buffer_is_reported() {
    use wgpu::util::DeviceExt;
    let g = gpu();
    let mut mesh = scene::folded_cloth(300, 2);
    mesh.positions[7][0] = f32::INFINITY;
    let buffer = g
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("engine vertices"),
            contents: bytemuck::cast_slice(&mesh.positions),
            usage: wgpu::BufferUsages::STORAGE,
        });
    let mut det = selvedge::Detector::with_vertex_buffer(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        selvedge::VertexBuffer {
            buffer: &buffer,
            offset_bytes: 0,
            stride_bytes: 12,
            num_vertices: mesh.num_vertices(),
        },
        &mesh.triangles,
        Config::new(0.01),
    )
    .unwrap();
    assert!(matches!(
        pollster::block_on(det.detect(&g.device, &g.queue)),
        Err(Error::NonFiniteOnGpu)
    ));
}

#[test]
fn snapshot_tree_of_8_triangles() {
    let mesh = scene::grid_sheet(2, 2, 1.0);
    assert_eq!(mesh.num_triangles(), 8);
    let det = build(&mesh, 0.0);
    let shape = det.plan().shape;
    let node_range: Vec<[u32; 2]> = read(&det.buffers().node_range, shape.nodes as usize);
    let leaf_tri: Vec<u32> = read(&det.buffers().leaf_tri, 8);
    let nodes: Vec<Node> = read(&det.buffers().nodes, shape.nodes as usize);
    let mut dump = String::new();
    for (n, (r, nd)) in node_range.iter().zip(&nodes).enumerate() {
        let tri = if nd.tri == NONE {
            "-".to_string()
        } else {
            nd.tri.to_string()
        };
        dump +=
            &format!(
            "node {n:2} ranks {:?}..{} tri {tri:>2} box [{:.2} {:.2} {:.2}]..[{:.2} {:.2} {:.2}]\n",
            r[0], r[0] + r[1], nd.lo[0], nd.lo[1], nd.lo[2], nd.hi[0], nd.hi[1], nd.hi[2]
        );
    }
    dump += &format!("leaves by heap index: {leaf_tri:?}\n");
    insta::assert_snapshot!(dump);
}

#[test]
fn snapshot_contacts_of_a_4x4_fold() {
    // A 4x4 grid folded in half along x = 2, the halves 0.3 apart.
    let mut mesh = scene::grid_sheet(4, 4, 1.0);
    for p in &mut mesh.positions {
        if p[0] > 2.0 {
            p[0] = 4.0 - p[0];
            p[2] = 0.3;
        }
    }
    let (_, c) = gpu_contacts(&mesh, Config::new(0.35));
    let (_, cc) = cpu_contacts(&mesh, 0.35, true);
    assert!(c.same_sets(&cc));
    let mut dump = format!(
        "{} pairs ({} adjacent)\n",
        c.triangle_pairs.len(),
        c.triangle_pairs.iter().filter(|p| p.adjacent).count()
    );
    for v in &c.vertex_face {
        dump += &format!("vf v{} f{} d={:.3}\n", v.vertex, v.face, v.distance);
    }
    for e in &c.edge_edge {
        dump += &format!("ee {:?} {:?} d={:.3}\n", e.a, e.b, e.distance);
    }
    insta::assert_snapshot!(dump);
}

/// A real mesh from `../shared/data/external` (always present in CI): a missing file fails the
/// test rather than skipping it, so a test over real frames can never pass on no data.
fn external(path: &str) -> Mesh {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/external")
        .join(path);
    assert!(
        p.exists(),
        "real-frame test data missing: {} not found (the external data set must be at \
         ../shared/data/external next to the repository; see its README)",
        p.display()
    );
    selvedge_scenes::mesh_io::load_mesh(&p)
        .unwrap_or_else(|e| panic!("loading {}: {e}", p.display()))
        .mesh
}

#[test]
fn real_frames_small() {
    for (path, rel_h) in [
        ("ipc-toolkit-tests-data/thick-cloth/t0.ply", 0.5),
        ("ipc-toolkit-tests-data/bunny.ply", 0.3),
        ("ipc-toolkit-tests-data/two-cubes-close.ply", 0.5),
    ] {
        let mesh = external(path);
        let h = scene::median_edge_length(&mesh) * rel_h;
        check_against_oracle(path, &mesh, h);
    }
}

#[test]
#[ignore = "large: run with --ignored in release"]
fn real_frames_large() {
    for (path, rel_h) in [
        ("scalable-ccd-sample/cloth-funnel/frames/227.ply", 0.5),
        ("scalable-ccd-sample/rod-twist/frames/3036.ply", 0.1),
        (
            "scalable-ccd-sample/cloth-ball/frames/cloth_ball92.ply",
            0.1,
        ),
    ] {
        let mesh = external(path);
        let h = scene::median_edge_length(&mesh) * rel_h;
        check_against_oracle(path, &mesh, h);
    }
}

#[test]
fn brute_force_agrees_with_itself_on_a_tiny_case() {
    // Two parallel triangles 0.5 apart: with h = 0.6 every vertex is within h of the other face.
    let mesh = Mesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 0.5],
            [1.0, 0.0, 0.5],
            [0.0, 1.0, 0.5],
        ],
        vec![[0, 1, 2], [3, 4, 5]],
    );
    let topo = Topology::new(6, &mesh.triangles).unwrap();
    let o = brute_force::contacts(&mesh, &topo, 0.6, 0.0);
    assert_eq!(o.pairs.len(), 1);
    assert_eq!(o.vertex_face.len(), 6);
    assert_eq!(o.edge_edge.len(), 9);
    check_against_oracle("two parallel", &mesh, 0.6);
}
