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

/// The spacing of f32 numbers at |x| (one ulp).
fn ulp(x: f32) -> f64 {
    let x = x.abs();
    (f32::from_bits(x.to_bits() + 1) - x) as f64
}

/// A cloth moved by a large offset, in f32 as stored: at 1e6 the coordinates are quantized to
/// 1/16, coarser than h. What each assertion claims, and at which offsets:
/// 1. GPU == CPU mirror exactly (pairs with adjacency, VF and EE index sets), every offset;
/// 2. the broad phase keeps every pair whose exact f64 box gap (of the stored positions) is
///    <= h, no band (the conservative pad), and reports none beyond h + δ_box, with
///    δ_box = 2 · (PAD_REL · (M + h/2) + 2 ulp(M + h)), M the largest |coordinate|, every offset;
/// 3. the f32 distance body is within δ = 16 ulp(M) of the f64 oracle on every candidate the
///    oracle lists, every offset. Where δ comes from: the body rebuilds its candidate points in
///    absolute coordinates, an edge point a + (b - a)·t at ~1.5 ulp(M) per coordinate, the
///    interior point Σ wᵢ·xᵢ at ~5.5 (three products, two sums, Σ wᵢ off 1 by a few ε), i.e.
///    <= 10 ulp(M) as a vector; differences of nearby coordinates are exact and the dot products
///    and sqrt cost ~2 ε·d, d <= h + δ_box. 16 leaves margin. It is not a bound for edges
///    crossing at angles below ~1e-3 (nearly_parallel_crossing_edges, fixed): this is
///    checked on every candidate rather than assumed;
/// 4. the detector's VF and EE sets are exactly what the f32 body accepts over every candidate
///    (nothing lost by the broad phase, nothing extra), every offset;
/// 5. against the f64 oracle, only where δ < h (offsets 0 and 1e3): every contact with
///    distance <= h - δ is found and every reported one has distance <= h + δ. At 1e5 and 1e6
///    δ >= h and f32 cannot resolve h at all: the claim is skipped there, and says so.
#[test]
fn large_offsets_lose_nothing_the_narrow_phase_accepts() {
    use cpu::narrow_phase::f32x::{point_triangle, segment_segment};
    use selvedge::low_level::types::PAD_REL;
    use std::collections::{HashMap, HashSet};
    let base = scene::folded_cloth(1500, 5);
    let h = 0.5 * scene::median_edge_length(&base);
    let mut claimed = vec![];
    for offset in [0.0f32, 1e3, 1e5, 1e6] {
        let mut mesh = base.clone();
        for p in &mut mesh.positions {
            p.iter_mut().for_each(|x| *x += offset);
        }
        let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
        let m = mesh
            .positions
            .iter()
            .flatten()
            .fold(0.0f32, |a, x| a.max(x.abs()));
        let delta = 16.0 * ulp(m);
        let delta_box = 2.0 * ((PAD_REL * (m + 0.5 * h)) as f64 + 2.0 * ulp(m + h));
        let (hd, at) = (h as f64, format!("offset {offset:e}"));

        // 1. GPU == CPU mirror.
        let (_, g) = gpu_contacts(&mesh, Config::new(h));
        let (_, c) = cpu_contacts(&mesh, h, true);
        assert!(g.same_sets(&c), "{at}: GPU and CPU mirror differ");

        // The oracle over every candidate the f32 paths could report: pairs within h + δ_box,
        // contacts within h + δ (3. checks that δ holds on all of them).
        let wide = delta.max(delta_box);
        let o = brute_force::contacts(&mesh, &topo, hd, wide);

        // 2. Pairs.
        let found: HashSet<(u32, u32)> = g.pair_keys().into_iter().collect();
        let lost = o
            .pairs
            .iter()
            .filter(|(k, gap)| *gap <= hd && !found.contains(k))
            .count();
        assert_eq!(lost, 0, "{at}: pairs within h lost by the broad phase");
        let gaps: HashMap<_, _> = o.pairs.iter().copied().collect();
        let mut worst_pair = f64::NEG_INFINITY;
        for k in &found {
            let gap = *gaps.get(k).unwrap_or_else(|| {
                panic!(
                    "{at}: pair {k:?} reported beyond h + δ_box = {:e}",
                    hd + delta_box
                )
            });
            worst_pair = worst_pair.max(gap - hd);
        }

        // 3. The f32 body against the oracle, on every candidate.
        let v = |i: u32| glam::Vec3::from_array(mesh.positions[i as usize]);
        let mut worst_err = 0.0f64;
        let mut accepted_vf = HashSet::new();
        let mut accepted_ee = HashSet::new();
        for &((p, f), d) in &o.vertex_face {
            let t = topo.triangles[f as usize];
            let d2 = point_triangle(v(p), v(t[0]), v(t[1]), v(t[2])).0;
            worst_err = worst_err.max((d2.sqrt() as f64 - d).abs());
            if d2 <= h * h {
                accepted_vf.insert((p, f));
            }
        }
        for &(k, d) in &o.edge_edge {
            let d2 = segment_segment(v(k[0]), v(k[1]), v(k[2]), v(k[3])).0;
            worst_err = worst_err.max((d2.sqrt() as f64 - d).abs());
            if d2 <= h * h {
                accepted_ee.insert(k);
            }
        }
        assert!(
            worst_err <= delta,
            "{at}: the f32 body is {worst_err:e} from the oracle, beyond δ = {delta:e}"
        );

        // 4. Exactly what the f32 body accepts.
        let found_vf: HashSet<(u32, u32)> = g.vf_keys().into_iter().collect();
        let found_ee: HashSet<[u32; 4]> = g.ee_keys().into_iter().collect();
        assert!(
            found_vf == accepted_vf,
            "{at}: VF set != what the f32 body accepts"
        );
        assert!(
            found_ee == accepted_ee,
            "{at}: EE set != what the f32 body accepts"
        );

        // 5. Against the oracle, where f32 resolves h (contacts only: pairs are 2.).
        let (mut gc, mut oc) = (g.clone(), o.clone());
        gc.triangle_pairs.clear();
        oc.pairs.clear();
        let cmp = validate::compare_with_oracle(&gc, &oc, delta);
        let verdict = if delta < hd {
            assert!(
                cmp.is_exact(),
                "{at}: {} missing, {} extra with δ = {delta:e} (first: {:?} {:?})",
                cmp.missing.len(),
                cmp.extra.len(),
                cmp.missing.first(),
                cmp.extra.first()
            );
            claimed.push(offset);
            format!(
                "{} sure contacts all found, none beyond h + δ, {} within δ of h",
                cmp.sure, cmp.borderline
            )
        } else {
            format!(
                "δ >= h, f32 cannot resolve h here: no claim (it would read {} missing, {} extra)",
                cmp.missing.len(),
                cmp.extra.len()
            )
        };
        eprintln!(
            "offset {offset:e}: M = {m:e}, h = {h:.3e}, ulp(M) = {:.2e}, δ = {delta:.2e}, δ_box = {delta_box:.2e}\n  \
             {} pairs, {} VF, {} EE, GPU == CPU mirror\n  \
             pairs: none with gap <= h lost; worst reported gap h {worst_pair:+.2e} (bound h + δ_box)\n  \
             f32 body vs oracle over {} VF + {} EE candidates: worst {worst_err:.2e} = {:.2} ulp(M) (bound δ = 16 ulp(M))\n  \
             VF, EE sets == what the f32 body accepts over every candidate\n  \
             vs oracle: {verdict}",
            ulp(m),
            g.triangle_pairs.len(),
            g.vertex_face.len(),
            g.edge_edge.len(),
            o.vertex_face.len(),
            o.edge_edge.len(),
            worst_err / ulp(m),
        );
    }
    assert_eq!(
        claimed,
        vec![0.0, 1e3],
        "the oracle claim must hold where δ < h"
    );
}

#[test]
fn pair_explosion_regrows_to_brute_force_or_reports_exact_count() {
    let g = gpu();
    let mesh = scene::crumpled_cloth(3000, 11);
    let h = 2.0 * scene::median_edge_length(&mesh);
    let initial = Capacities::for_triangles(mesh.num_triangles() as u32);
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let band = validate::band(&[&mesh], h);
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
        ..Default::default()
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

/// Found by the independent oracle (tests/oracle.rs): two edges crossing at a small angle θ.
/// The shared distance body solves segment–segment with the Gram denominator a·e − b², which in
/// f32 is rounding noise once θ is below ~sqrt(f32::EPSILON) ≈ 3.5e-4; the interior candidate is
/// then lost and the distance returned is an endpoint's, up to θ·L/2 (here 1e-4) instead of 0,
/// far outside the 64-ulp band. The f32 mirror and the WGSL port share the body, so both miss
/// the contact. Fixed: the body (src/cpu/narrow_phase.rs and wgsl/narrow_phase.wgsl together)
/// computes the denominator and s from cross products, as the oracle does.
#[test]
fn nearly_parallel_crossing_edges() {
    let theta = 2e-4f64;
    let (c, s) = (0.5 * theta.cos(), 0.5 * theta.sin());
    // Edge (0, 1) on the x axis with its triangle above (z > 0); edge (3, 4) through the origin
    // at angle θ with its triangle below: the two triangles meet only where the edges cross.
    let mesh = Mesh::new(
        vec![
            [-0.5, 0.0, 0.0],
            [0.5, 0.0, 0.0],
            [0.0, 0.0, 0.5],
            [-c as f32, -s as f32, 0.0],
            [c as f32, s as f32, 0.0],
            [0.0, 0.0, -0.5],
        ],
        vec![[0, 1, 2], [3, 4, 5]],
    );
    let h = 1e-5;
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let p = brute_force::positions_f64(&mesh);
    let exact = brute_force::ee_distance(&p, [0, 1], [3, 4]);
    let v = |i: usize| glam::Vec3::from_array(mesh.positions[i]);
    let f32_body = cpu::narrow_phase::f32x::segment_segment(v(0), v(1), v(3), v(4))
        .0
        .sqrt();
    eprintln!("edges crossing at θ = {theta:e}: f64 oracle {exact:e}, shared f32 body {f32_body:e}, h = {h}");
    let oracle = brute_force::contacts(&mesh, &topo, h as f64, 0.0);
    assert_eq!(
        oracle.edge_edge.iter().map(|e| e.0).collect::<Vec<_>>(),
        vec![[0, 1, 3, 4]],
        "the only contact within h is the crossing"
    );
    for (who, c) in [
        ("gpu", gpu_contacts(&mesh, Config::new(h)).1),
        ("cpu", cpu_contacts(&mesh, h, true).1),
    ] {
        eprintln!("{who}: edge-edge contacts {:?}", c.ee_keys());
    }
    check_against_oracle("nearly parallel crossing edges", &mesh, h);
}

/// Long slivers (width 10^U(-4.5, -3.5) of their length, needles and caps, each turned its own
/// way), four probe vertices hovering over each one's interior at 1e-7 to 5e-7, h just past the
/// band (δ): every probe is a sure vertex–face contact. The shared body used to take the plane
/// projection's weights from cross products of the edges, whose rounding (~ε L² against areas of
/// ~L w) put the projected point off by more than the band; the GPU and the mirror both missed
/// contacts the oracle had (24 of the 64 on lavapipe). The projection now comes from a frame on
/// the longest edge (wgsl/shared/geometry.wgsl `plane_weights`).
#[test]
fn slivers_with_a_vertex_hovering_just_inside_h() {
    let mut state = 0x51_1e4u64;
    let mut unit = move || {
        // splitmix64: fixed cases on every machine.
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    // Layers 0.04 apart in z, coordinates below 0.8: δ = 64 ε (0.8 + h).
    let delta = validate::band(
        &[&Mesh::new(vec![[0.8, 0.0, 0.0]; 3], vec![[0, 1, 2]])],
        1e-5,
    );
    let h = (1.2 * delta + 5e-7) as f32;
    let (mut positions, mut triangles) = (vec![], vec![]);
    for layer in 0..16u32 {
        let centre = glam::DVec3::new(0.0, 0.0, -0.3 + 0.04 * layer as f64);
        let turn = glam::DQuat::from_euler(
            glam::EulerRot::ZXY,
            6.3 * unit(),
            0.3 * (unit() - 0.5),
            0.3 * (unit() - 0.5),
        );
        let len = 0.8 + 0.2 * unit();
        let width = len * 10f64.powf(-4.5 + unit());
        let along = if layer % 2 == 0 {
            1.0
        } else {
            0.1 + 0.8 * unit()
        };
        let local = [
            glam::DVec3::new(-0.5 * len, 0.0, 0.0),
            glam::DVec3::new(0.5 * len, 0.0, 0.0),
            glam::DVec3::new((along - 0.5) * len, width, 0.0),
        ];
        let [a, b, c] = local.map(|q| (centre + turn * q).as_vec3().as_dvec3());
        let n = (b - a).cross(c - a).normalize();
        triangles.push([0, 1, 2].map(|i| positions.len() as u32 + i));
        positions.extend([a, b, c].map(|q| q.as_vec3().to_array()));
        for probe in 0..4 {
            // A point of the interior (weights of b and c from s, t), lifted along the normal.
            let s = 0.15 + 0.2 * probe as f64 + 0.1 * unit();
            let t = 0.2 + 0.6 * unit();
            let inside = a + (b - a) * (s * (1.0 - t)) + (c - a) * (s * t);
            let p = inside + n * (1e-7 + 4e-7 * unit());
            let up = turn * glam::DVec3::Z * 0.004;
            let side = [turn * glam::DVec3::X * 0.002, turn * glam::DVec3::Y * 0.002];
            triangles.push([0, 1, 2].map(|i| positions.len() as u32 + i));
            positions
                .extend([p, p + up + side[0], p + up + side[1]].map(|q| q.as_vec3().to_array()));
        }
    }
    let mesh = Mesh::new(positions, triangles);
    assert!(validate::band(&[&mesh], h) <= delta);
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let oracle = brute_force::contacts(&mesh, &topo, h as f64, delta);
    let sure = oracle
        .vertex_face
        .iter()
        .filter(|c| c.1 <= h as f64 - delta)
        .count();
    assert!(sure >= 64, "the probes are sure contacts: {sure}");
    // Built at the band's edge: incidental edge–edge contacts may crowd the band.
    check_against_oracle_with("slivers", &mesh, h, false);
}

/// A device whose binding limit holds everything a scene needs but not the starting guess sized
/// from the mesh (four edge-edge records per triangle): the guess is cut to the limit, regrowth
/// stays within it (the largest list fills its binding exactly), and the contacts equal the CPU
/// path's. Without the cut the detector refused
/// the mesh with `Error::DeviceLimit` although nothing it needed passed the limit.
#[test]
fn a_starting_guess_past_the_binding_limit_is_cut_to_it() {
    use selvedge::low_level::sizes::{BufferSizes, Plan, TreeShape, RECORD_BYTES};
    let mesh = scene::folded_cloth(6000, 1);
    let h = 0.5 * scene::median_edge_length(&mesh);
    let (_, cpu) = cpu_contacts(&mesh, h, true);
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let k = mesh.num_triangles() as u32;
    let shape = TreeShape::new(k);
    let plan = Plan::new(shape, Config::new(h).schedule);
    let tiny = Capacities {
        pairs: 1,
        vertex_face: 1,
        edge_edge: 1,
        ..Default::default()
    };
    let nv = topo.num_vertices;
    let structure = BufferSizes::new(nv, topo.edges.len() as u32, &shape, &tiny, &plan, true);
    let r = RECORD_BYTES;
    let outputs = [
        r.pair * cpu.triangle_pairs.len() as u64,
        r.vertex_face * cpu.vertex_face.len() as u64,
        r.edge_edge * cpu.edge_edge.len() as u64,
    ];
    // No headroom: regrowth must take what fits when a quarter more would not.
    let need = *outputs.iter().max().unwrap();
    let limit = structure.largest().1.max(need).next_multiple_of(256);
    let guess = Capacities::for_triangles(k);
    assert!(
        r.edge_edge * guess.edge_edge as u64 > limit,
        "the guess must pass the limit for this test to mean anything ({limit} bytes)"
    );
    let required_limits = wgpu::Limits {
        max_storage_buffer_binding_size: limit,
        ..wgpu::Limits::default()
    };
    let (device, queue) = pollster::block_on(adapter().request_device(&wgpu::DeviceDescriptor {
        required_limits,
        ..Default::default()
    }))
    .unwrap();
    assert_eq!(device.limits().max_storage_buffer_binding_size, limit);
    let pipelines =
        std::sync::Arc::new(pollster::block_on(selvedge::Pipelines::new(&device)).unwrap());
    let mut det = selvedge::Detector::new(&device, &queue, pipelines, &mesh, Config::new(h))
        .expect("a guess past the limit is cut, not refused");
    let found = pollster::block_on(det.detect(&device, &queue)).unwrap();
    assert!(found.is_canonical());
    assert_eq!(found.vf_keys(), cpu.vf_keys());
    assert_eq!(found.ee_keys(), cpu.ee_keys());
    eprintln!(
        "binding limit {limit} bytes; the edge-edge guess {} bytes; found {} VF, {} EE",
        r.edge_edge * guess.edge_edge as u64,
        found.vertex_face.len(),
        found.edge_edge.len()
    );
}

/// One large tilted triangle whose box covers `n` tiny, far-apart ones along x, its centroid
/// first on that axis (so it is leaf rank 0 and its thread tests every other leaf).
fn one_box_over_many(n: usize) -> Mesh {
    let mut positions = vec![[-2.0, -1.0, -1.0], [1.2, 0.5, 2.0], [-2.0, 2.0, 0.0]];
    let mut triangles = vec![[0, 1, 2]];
    for i in 0..n {
        let x = i as f32 / n as f32;
        let b = positions.len() as u32;
        positions.extend([[x, 0.5, 1.5], [x + 5e-6, 0.5, 1.5], [x, 0.5 + 5e-6, 1.5]]);
        triangles.push([b, b + 1, b + 2]);
    }
    Mesh::new(positions, triangles)
}

/// lavapipe ends an invocation's loops after 65,535 iterations in all; the traversal thread
/// of a leaf whose box overlaps 100,000 others needs about 100,000 (one per inner node it
/// enters: it tests both children at once). Cut short, it would return part of the pairs as
/// if complete; the cut is flagged and `detect` returns `Error::LoopCut`. An adapter without
/// the limit must give the CPU path's pairs.
#[test]
fn a_traversal_the_adapter_cuts_short_is_an_error() {
    let mesh = one_box_over_many(100_000);
    let h = 1e-6;
    let g = gpu();
    let mut det = detector(&mesh, Config::new(h));
    let got = pollster::block_on(det.detect(&g.device, &g.queue));
    // The CPU path has no such limit: every tiny triangle pairs with the large one.
    let (_, c) = cpu_contacts(&mesh, h, true);
    assert!(
        c.triangle_pairs.len() >= 100_000,
        "{}",
        c.triangle_pairs.len()
    );
    match got {
        Err(Error::LoopCut) if g.info.device_type == wgpu::DeviceType::Cpu => {
            // An engine reading the counts itself learns the same: not exact.
            let counts = pollster::block_on(det.counts(&g.device)).unwrap();
            assert!(!counts.contacts_exact());
            println!(
                "one box over 100,000: CPU path {} pairs; GPU: Error::LoopCut",
                c.triangle_pairs.len()
            );
        }
        Ok(found) if g.info.device_type != wgpu::DeviceType::Cpu => {
            assert_eq!(found.pair_keys(), c.pair_keys());
        }
        other => panic!("{other:?}"),
    }
}

/// The same cut in the cloth–object traversal: the large triangle is the cloth, the 40,000
/// tiny ones an obstacle; its one thread walks the obstacle's whole tree.
#[test]
fn a_cloth_object_traversal_cut_short_is_an_error() {
    let both = one_box_over_many(40_000);
    let cloth = Mesh::new(both.positions[..3].to_vec(), vec![[0, 1, 2]]);
    let obstacle = Mesh::new(
        both.positions[3..].to_vec(),
        both.triangles[1..]
            .iter()
            .map(|t| t.map(|v| v - 3))
            .collect(),
    );
    let g = gpu();
    let mut det = detector(&cloth, Config::new(1e-6));
    det.add_obstacle(&g.queue, &obstacle).unwrap();
    let got = pollster::block_on(det.detect(&g.device, &g.queue));
    if g.info.device_type == wgpu::DeviceType::Cpu {
        assert!(matches!(got, Err(Error::LoopCut)), "{got:?}");
        println!("cloth over an obstacle of 40,000: GPU: Error::LoopCut");
    } else {
        got.unwrap();
    }
}
