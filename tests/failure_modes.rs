//! The failure catalogue: every known way a method can fail, each with a stated, checked
//! outcome, on lavapipe (GPU) and the CPU path. Figures these tests print are quoted in the
//! README's "Limits and failure modes".

mod common;

use common::*;
use selvedge::cpu::{self, brute_force};
use selvedge::low_level::sizes::Capacities;
use selvedge::{validate, Config, Error, Mesh, OverflowPolicy, PassMode, Topology};
use selvedge_scenes as scene;

/// Two triangles with their own vertices, touching along an edge in the plane z = 0.
fn touching_pair() -> Mesh {
    Mesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ],
        vec![[0, 1, 2], [3, 5, 4]],
    )
}

#[test]
fn flat_cloth_h0_coplanar_touching_triangles_pair() {
    let mesh = touching_pair();
    for (who, c) in [
        ("gpu", gpu_contacts(&mesh, Config::new(0.0)).1),
        ("cpu", cpu_contacts(&mesh, 0.0, true).1),
    ] {
        assert_eq!(
            c.pair_keys(),
            vec![(0, 1)],
            "{who}: zero-thick boxes touching must pair"
        );
        // Vertices 3 and 4 sit exactly on triangle 0 (at its corners), 1 and 2 on triangle 1.
        assert_eq!(c.vf_keys(), vec![(1, 1), (2, 1), (3, 0), (4, 0)], "{who}");
        assert!(c.vertex_face.iter().all(|v| v.distance == 0.0));
    }
    // A whole flat sheet at h = 0: exactly the vertex-sharing pairs, same as brute force.
    let sheet = scene::grid_sheet(24, 24, 0.1);
    check_against_oracle("flat sheet", &sheet, 0.0);
    let (_, c) = gpu_contacts(&sheet, Config::new(0.0));
    let touching = c.triangle_pairs.iter().filter(|p| !p.adjacent).count();
    eprintln!("flat sheet, h = 0: {} pairs, {touching} of them between triangles sharing no vertex (boxes touching)", c.triangle_pairs.len());
    assert!(touching > 0 && c.triangle_pairs.len() > touching);
}

#[test]
fn coincident_geometry_no_hang_deterministic_exact() {
    // Every vertex at one point: all boxes identical, every sort key tied.
    let n = 300;
    let one_point = Mesh::new(
        vec![[0.5, 0.5, 0.5]; 3 * n],
        (0..n as u32)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect(),
    );
    // The same triangle listed twice, and zero-area (collinear) triangles.
    let mut dup = scene::folded_cloth(500, 3);
    let extra: Vec<_> = dup.triangles[..50].to_vec();
    dup.triangles.extend(extra);
    let mut degenerate = scene::folded_cloth(500, 4);
    for t in degenerate.triangles.iter().take(100) {
        let (a, b) = (
            degenerate.positions[t[0] as usize],
            degenerate.positions[t[1] as usize],
        );
        degenerate.positions[t[2] as usize] = std::array::from_fn(|i| 0.5 * (a[i] + b[i]));
    }
    for (name, mesh) in [
        ("one point", one_point),
        ("duplicated triangles", dup),
        ("zero-area", degenerate),
    ] {
        let h = 0.01;
        check_against_oracle(name, &mesh, h);
        // Same tree twice and equal to the CPU mirror.
        let a = tree_of(&mesh);
        let b = tree_of(&mesh);
        assert_eq!(a, b, "{name}: tree differs between runs");
        let det = detector(&mesh, Config::new(h));
        let t = cpu::build(&mesh.positions, &mesh.triangles, det.plan());
        assert_eq!(
            a,
            (t.node_range, t.leaf_tri),
            "{name}: GPU tree != CPU mirror"
        );
    }
}

fn tree_of(mesh: &Mesh) -> (Vec<[u32; 2]>, Vec<u32>) {
    let g = gpu();
    let mut det = detector(mesh, Config::new(0.01));
    let mut encoder = g.device.create_command_encoder(&Default::default());
    det.record_build(&mut encoder, PassMode::Fused, None);
    g.queue.submit([encoder.finish()]);
    let shape = det.plan().shape;
    (
        read(&det.buffers().node_range, shape.nodes as usize),
        read(&det.buffers().leaf_tri, shape.triangles as usize),
    )
}

#[test]
fn large_offsets_lose_nothing_the_narrow_phase_accepts() {
    let base = scene::folded_cloth(1500, 5);
    let h = 0.5 * scene::median_edge_length(&base);
    for offset in [0.0f32, 1e3, 1e5, 1e6] {
        let mut mesh = base.clone();
        for p in &mut mesh.positions {
            p.iter_mut().for_each(|x| *x += offset);
        }
        let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
        let (_, g) = gpu_contacts(&mesh, Config::new(h));
        let (_, c) = cpu_contacts(&mesh, h, true);
        assert_eq!(g.triangle_pairs, c.triangle_pairs, "offset {offset}");
        // Every candidate the f32 narrow phase accepts (tested exhaustively, without the tree)
        // must have been found: the broad phase's inflation is conservative enough.
        let accepted = f32_exhaustive(&mesh, &topo, h);
        let found_vf: std::collections::HashSet<_> = g.vf_keys().into_iter().collect();
        let found_ee: std::collections::HashSet<_> = g.ee_keys().into_iter().collect();
        let lost = accepted.0.iter().filter(|k| !found_vf.contains(*k)).count()
            + accepted.1.iter().filter(|k| !found_ee.contains(*k)).count();
        assert_eq!(
            lost, 0,
            "offset {offset}: broad phase lost contacts the narrow phase accepts"
        );
        // Against the f64 oracle: what f32 gets wrong at this offset (reported, not asserted
        // beyond the band, which scales with the offset).
        let band = validate::band(&mesh.positions, h);
        let oracle = brute_force::contacts(&mesh, &topo, h as f64, band);
        let cmp = validate::compare_with_oracle(&g, &oracle, band);
        let tight = validate::compare_with_oracle(
            &g,
            &oracle,
            64.0 * f32::EPSILON as f64 * (1.0 + h as f64),
        );
        eprintln!(
            "offset {offset:e}: {} pairs, {} VF, {} EE; vs f64 with a unit-scale band: {} missing, {} extra; with the offset-scaled band δ={band:.2e}: {} missing, {} extra",
            g.triangle_pairs.len(),
            g.vertex_face.len(),
            g.edge_edge.len(),
            tight.missing.len(),
            tight.extra.len(),
            cmp.missing.len(),
            cmp.extra.len()
        );
        assert!(cmp.is_exact(), "offset {offset}: outside the stated band");
    }
}

type F32Sets = (Vec<(u32, u32)>, Vec<[u32; 4]>);

/// The f32 narrow phase over every candidate within h + band of the f64 oracle.
fn f32_exhaustive(mesh: &Mesh, topo: &Topology, h: f32) -> F32Sets {
    use cpu::narrow_phase::f32x::{point_triangle, segment_segment};
    let v = |i: u32| glam::Vec3::from_array(mesh.positions[i as usize]);
    // Any candidate f32 could accept: f32's error on these distances is far below h (the
    // differences of nearby coordinates are exact), so h past the threshold is generous.
    let wide = h as f64;
    let o = brute_force::contacts(mesh, topo, h as f64, wide);
    let vf = o
        .vertex_face
        .iter()
        .filter(|((p, f), _)| {
            let t = topo.triangles[*f as usize];
            point_triangle(v(*p), v(t[0]), v(t[1]), v(t[2])).0 <= h * h
        })
        .map(|x| x.0)
        .collect();
    let ee = o
        .edge_edge
        .iter()
        .filter(|(k, _)| segment_segment(v(k[0]), v(k[1]), v(k[2]), v(k[3])).0 <= h * h)
        .map(|x| x.0)
        .collect();
    (vf, ee)
}

#[test]
fn pair_explosion_regrows_to_brute_force_or_reports_exact_count() {
    let g = gpu();
    let mesh = scene::crumpled_cloth(3000, 11);
    let h = 2.0 * scene::median_edge_length(&mesh);
    let initial = Capacities::for_triangles(mesh.num_triangles() as u32);
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let band = validate::band(&mesh.positions, h);
    let oracle = brute_force::contacts(&mesh, &topo, h as f64, band);
    let contacts = oracle.vertex_face.len() + oracle.edge_edge.len();
    eprintln!(
        "pair explosion: {} triangles, {} pairs, {contacts} contacts",
        mesh.num_triangles(),
        oracle.pairs.len()
    );
    assert!(
        contacts > 10 * mesh.num_triangles(),
        "the scene must explode"
    );
    assert!(
        oracle.edge_edge.len() > 3 * initial.edge_edge as usize,
        "outputs exceed the initial capacity several times"
    );
    let mut det = detector(&mesh, Config::new(h));
    let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(got.is_canonical(), "dense contacts: ordered on the GPU");
    assert!(validate::compare_with_oracle(&got, &oracle, band).is_exact());
    let mut det = detector(
        &mesh,
        Config {
            overflow: OverflowPolicy::Error,
            ..Config::new(h)
        },
    );
    match pollster::block_on(det.detect(&g.device, &g.queue)) {
        Err(Error::Overflow {
            needed,
            capacity,
            what,
        }) => {
            eprintln!("overflow reported: {what} needed {needed}, capacity {capacity}");
            let exact = match what {
                "triangle pairs" => got.triangle_pairs.len(),
                "vertex-face contacts" => got.vertex_face.len(),
                _ => got.edge_edge.len(),
            };
            assert_eq!(needed, exact as u64);
        }
        other => panic!("expected an overflow error, got {other:?}"),
    }
}

/// A soup whose triangles drift apart in random directions: the frame-0 tree's boxes grow
/// loose (the textbook stale tree), unlike a cloth's continuous motion.
fn drifting_soup(frame: u32, base: &Mesh) -> Vec<[f32; 3]> {
    base.positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let t = i as u32 / 3;
            let dir = [
                ((t * 7919) % 101) as f32 / 50.0 - 1.0,
                ((t * 104_729) % 97) as f32 / 48.0 - 1.0,
                ((t * 1_299_709) % 89) as f32 / 44.0 - 1.0,
            ];
            std::array::from_fn(|k| p[k] + 0.05 * frame as f32 * dir[k])
        })
        .collect()
}

#[test]
fn stale_tree_stays_exact_and_the_rebuild_policy_fires() {
    let g = gpu();
    let rest = scene::random_triangles(3000, 0.02, 5);
    let h = 0.01;
    let mut det = detector(
        &rest,
        Config {
            rebuild_factor: None,
            ..Config::new(h)
        },
    );
    pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let mut worst = 1.0f64;
    let mut costs = vec![];
    for f in 1..=12 {
        let positions = drifting_soup(f, &rest);
        det.set_positions(&g.queue, &positions).unwrap();
        let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        let stale = pollster::block_on(det.counts(&g.device)).unwrap().visits;
        let moved = Mesh::new(positions.clone(), rest.triangles.clone());
        let mut fresh = detector(&moved, Config::new(h));
        let want = pollster::block_on(fresh.detect(&g.device, &g.queue)).unwrap();
        let rebuilt = pollster::block_on(fresh.counts(&g.device)).unwrap().visits;
        assert!(
            got.same_sets(&want),
            "frame {f}: refit-only tree lost exactness"
        );
        worst = worst.max(stale as f64 / rebuilt as f64);
        costs.push(format!("{:.2}", stale as f64 / rebuilt as f64));
    }
    eprintln!(
        "stale tree: traversal cost refit-only / rebuilt per frame: {}",
        costs.join(" ")
    );
    assert!(
        worst > 2.0,
        "the drifting soup must stale the tree (worst {worst:.2}x)"
    );
    // With the policy on, the detector rebuilds once the cost passes the factor, and stays exact.
    let mut det = detector(
        &rest,
        Config {
            rebuild_factor: Some(2.0),
            ..Config::new(h)
        },
    );
    pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    for f in 1..=12 {
        let positions = drifting_soup(f, &rest);
        det.set_positions(&g.queue, &positions).unwrap();
        let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        let (_, want) = cpu_contacts(&Mesh::new(positions, rest.triangles.clone()), h, true);
        assert!(got.same_sets(&want));
    }
    eprintln!(
        "rebuild policy (factor 2): {} rebuilds over 12 frames",
        det.rebuilds_requested()
    );
    assert!(det.rebuilds_requested() > 0, "the policy never fired");
}

#[test]
fn sizes_around_powers_of_two() {
    for m in 1..=12u32 {
        for k in [(1usize << m) - 1, 1 << m, (1 << m) + 1] {
            let mesh = scene::random_triangles(k, 0.05, k as u64);
            let g = gpu_contacts(&mesh, Config::new(0.01)).1;
            let c = cpu_contacts(&mesh, 0.01, true).1;
            assert!(g.same_sets(&c), "k = {k}");
            let det = detector(&mesh, Config::new(0.01));
            let shape = det.plan().shape;
            let t = cpu::build(&mesh.positions, &mesh.triangles, det.plan());
            validate::tree_topology(&shape, &t.node_range, &t.leaf_tri)
                .unwrap_or_else(|e| panic!("k={k}: {e}"));
        }
    }
    check_against_oracle("k=0", &Mesh::default(), 0.1);
    check_against_oracle("k=1", &scene::random_triangles(1, 0.1, 1), 0.1);
}

#[test]
fn over_the_device_limits_is_a_typed_error_naming_the_limit() {
    let g = gpu();
    let mesh = scene::folded_cloth(200, 1);
    let limit = g.device.limits().max_storage_buffer_binding_size;
    let too_many = (limit / 8 + 1).min(u32::MAX as u64) as u32;
    let caps = Capacities {
        pairs: too_many,
        vertex_face: 16,
        edge_edge: 16,
    };
    match selvedge::Detector::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        &mesh,
        Config {
            capacities: Some(caps),
            ..Config::new(0.1)
        },
    ) {
        Err(Error::DeviceLimit { limit, what, .. }) => {
            assert!(limit.starts_with("max_"), "{limit}");
            assert_eq!(what, "pairs");
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("a {too_many}-pair buffer should exceed the device's limit {limit}"),
    }
}

#[test]
fn bad_input_clear_errors_and_earlier_results_survive() {
    let g = gpu();
    let mesh = scene::folded_cloth(800, 2);
    let h = 0.5 * scene::median_edge_length(&mesh);
    let mut det = detector(&mesh, Config::new(h));
    let before = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let mut nan = mesh.positions.clone();
    nan[17][1] = f32::NAN;
    assert!(matches!(
        det.set_positions(&g.queue, &nan),
        Err(Error::NonFinitePosition { vertex: 17, .. })
    ));
    assert!(matches!(
        det.set_positions(&g.queue, &nan[..10]),
        Err(Error::PositionCount { .. })
    ));
    assert!(matches!(
        det.set_thickness(&g.queue, -1.0),
        Err(Error::BadThickness(_))
    ));
    assert!(matches!(
        det.set_thickness(&g.queue, f32::NAN),
        Err(Error::BadThickness(_))
    ));
    let after = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(
        after.same_sets(&before),
        "a rejected input changed the detector"
    );
    let bad_index = Mesh::new(mesh.positions.clone(), vec![[0, 1, 99_999]]);
    let e = selvedge::Detector::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        &bad_index,
        Config::new(h),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("99999"), "{e}");
}

#[test]
fn non_manifold_edges_and_isolated_vertices() {
    // A fan of five triangles on one edge (0, 1), plus vertices no triangle uses, near the fan.
    let mut positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    let mut triangles = vec![];
    for i in 0..5 {
        let a = i as f32 * 0.3;
        positions.push([0.5, a.cos() * 0.2, a.sin() * 0.2]);
        triangles.push([0, 1, 2 + i]);
    }
    positions.extend([[0.5, 0.05, 0.05], [0.2, 0.0, 0.01]]);
    let mesh = Mesh::new(positions, triangles);
    let h = 0.05;
    check_against_oracle("non-manifold fan", &mesh, h);
    let (_, c) = gpu_contacts(&mesh, Config::new(h));
    assert!(
        c.vertex_face.iter().all(|v| v.vertex < 7),
        "isolated vertices take no part"
    );
    let (raw, _) = gpu_contacts(&mesh, Config::new(h));
    validate::contacts_unique(&raw).unwrap();
}

#[test]
fn malformed_files_are_errors_not_panics() {
    for (name, bytes) in [
        ("bad.ply", &b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n"[..]),
        ("bad.obj", &b"v 0 0 0\nv 1 0 0\nf 1 2 7\n"[..]),
        ("trunc.ply", &b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n\x00\x00"[..]),
    ] {
        let dir = std::env::temp_dir().join("selvedge-malformed");
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        let e = selvedge_scenes::mesh_io::load_mesh(&p).err().unwrap_or_else(|| panic!("{name} loaded"));
        assert!(e.to_string().contains(name), "{e}");
    }
}

#[test]
fn no_adapter_says_how_to_install_lavapipe() {
    let e = pollster::block_on(selvedge::gpu::select_adapter(Some("no-such-adapter-xyz")))
        .err()
        .unwrap();
    let msg = e.to_string();
    assert!(
        msg.contains("mesa-vulkan-drivers") && msg.contains("no-such-adapter-xyz"),
        "{msg}"
    );
}

#[test]
fn device_lost_during_a_frame_is_an_error_not_a_hang() {
    let filter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    let adapter = pollster::block_on(selvedge::gpu::select_adapter(Some(&filter))).unwrap();
    let (device, queue) = pollster::block_on(selvedge::gpu::request_device(
        &adapter,
        selvedge::gpu::LimitsChoice::Default,
    ))
    .unwrap();
    let pipelines =
        std::sync::Arc::new(pollster::block_on(selvedge::Pipelines::new(&device)).unwrap());
    let mesh = scene::folded_cloth(500, 1);
    let mut det =
        selvedge::Detector::new(&device, &queue, pipelines, &mesh, Config::new(0.01)).unwrap();
    pollster::block_on(det.detect(&device, &queue)).unwrap();
    device.destroy();
    let r = pollster::block_on(det.detect(&device, &queue));
    assert!(r.is_err(), "a frame on a lost device must fail: {r:?}");
    eprintln!("device lost: {}", r.unwrap_err());
}

/// Found by `cargo fuzz run api_validation` (fuzz/regressions/api_validation-underflow-1e-28.bin):
/// squared distances underflow f32 below ~1e-19, so such distances count as touching, as the
/// README states; the same scene scaled into f32's range is exact.
#[test]
fn regression_fuzz_squared_distance_underflow() {
    // Triangle 1 hovers 0.3 s above triangle 0; its vertex 3 is 1.44 s away from it, h = 0.5 s.
    let scene = |s: f32| {
        let p = |x: f32, y: f32, z: f32| [x * s, y * s, z * s];
        Mesh::new(
            vec![
                p(0.0, 0.0, 0.0),
                p(1.0, 0.0, 0.0),
                p(0.0, 1.0, 0.0),
                p(1.5, 1.5, 0.3),
                p(0.2, 0.2, 0.3),
                p(0.3, 0.2, 0.3),
            ],
            vec![[0, 1, 2], [3, 4, 5]],
        )
    };
    let tiny = cpu_contacts(&scene(1e-28), 0.5e-28, true).1;
    assert!(
        tiny.vf_keys().contains(&(3, 0)),
        "documented limit: at 1e-28 every squared distance underflows to 0"
    );
    for s in [1e-6f32, 1.0, 1e3] {
        let mesh = scene(s);
        check_against_oracle(&format!("scale {s}"), &mesh, 0.5 * s);
        assert!(
            !cpu_contacts(&mesh, 0.5 * s, true)
                .1
                .vf_keys()
                .contains(&(3, 0)),
            "scale {s}"
        );
    }
}

/// Found by the property test on a fresh clone: a vertex exactly on a collinear (zero-area)
/// triangle was missed because the triangle's plane was rounding noise. Every distance candidate
/// is now measured to an actual point of the triangle.
#[test]
fn regression_proptest_vertex_on_collinear_triangle() {
    let third = 1.0f32 / 3.0;
    let mesh = Mesh::new(
        vec![
            [1.0, 2.0 * third, third],
            [2.0 * third, third, 2.0 * third],
            [third, 0.0, 1.0],
            [2.0 * third, third, 2.0 * third], // coincides with vertex 1
            [0.9, 0.1, 0.0],
            [0.8, 0.0, 0.2],
        ],
        vec![[0, 1, 2], [3, 4, 5]],
    );
    for h in [0.0, 0.01, 0.13] {
        check_against_oracle_with("collinear", &mesh, h, false);
        for (who, c) in [
            ("gpu", gpu_contacts(&mesh, Config::new(h)).1),
            ("cpu", cpu_contacts(&mesh, h, true).1),
        ] {
            assert!(
                c.vf_keys().contains(&(3, 0)),
                "{who} h={h}: vertex 3 lies on triangle 0"
            );
        }
    }
}
