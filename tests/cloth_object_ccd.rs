//! Continuous cloth–object detection (issue 12, "cloth and obstacles alike") on lavapipe: a
//! cloth vertex through a static obstacle, an obstacle through a resting cloth, a sheet dropped
//! through a ball, random motions of both, no motion; each against the f64 reference over every
//! cross feature pair (cloth and obstacle as one mesh, `brute_force::ccd`, only the pairs with
//! one feature on each side kept), and the CPU mirror.

mod common;

use common::ccd::{self, f64s, random_soup, shift, Reference, ANY_EARLIER, T_EARLY, T_LATE};
use common::gpu;
use selvedge::cpu::brute_force::ccd::{all_pairs, Toi};
use selvedge::cpu::cloth_object::CpuObstacle;
use selvedge::cpu::CpuPipeline;
use selvedge::{
    Capacities, ClothObjectContacts, Config, Detector, Error, Mesh, Topology, VertexBuffer,
};

/// A mesh from `start` to `end` over the step.
type Moving<'a> = (&'a Mesh, &'a [[f32; 3]]);

/// An n x n grid of side `size` in the plane z = origin.z, as a mesh.
fn sheet(n: u32, size: f32, origin: [f32; 3]) -> Mesh {
    let (p, t) = ccd::sheet(n, size, origin, 0);
    Mesh::new(p, t)
}

/// An octahedron of radius r around c (8 faces, 12 edges).
fn octahedron(c: [f32; 3], r: f32) -> Mesh {
    let p = vec![
        [c[0] + r, c[1], c[2]],
        [c[0] - r, c[1], c[2]],
        [c[0], c[1] + r, c[2]],
        [c[0], c[1] - r, c[2]],
        [c[0], c[1], c[2] + r],
        [c[0], c[1], c[2] - r],
    ];
    let t = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    Mesh::new(p, t)
}

fn ccd_config(h: f32) -> Config {
    Config {
        ccd: true,
        ..Config::new(h)
    }
}

/// `detect` with CCD: the cloth and each obstacle from start to end.
fn gpu_step(cloth: Moving<'_>, obstacles: &[Moving<'_>], config: Config) -> ClothObjectContacts {
    let g = gpu();
    let mut det = Detector::new(&g.device, &g.queue, g.pipelines.clone(), cloth.0, config).unwrap();
    det.write_end_positions(&g.queue, cloth.1).unwrap();
    for (o, end) in obstacles {
        let id = det.add_obstacle(&g.queue, o).unwrap();
        det.write_obstacle_end_positions(&g.queue, id, end).unwrap();
    }
    let c = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    // Ordered on the GPU (cloth_object_order's pass over the impact lists), not by the host.
    assert!(c.is_canonical(), "lists not canonical");
    assert_eq!(det.host_sorts(), 0, "detect ordered the lists on the host");
    c.cloth_object
}

/// The CPU mirror over the same step.
fn cpu_step(cloth: Moving<'_>, obstacles: &[Moving<'_>], h: f32) -> ClothObjectContacts {
    let topo = Topology::new(cloth.0.num_vertices(), &cloth.0.triangles).unwrap();
    let cpu = CpuPipeline::new(&topo, &cloth.0.positions, true);
    let built: Vec<CpuObstacle> = obstacles
        .iter()
        .map(|(o, _)| {
            let t = Topology::new(o.num_vertices(), &o.triangles).unwrap();
            CpuObstacle::new(t, &o.positions, true)
        })
        .collect();
    let with: Vec<_> = built
        .iter()
        .zip(obstacles)
        .map(|(b, (o, end))| (b, &o.positions[..], *end))
        .collect();
    cpu.cloth_object_ccd(&topo, (&cloth.0.positions, cloth.1), &with, h)
        .unwrap()
}

/// The reference's cross pairs of cloth and one obstacle, keyed as `ClothObjectContacts`'
/// `*_ccd_keys` (obstacle `id`).
#[derive(Default)]
struct CrossReference {
    vf: Vec<([u32; 3], Toi)>,
    fv: Vec<([u32; 3], Toi)>,
    ee: Vec<([u32; 5], Toi)>,
}

fn reference(cloth: Moving<'_>, obstacles: &[Moving<'_>], h: f32) -> CrossReference {
    let mut out = CrossReference::default();
    let (nv, nt) = (
        cloth.0.num_vertices() as u32,
        cloth.0.num_triangles() as u32,
    );
    for (id, (o, end)) in obstacles.iter().enumerate() {
        let id = id as u32;
        let mut tris = cloth.0.triangles.clone();
        tris.extend(o.triangles.iter().map(|t| t.map(|v| v + nv)));
        let start: Vec<_> = cloth
            .0
            .positions
            .iter()
            .chain(&o.positions)
            .copied()
            .collect();
        let stop: Vec<_> = cloth.1.iter().chain(end.iter()).copied().collect();
        let topo = Topology::new(start.len(), &tris).unwrap();
        let (vf, ee): Reference =
            all_pairs(&f64s(&start), &f64s(&stop), &tris, &topo.edges, h as f64);
        for ((v, f), toi) in vf {
            match (v < nv, f < nt) {
                (true, false) => out.vf.push(([v, id, f - nt], toi)),
                (false, true) => out.fv.push(([f, id, v - nv], toi)),
                _ => {}
            }
        }
        for (e, toi) in ee {
            if e[1] < nv && e[2] >= nv {
                out.ee.push(([e[0], e[1], id, e[2] - nv, e[3] - nv], toi));
            }
        }
    }
    out
}

/// What the check measured: certain hits, and reported impacts the reference calls misses.
#[derive(Debug, Default)]
struct Tally {
    hits: usize,
    false_positives: usize,
}

/// One list into `tally` ([`ccd::check_list`]).
fn check_list<K: Ord + Copy + std::hash::Hash + std::fmt::Debug>(
    what: &str,
    got: &[(K, f32)],
    want: &[(K, Toi)],
    early: f64,
    tally: &mut Tally,
) {
    let (hits, false_positives, _) = ccd::check_list(what, got, want, early);
    tally.hits += hits;
    tally.false_positives += false_positives;
}

/// Asserts that `got` holds every certain cross hit of `want`, at a consistent t.
fn check_no_miss(
    name: &str,
    got: &ClothObjectContacts,
    want: &CrossReference,
    early: f64,
) -> Tally {
    let mut tally = Tally::default();
    let vf: Vec<_> = got
        .vertex_face_ccd
        .iter()
        .map(|c| ([c.vertex, c.obstacle, c.face], c.t))
        .collect();
    let fv: Vec<_> = got
        .face_vertex_ccd
        .iter()
        .map(|c| ([c.face, c.obstacle, c.vertex], c.t))
        .collect();
    let ee: Vec<_> = got
        .edge_edge_ccd
        .iter()
        .map(|c| ([c.a[0], c.a[1], c.obstacle, c.b[0], c.b[1]], c.t))
        .collect();
    check_list(
        &format!("{name}: vertex-face"),
        &vf,
        &want.vf,
        early,
        &mut tally,
    );
    check_list(
        &format!("{name}: face-vertex"),
        &fv,
        &want.fv,
        early,
        &mut tally,
    );
    check_list(
        &format!("{name}: edge-edge"),
        &ee,
        &want.ee,
        early,
        &mut tally,
    );
    tally
}

/// The GPU's lists equal the CPU mirror's: the same index sets, t within 1e-5.
fn matches_mirror(name: &str, gpu: &ClothObjectContacts, cpu: &ClothObjectContacts) {
    assert!(gpu.same_sets(cpu), "{name}: GPU {gpu:?}\nCPU {cpu:?}");
    let close = |a: f32, b: f32| (a - b).abs() <= 1e-5;
    let ts = |c: &ClothObjectContacts| -> Vec<f32> {
        let vf = c.vertex_face_ccd.iter().map(|x| x.t);
        let fv = c.face_vertex_ccd.iter().map(|x| x.t);
        vf.chain(fv)
            .chain(c.edge_edge_ccd.iter().map(|x| x.t))
            .collect()
    };
    assert!(
        ts(gpu).iter().zip(ts(cpu)).all(|(&a, b)| close(a, b)),
        "{name}: times differ"
    );
}

/// Discrete detection at both ends of the step finds no cloth–object contact.
fn no_discrete_contacts(name: &str, cloth: Moving<'_>, obstacles: &[Moving<'_>], h: f32) {
    let g = gpu();
    for at_end in [false, true] {
        let pick = |m: &Mesh, end: &[[f32; 3]]| {
            Mesh::new(
                if at_end {
                    end.to_vec()
                } else {
                    m.positions.clone()
                },
                m.triangles.clone(),
            )
        };
        let mut det = Detector::new(
            &g.device,
            &g.queue,
            g.pipelines.clone(),
            &pick(cloth.0, cloth.1),
            Config::new(h),
        )
        .unwrap();
        for (o, end) in obstacles {
            det.add_obstacle(&g.queue, &pick(o, end)).unwrap();
        }
        let c = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        assert!(
            c.cloth_object.is_empty(),
            "{name}: discrete detection found cloth-object contacts (end {at_end})"
        );
    }
}

/// A small cloth triangle whose tip passes through a large static obstacle face.
fn tip_through_obstacle() -> (Mesh, Vec<[f32; 3]>, Mesh) {
    let cloth = Mesh::new(
        vec![[0.2, 0.3, 0.4], [0.2, 0.3, 1.4], [1.2, 0.3, 1.4]],
        vec![[0, 1, 2]],
    );
    let mut end = cloth.positions.clone();
    end[0] = [0.2, 0.3, -0.4];
    let wall = Mesh::new(
        vec![[-1.0, -1.0, 0.0], [2.0, -1.0, 0.0], [-1.0, 2.0, 0.0]],
        vec![[0, 1, 2]],
    );
    (cloth, end, wall)
}

#[test]
fn tunneling_through_obstacles_is_found_by_ccd() {
    let h = 0.01;
    // The cloth's tip through a static wall: t = 0.5 at the face, 0.5 - h / 0.8 within h.
    let (cloth, end, wall) = tip_through_obstacle();
    let still = wall.positions.clone();
    let obstacles = [(&wall, &still[..])];
    no_discrete_contacts("tip", (&cloth, &end), &obstacles, h);
    let got = gpu_step((&cloth, &end), &obstacles, ccd_config(h));
    assert_eq!(got.vf_ccd_keys(), vec![[0, 0, 0]], "{got:?}");
    let t = got.vertex_face_ccd[0].t as f64;
    let want = 0.5 - h as f64 / 0.8;
    assert!(
        t <= want + T_LATE && t >= want - T_EARLY,
        "t {t}, want {want}"
    );
    check_no_miss(
        "tip",
        &got,
        &reference((&cloth, &end), &obstacles, h),
        T_EARLY,
    );

    // A ball (octahedron) shot down through a resting sheet: obstacle vertices through cloth
    // faces, edges through edges.
    let rest = sheet(4, 1.0, [0.0, 0.0, 0.0]);
    let ball = octahedron([0.53, 0.47, 0.5], 0.2);
    let ball_end = shift(&ball.positions, [0.0, 0.0, -1.0]);
    let obstacles = [(&ball, &ball_end[..])];
    let cloth = (&rest, &rest.positions[..]);
    no_discrete_contacts("ball", cloth, &obstacles, h);
    let got = gpu_step(cloth, &obstacles, ccd_config(h));
    assert!(
        !got.face_vertex_ccd.is_empty() && !got.edge_edge_ccd.is_empty(),
        "{got:?}"
    );
    let tally = check_no_miss("ball", &got, &reference(cloth, &obstacles, h), T_EARLY);
    eprintln!("ball through a sheet: {tally:?}");
    matches_mirror("ball", &got, &cpu_step(cloth, &obstacles, h));

    // A sheet dropped through a static ball: cloth vertices through obstacle faces.
    let drop = sheet(6, 1.0, [0.02, 0.01, 0.5]);
    let drop_end = shift(&drop.positions, [0.0, 0.0, -1.0]);
    let still = octahedron([0.5, 0.5, 0.0], 0.25);
    let at = still.positions.clone();
    let obstacles = [(&still, &at[..])];
    no_discrete_contacts("sheet", (&drop, &drop_end), &obstacles, h);
    let got = gpu_step((&drop, &drop_end), &obstacles, ccd_config(h));
    assert!(!got.vertex_face_ccd.is_empty(), "{got:?}");
    let tally = check_no_miss(
        "sheet",
        &got,
        &reference((&drop, &drop_end), &obstacles, h),
        T_EARLY,
    );
    eprintln!("sheet through a ball: {tally:?}");
}

#[test]
fn random_motions_of_cloth_and_obstacles_never_miss() {
    let mut hits = 0;
    for seed in 1..=5 {
        for h in [0.0, 0.02] {
            let (cloth, cloth_end) = random_soup(seed, 10, 0.6);
            let (a, a_end) = random_soup(seed + 100, 8, 0.6);
            let (b, b_end) = random_soup(seed + 200, 6, 0.3);
            let obstacles = [(&a, &a_end[..]), (&b, &b_end[..])];
            let step = (&cloth, &cloth_end[..]);
            let name = format!("soup {seed} h {h}");
            let got = gpu_step(step, &obstacles, ccd_config(h));
            let tally = check_no_miss(&name, &got, &reference(step, &obstacles, h), ANY_EARLIER);
            eprintln!("{name}: {tally:?}");
            hits += tally.hits;
            matches_mirror(&name, &got, &cpu_step(step, &obstacles, h));
        }
    }
    assert!(
        hits > 20,
        "random motions hit too rarely to test anything: {hits}"
    );
}

#[test]
fn no_motion_reports_the_discrete_contacts_at_t0() {
    // A sheet 0.03 over a resting octahedron's top, nothing moving, h = 0.05.
    let h = 0.05;
    let cloth = sheet(5, 1.0, [0.013, 0.021, 0.28]);
    let ball = octahedron([0.5, 0.5, 0.0], 0.25);
    let obstacles = [(&ball, &ball.positions[..])];
    let step = (&cloth, &cloth.positions[..]);
    let got = gpu_step(step, &obstacles, ccd_config(h));
    let tally = check_no_miss("no motion", &got, &reference(step, &obstacles, h), T_EARLY);
    assert!(tally.hits > 0);
    let times = got.vertex_face_ccd.iter().map(|c| c.t);
    let times = times.chain(got.face_vertex_ccd.iter().map(|c| c.t));
    assert!(times
        .chain(got.edge_edge_ccd.iter().map(|c| c.t))
        .all(|t| t == 0.0));
    // The impacts are the contacts within h.
    assert_eq!(got.vf_ccd_keys(), got.vf_keys());
    assert_eq!(got.fv_ccd_keys(), got.fv_keys());
    assert_eq!(got.ee_ccd_keys(), got.ee_keys());
    assert!(!got.fv_keys().is_empty());
}

#[test]
fn a_moving_obstacle_across_steps_is_refitted_on_its_swept_boxes() {
    // One detector, four steps of a ball falling onto, then through, a resting sheet: each
    // step's impacts equal a fresh detector's and the reference's.
    let g = gpu();
    let h = 0.01;
    let rest = sheet(4, 1.0, [0.0, 0.0, 0.0]);
    let ball = octahedron([0.53, 0.47, 1.3], 0.2);
    let mut det = Detector::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        &rest,
        ccd_config(h),
    )
    .unwrap();
    let id = det.add_obstacle(&g.queue, &ball).unwrap();
    det.set_obstacle_moving(id, true);
    let mut at = ball.positions.clone();
    let mut seen = Vec::new();
    for step in 0..4 {
        let next = shift(&at, [0.0, 0.0, -0.6]);
        det.write_obstacle_positions(&g.queue, id, &at).unwrap();
        det.write_obstacle_end_positions(&g.queue, id, &next)
            .unwrap();
        let got = pollster::block_on(det.detect(&g.device, &g.queue))
            .unwrap()
            .cloth_object;
        let start = Mesh::new(at.clone(), ball.triangles.clone());
        let obstacles = [(&start, &next[..])];
        let cloth = (&rest, &rest.positions[..]);
        let fresh = gpu_step(cloth, &obstacles, ccd_config(h));
        assert!(
            got.same_sets(&fresh),
            "step {step}: {got:?}\nfresh {fresh:?}"
        );
        check_no_miss(
            &format!("step {step}"),
            &got,
            &reference(cloth, &obstacles, h),
            T_EARLY,
        );
        seen.push(got.ccd_len());
        at = next;
    }
    // Above the sheet, its bottom through it, its top through it, below it.
    assert!(
        seen[0] == 0 && seen[1] > 0 && seen[2] > 0 && seen[3] == 0,
        "{seen:?}"
    );
}

#[test]
fn end_positions_need_ccd_and_a_host_obstacle() {
    let g = gpu();
    let (cloth, _, wall) = tip_through_obstacle();
    let mut off = Detector::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        &cloth,
        Config::new(0.01),
    )
    .unwrap();
    let id = off.add_obstacle(&g.queue, &wall).unwrap();
    let err = off.write_obstacle_end_positions(&g.queue, id, &wall.positions);
    assert!(matches!(err, Err(Error::BadPositionLayout(_))), "{err:?}");

    // An engine buffer's obstacle has no motion within the step, and says so.
    use wgpu::util::DeviceExt;
    let buffer = g
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: bytemuck::cast_slice(&wall.positions),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::VERTEX,
        });
    let mut on = Detector::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        &cloth,
        ccd_config(0.01),
    )
    .unwrap();
    let vb = VertexBuffer {
        buffer: &buffer,
        offset_bytes: 0,
        stride_bytes: 12,
        num_vertices: wall.num_vertices(),
    };
    let id = on
        .add_obstacle_vertex_buffer(&g.queue, vb, &wall.triangles)
        .unwrap();
    let err = on.write_obstacle_end_positions(&g.queue, id, &wall.positions);
    assert!(matches!(err, Err(Error::BadPositionLayout(_))), "{err:?}");
    // Static within the step, the cloth's tip still goes through it.
    let (_, end, _) = tip_through_obstacle();
    on.write_end_positions(&g.queue, &end).unwrap();
    let got = pollster::block_on(on.detect(&g.device, &g.queue))
        .unwrap()
        .cloth_object;
    assert_eq!(got.vf_ccd_keys(), vec![[0, 0, 0]]);
}

#[test]
fn impact_lists_overflow_with_exact_counts_and_regrow() {
    let h = 0.01;
    let drop = sheet(6, 1.0, [0.02, 0.01, 0.5]);
    let drop_end = shift(&drop.positions, [0.0, 0.0, -1.0]);
    let ball = octahedron([0.5, 0.5, 0.0], 0.25);
    let obstacles = [(&ball, &ball.positions[..])];
    let step = (&drop, &drop_end[..]);
    let want = gpu_step(step, &obstacles, ccd_config(h));
    assert!(want.ccd_len() > 4);
    let tiny = Config {
        capacities: Some(Capacities {
            cloth_object_ccd: 1,
            ..Capacities::for_triangles(drop.num_triangles() as u32)
        }),
        ..ccd_config(h)
    };
    let regrown = gpu_step(step, &obstacles, tiny);
    assert_eq!(regrown, want);
    let strict = Config {
        overflow: selvedge::OverflowPolicy::Error,
        ..tiny
    };
    let g = gpu();
    let mut det = Detector::new(&g.device, &g.queue, g.pipelines.clone(), &drop, strict).unwrap();
    det.write_end_positions(&g.queue, &drop_end).unwrap();
    det.add_obstacle(&g.queue, &ball).unwrap();
    let err = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap_err();
    let longest = want
        .vertex_face_ccd
        .len()
        .max(want.face_vertex_ccd.len())
        .max(want.edge_edge_ccd.len());
    let c = pollster::block_on(det.counts(&g.device)).unwrap();
    assert_eq!(c.cloth_object_ccd() as usize, longest, "{err}");
    assert!(matches!(err, Error::Overflow { .. }), "{err}");
}

#[test]
fn a_long_impact_segment_is_ordered_on_the_gpu_up_to_the_rank_limit() {
    // One cloth triangle dropped through m x m small static obstacle triangles: its
    // face-vertex impact segment holds all 3 m^2 obstacle vertices. m = 42: 5,292 records,
    // ranked on the GPU; m = 56: 9,408, past the rank limit (8,192), so copied complete and
    // unordered and sorted on the host. Both equal the CPU mirror.
    let g = gpu();
    let cloth = Mesh::new(
        vec![[-1.0, -1.0, 0.1], [3.0, -1.0, 0.1], [-1.0, 3.0, 0.1]],
        vec![[0, 1, 2]],
    );
    let end = shift(&cloth.positions, [0.0, 0.0, -0.2]);
    for (m, host_sorts) in [(42u32, 0), (56, 1)] {
        let soup = common::triangle_grid(m, 0.0);
        let mut det = Detector::new(
            &g.device,
            &g.queue,
            g.pipelines.clone(),
            &cloth,
            ccd_config(0.0),
        )
        .unwrap();
        det.write_end_positions(&g.queue, &end).unwrap();
        det.add_obstacle(&g.queue, &soup).unwrap();
        let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        let c = &found.cloth_object;
        assert_eq!(c.face_vertex_ccd.len(), 3 * (m * m) as usize, "m = {m}");
        assert!(c.is_canonical(), "m = {m}");
        assert_eq!(det.host_sorts(), host_sorts, "m = {m}: host sorts");
        let still = soup.positions.clone();
        matches_mirror(
            &format!("m = {m}"),
            c,
            &cpu_step((&cloth, &end), &[(&soup, &still[..])], 0.0),
        );
    }
}
