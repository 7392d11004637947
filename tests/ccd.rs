//! Continuous collision detection (issue 12) on lavapipe: tunneling scenes that discrete
//! detection misses at both ends of the step, random motions and degenerate motions, each
//! against the f64 reference over every feature pair (`brute_force::ccd`), and the CPU mirror.

mod common;

use common::ccd::{
    check_no_miss, check_no_miss_within, cpu_ccd, gpu_ccd, gpu_discrete, random_soup, reference,
    sheet, shift, ANY_EARLIER,
};
use selvedge::Mesh;

type Step = (Mesh, Vec<[f32; 3]>);

/// A sheet dropped through a resting one in one step (z = 0.5 to z = -0.5), offset in x and y
/// so no vertex meets an edge exactly.
fn sheet_drop() -> Step {
    let (mut p, mut t) = sheet(4, 1.0, [0.0, 0.0, 0.0], 0);
    let (q, u) = sheet(4, 1.0, [0.031, 0.057, 0.5], p.len() as u32);
    let end: Vec<_> = p
        .iter()
        .copied()
        .chain(shift(&q, [0.0, 0.0, -1.0]))
        .collect();
    p.extend(q);
    t.extend(u);
    (Mesh::new(p, t), end)
}

/// A small triangle's vertex shot through a large face: only its tip passes the face.
fn vertex_through_face() -> Step {
    let p = vec![
        [-1.0, -1.0, 0.0],
        [2.0, -1.0, 0.0],
        [-1.0, 2.0, 0.0],
        [0.2, 0.3, 0.4],
        [0.2, 0.3, 1.4],
        [1.2, 0.3, 1.4],
    ];
    let mut end = p.clone();
    // The tip goes from z = 0.4 to z = -0.4 (t = 0.5 at the face), the rest stays above it.
    end[3] = [0.2, 0.3, -0.4];
    (Mesh::new(p, vec![[0, 1, 2], [3, 4, 5]]), end)
}

/// Two edges crossing within one step, their triangles pointing away from each other.
fn crossing_edges() -> Step {
    let p = vec![
        // Edge 0-1 along x at z = 0.3, its triangle above it.
        [-1.0, 0.0, 0.3],
        [1.0, 0.0, 0.3],
        [0.0, 0.0, 1.3],
        // Edge 3-4 along y at z = 0, its triangle below it.
        [0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, -1.0],
    ];
    // The upper triangle drops by 0.4: the edges cross at t = 0.75.
    let end: Vec<_> = p[..3]
        .iter()
        .map(|q| [q[0], q[1], q[2] - 0.4])
        .chain(p[3..].iter().copied())
        .collect();
    (Mesh::new(p, vec![[0, 1, 2], [3, 4, 5]]), end)
}

fn no_discrete_contacts(name: &str, (mesh, end): &Step, h: f32) {
    let at_end = Mesh::new(end.clone(), mesh.triangles.clone());
    for m in [mesh, &at_end] {
        let c = gpu_discrete(m, h);
        assert!(
            c.vertex_face.is_empty() && c.edge_edge.is_empty(),
            "{name}: discrete detection found contacts at an end of the step"
        );
    }
}

#[test]
fn tunneling_is_missed_by_discrete_and_found_by_ccd() {
    let h = 0.01;
    for (name, step) in [
        ("vertex through face", vertex_through_face()),
        ("crossing edges", crossing_edges()),
        ("sheet drop", sheet_drop()),
    ] {
        no_discrete_contacts(name, &step, h);
        let got = gpu_ccd(&step.0, &step.1, h);
        let tally = check_no_miss(name, &got, &reference(&step.0, &step.1, h));
        eprintln!("{name}: {tally:?}");
        assert!(tally.hits > 0, "{name}: the reference finds no impact");
    }
    // The impacts at the times the scenes are built for (h/2 ... earlier with thickness).
    let (m, e) = vertex_through_face();
    let c = gpu_ccd(&m, &e, 0.0);
    assert_eq!(c.vf_ccd_keys(), [(3, 0)]);
    assert!(
        (c.vertex_face_ccd[0].t - 0.5).abs() < 1e-3,
        "{:?}",
        c.vertex_face_ccd
    );
    let (m, e) = crossing_edges();
    let c = gpu_ccd(&m, &e, 0.0);
    assert_eq!(c.ee_ccd_keys(), [[0, 1, 3, 4]]);
    assert!(
        (c.edge_edge_ccd[0].t - 0.75).abs() < 1e-3,
        "{:?}",
        c.edge_edge_ccd
    );
}

#[test]
fn random_motions_never_miss() {
    let mut total = 0;
    for seed in 1..=6 {
        for h in [0.0, 0.02] {
            let (m, e) = random_soup(seed, 14, 0.6);
            let name = format!("soup {seed} h {h}");
            let got = gpu_ccd(&m, &e, h);
            let tally = check_no_miss_within(&name, &got, &reference(&m, &e, h), ANY_EARLIER);
            eprintln!("{name}: {tally:?}");
            total += tally.hits;
        }
    }
    assert!(
        total > 20,
        "random motions hit too rarely to test anything: {total}"
    );
}

#[test]
fn no_motion_reports_the_static_contacts_at_t0() {
    // Two parallel sheets 0.05 apart, not moving, h = 0.06: every contact at t = 0.
    let (mut p, mut t) = sheet(3, 1.0, [0.0, 0.0, 0.0], 0);
    let (q, u) = sheet(3, 1.0, [0.11, 0.07, 0.05], p.len() as u32);
    p.extend(q);
    t.extend(u);
    let mesh = Mesh::new(p.clone(), t);
    let h = 0.06;
    let got = gpu_ccd(&mesh, &p, h);
    let tally = check_no_miss("no motion", &got, &reference(&mesh, &p, h));
    assert!(tally.hits > 0);
    assert!(got.vertex_face_ccd.iter().all(|c| c.t == 0.0));
    assert!(got.edge_edge_ccd.iter().all(|c| c.t == 0.0));
    // The same pairs as discrete detection at h.
    let discrete = gpu_discrete(&mesh, h);
    assert_eq!(got.vf_ccd_keys(), discrete.vf_keys());
    assert_eq!(got.ee_ccd_keys(), discrete.ee_keys());
}

#[test]
fn parallel_edges_and_coplanar_sliding() {
    // Parallel edges: the upper triangle's lower edge (along x) comes down onto the lower
    // triangle's upper edge, both along x; they meet at t = 0.5.
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, -1.0, -0.5],
        [0.2, 0.0, 0.2],
        [1.2, 0.0, 0.2],
        [0.7, 1.0, 0.7],
    ];
    let end = shift(&p[..3], [0.0; 3])
        .into_iter()
        .chain(shift(&p[3..], [0.0, 0.0, -0.4]))
        .collect::<Vec<_>>();
    let mesh = Mesh::new(p, vec![[0, 1, 2], [3, 4, 5]]);
    let got = gpu_ccd(&mesh, &end, 0.0);
    check_no_miss("parallel edges", &got, &reference(&mesh, &end, 0.0));
    let c = got
        .edge_edge_ccd
        .iter()
        .find(|c| c.a == [0, 1] && c.b == [3, 4]);
    assert!(c.is_some_and(|c| (c.t - 0.5).abs() < 1e-3), "{got:?}");

    // Coplanar sliding: a vertex moving in the face's plane, into the face (hit where it
    // crosses the edge x = 0, t = 0.25), and parallel to the face 0.1 outside it (h = 0.05: a miss).
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-0.25, 0.3, 0.0],
        [-0.25, 0.3, 1.0],
        [-0.25, 1.3, 1.0],
        [0.2, -0.1, 0.0],
        [0.2, -0.1, -1.0],
        [0.2, -1.1, -1.0],
    ];
    let mut end = p.clone();
    end[3] = [0.75, 0.3, 0.0];
    end[4] = [0.75, 0.3, 1.0];
    end[5] = [0.75, 1.3, 1.0];
    for q in &mut end[6..9] {
        q[0] += 0.5;
    }
    let mesh = Mesh::new(p, vec![[0, 1, 2], [3, 4, 5], [6, 7, 8]]);
    let got = gpu_ccd(&mesh, &end, 0.05);
    check_no_miss("coplanar sliding", &got, &reference(&mesh, &end, 0.05));
    let c = got
        .vertex_face_ccd
        .iter()
        .find(|c| (c.vertex, c.face) == (3, 0));
    assert!(c.is_some_and(|c| (c.t - 0.2).abs() < 1e-3), "{got:?}");
    assert!(
        !got.vf_ccd_keys().contains(&(6, 0)),
        "a vertex sliding 0.1 outside the face reported at h = 0.05"
    );
}

#[test]
fn offsets_of_1e3_never_miss() {
    let d = [1e3, -2e3, 1e3];
    for (name, (m, e)) in [
        ("vertex through face", vertex_through_face()),
        ("crossing edges", crossing_edges()),
        ("sheet drop", sheet_drop()),
        ("soup", random_soup(7, 14, 0.6)),
    ] {
        let m = Mesh::new(shift(&m.positions, d), m.triangles.clone());
        let e = shift(&e, d);
        for h in [0.0, 0.01] {
            let got = gpu_ccd(&m, &e, h);
            let tally = check_no_miss_within(name, &got, &reference(&m, &e, h), ANY_EARLIER);
            eprintln!("{name} at 1e3, h {h}: {tally:?}");
            assert!(tally.hits > 0, "{name}");
        }
    }
}

#[test]
fn cpu_mirror_matches_gpu() {
    for (name, (m, e)) in [
        ("sheet drop", sheet_drop()),
        ("soup", random_soup(3, 14, 0.6)),
    ] {
        let h = 0.01;
        let gpu = gpu_ccd(&m, &e, h);
        let cpu = cpu_ccd(&m, &e, h);
        assert_eq!(gpu.vf_ccd_keys(), cpu.vf_ccd_keys(), "{name}");
        assert_eq!(gpu.ee_ccd_keys(), cpu.ee_ccd_keys(), "{name}");
        let close = |a: f32, b: f32| (a - b).abs() <= 1e-5;
        assert!(gpu
            .vertex_face_ccd
            .iter()
            .zip(&cpu.vertex_face_ccd)
            .all(|(g, c)| close(g.t, c.t)));
        assert!(gpu
            .edge_edge_ccd
            .iter()
            .zip(&cpu.edge_edge_ccd)
            .all(|(g, c)| close(g.t, c.t)));
    }
}

/// Positions as an engine holds them: vec4 per vertex after a 2-vertex header.
fn engine_buffer(g: &common::Gpu, p: &[[f32; 3]]) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    let mut words = vec![0f32; 8];
    for q in p {
        words.extend([q[0], q[1], q[2], 1.0]);
    }
    g.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("engine positions"),
            contents: bytemuck::cast_slice(&words),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        })
}

#[test]
fn engine_vertex_buffers_give_the_host_written_impacts() {
    let g = common::gpu();
    let (m, e) = sheet_drop();
    let h = 0.01;
    let (start, end) = (engine_buffer(g, &m.positions), engine_buffer(g, &e));
    let vb = |buffer| selvedge::VertexBuffer {
        buffer,
        offset_bytes: 32,
        stride_bytes: 16,
        num_vertices: m.num_vertices(),
    };
    let mut det = selvedge::Detector::with_vertex_buffers(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        vb(&start),
        vb(&end),
        &m.triangles,
        selvedge::Config::new(h),
    )
    .unwrap();
    assert!(det.config().ccd, "with_vertex_buffers turns CCD on");
    let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let host = gpu_ccd(&m, &e, h);
    assert!(!host.vertex_face_ccd.is_empty());
    assert_eq!(got.vf_ccd_keys(), host.vf_ccd_keys());
    assert_eq!(got.ee_ccd_keys(), host.ee_ccd_keys());
    assert!(
        det.write_end_positions(&g.queue, &e).is_err(),
        "end positions in an engine buffer are the engine's to write"
    );
}

#[test]
fn ccd_lists_overflow_with_exact_counts_and_regrow() {
    let g = common::gpu();
    let (m, e) = sheet_drop();
    let h = 0.01;
    let want = gpu_ccd(&m, &e, h);
    // Room for everything but the impacts.
    let tiny = selvedge::Capacities {
        pairs: 1 << 16,
        vertex_face: 1 << 12,
        edge_edge: 1 << 12,
        ccd: 1,
        ..Default::default()
    };
    let run = |overflow| {
        let config = selvedge::Config {
            ccd: true,
            capacities: Some(tiny),
            overflow,
            ..selvedge::Config::new(h)
        };
        let mut det =
            selvedge::Detector::new(&g.device, &g.queue, g.pipelines.clone(), &m, config).unwrap();
        det.write_end_positions(&g.queue, &e).unwrap();
        pollster::block_on(det.detect(&g.device, &g.queue))
    };
    match run(selvedge::OverflowPolicy::Error) {
        Err(selvedge::Error::Overflow {
            what,
            needed,
            capacity,
        }) => {
            assert!(what.contains("CCD") && capacity == 1, "{what} {capacity}");
            let counts = [want.vertex_face_ccd.len(), want.edge_edge_ccd.len()];
            assert!(
                counts.contains(&(needed as usize)),
                "{needed} vs {counts:?}"
            );
        }
        other => panic!("expected an overflow, got {other:?}"),
    }
    let grown = run(selvedge::OverflowPolicy::Regrow).unwrap();
    assert_eq!(grown.vf_ccd_keys(), want.vf_ccd_keys());
    assert_eq!(grown.ee_ccd_keys(), want.ee_ccd_keys());
}

/// The impact lists past `canonical_order`'s RANK_MAX: the fan of the engine-path test (over
/// 100,000 edge–edge records under one vertex), not moving, so every static contact is an
/// impact at t = 0. The bucket is copied unordered and flagged, `detect` sorts on the host
/// once, and the impacts still come back canonical and equal to the CPU mirror's.
#[test]
fn impacts_past_the_rank_limit_are_ordered_on_the_host() {
    let g = common::gpu();
    let mesh = common::fan(400);
    let h = 0.01;
    let config = selvedge::Config {
        ccd: true,
        ..selvedge::Config::new(h)
    };
    let mut det =
        selvedge::Detector::new(&g.device, &g.queue, g.pipelines.clone(), &mesh, config).unwrap();
    det.write_end_positions(&g.queue, &mesh.positions).unwrap();
    let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let cpu = cpu_ccd(&mesh, &mesh.positions, h);
    assert!(
        cpu.edge_edge_ccd.len() > 100_000,
        "{}",
        cpu.edge_edge_ccd.len()
    );
    assert!(found.is_canonical());
    assert_eq!(found.vf_ccd_keys(), cpu.vf_ccd_keys());
    assert_eq!(found.ee_ccd_keys(), cpu.ee_ccd_keys());
    assert_eq!(det.host_sorts(), 1);
}
