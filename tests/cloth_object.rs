//! Cloth–object contacts (issue 11, item 1): GPU == CPU mirror == f64 brute force outside the
//! borderline band (tests/oracle.rs's rule: a contact whose exact distance lies within
//! `validate::band` of h may go either way; every other one must match exactly), each contact
//! once, in canonical order; generated pairs and the real ipc-toolkit files.

mod common;

use common::{gpu, read};
use selvedge::cpu::brute_force;
use selvedge::cpu::cloth_object::CpuObstacle;
use selvedge::cpu::CpuPipeline;
use selvedge::low_level::sizes::TreeShape;
use selvedge::low_level::types::{Node, ObjectPair};
use selvedge::{
    Capacities, ClothObjectContacts, Config, Detector, Error, Mesh, ObstacleId, OverflowPolicy,
    Topology, VertexBuffer,
};
use selvedge_scenes as scene;

/// A UV sphere: `rings` latitude bands, `segments` longitude ones.
fn sphere(center: [f32; 3], r: f32, rings: u32, segments: u32) -> Mesh {
    let mut p = vec![[center[0], center[1], center[2] + r]];
    for i in 1..rings {
        let th = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..segments {
            let ph = std::f32::consts::TAU * j as f32 / segments as f32;
            p.push([
                center[0] + r * th.sin() * ph.cos(),
                center[1] + r * th.sin() * ph.sin(),
                center[2] + r * th.cos(),
            ]);
        }
    }
    p.push([center[0], center[1], center[2] - r]);
    let last = p.len() as u32 - 1;
    let at = |i: u32, j: u32| 1 + (i - 1) * segments + j % segments;
    let mut t = Vec::new();
    for j in 0..segments {
        t.push([0, at(1, j), at(1, j + 1)]);
        t.push([last, at(rings - 1, j + 1), at(rings - 1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segments {
            t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            t.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    Mesh::new(p, t)
}

/// An axis-aligned box from `lo` to `hi`, each face a 2x2 grid of quads.
fn cube(lo: [f32; 3], hi: [f32; 3]) -> Mesh {
    let mut mesh = Mesh::new(Vec::new(), Vec::new());
    for axis in 0..3 {
        for side in [0.0f32, 1.0] {
            let face = scene::grid_sheet(2, 2, 0.5);
            let base = mesh.positions.len() as u32;
            for q in &face.positions {
                let mut c = [0.0; 3];
                c[axis] = side;
                c[(axis + 1) % 3] = q[0];
                c[(axis + 2) % 3] = q[1];
                mesh.positions
                    .push(std::array::from_fn(|i| lo[i] + c[i] * (hi[i] - lo[i])));
            }
            mesh.triangles
                .extend(face.triangles.iter().map(|t| t.map(|v| v + base)));
        }
    }
    mesh
}

/// A sheet of 2 n^2 triangles, side 1, centred on (0, 0) at height z.
fn sheet(n: u32, z: f32) -> Mesh {
    let mut m = scene::grid_sheet(n, n, 1.0 / n as f32);
    for p in &mut m.positions {
        *p = [p[0] - 0.5, p[1] - 0.5, z];
    }
    m
}

fn moved(mesh: &Mesh, d: [f32; 3]) -> Vec<[f32; 3]> {
    mesh.positions
        .iter()
        .map(|p| [p[0] + d[0], p[1] + d[1], p[2] + d[2]])
        .collect()
}

fn with_obstacles(cloth: &Mesh, obstacles: &[&Mesh], config: Config) -> Detector {
    let g = gpu();
    let mut det = Detector::new(&g.device, &g.queue, g.pipelines.clone(), cloth, config).unwrap();
    for (i, o) in obstacles.iter().enumerate() {
        assert_eq!(det.add_obstacle(&g.queue, o).unwrap(), ObstacleId(i as u32));
    }
    det
}

fn cpu_cloth_object(cloth: &Mesh, obstacles: &[&Mesh], h: f32) -> ClothObjectContacts {
    let topo = Topology::new(cloth.num_vertices(), &cloth.triangles).unwrap();
    let cpu = CpuPipeline::new(&topo, &cloth.positions, true);
    let built: Vec<CpuObstacle> = obstacles
        .iter()
        .map(|o| {
            let t = Topology::new(o.num_vertices(), &o.triangles).unwrap();
            CpuObstacle::new(t, &o.positions, true)
        })
        .collect();
    let with: Vec<_> = built
        .iter()
        .zip(obstacles)
        .map(|(b, o)| (b, &o.positions[..]))
        .collect();
    cpu.cloth_object(&topo, &cloth.positions, &with, h).unwrap()
}

/// GPU (canonical, no duplicates) and CPU mirror, each exact against the brute force outside
/// the band, with few contacts in the band. Returns the GPU's contacts.
fn check_found(
    name: &str,
    gpu_found: &ClothObjectContacts,
    cloth: &Mesh,
    obstacles: &[&Mesh],
    h: f32,
) {
    assert!(gpu_found.is_canonical(), "{name}: GPU lists not canonical");
    let all: Vec<&Mesh> = std::iter::once(cloth)
        .chain(obstacles.iter().copied())
        .collect();
    let band = selvedge::validate::band(&all, h);
    let oracle = brute_force::cloth_object(cloth, obstacles, h as f64, band);
    let cpu = cpu_cloth_object(cloth, obstacles, h);
    assert!(cpu.is_canonical(), "{name}: CPU lists not canonical");
    for (who, found) in [("gpu", gpu_found), ("cpu", &cpu)] {
        let cmp = selvedge::validate::compare_cloth_object(found, &oracle, band);
        assert!(
            cmp.is_exact(),
            "{name} h={h} {who}: {} missing, {} extra (first: {:?} {:?})",
            cmp.missing.len(),
            cmp.extra.len(),
            cmp.missing.first(),
            cmp.extra.first()
        );
        assert!(
            cmp.borderline <= 2 + cmp.sure / 100,
            "{name} h={h}: {} borderline of {}",
            cmp.borderline,
            cmp.sure
        );
    }
    eprintln!(
        "{name}: h = {h}: {} VF, {} FV, {} EE; exact vs brute force (band {band:.1e})",
        gpu_found.vertex_face.len(),
        gpu_found.face_vertex.len(),
        gpu_found.edge_edge.len()
    );
}

fn check(name: &str, cloth: &Mesh, obstacles: &[&Mesh], h: f32) -> ClothObjectContacts {
    let g = gpu();
    let mut det = with_obstacles(cloth, obstacles, Config::new(h));
    let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    check_found(name, &found.cloth_object, cloth, obstacles, h);
    // Ordered by cloth_object_order on the GPU, not by the host fallback.
    assert_eq!(det.host_sorts(), 0, "{name}: host sort");
    found.cloth_object
}

#[test]
fn sheet_over_a_sphere_at_several_h() {
    let cloth = sheet(12, 0.0);
    let ball = sphere([0.05, -0.03, -0.41], 0.4, 10, 16);
    let mut last = 0;
    for h in [0.02, 0.05, 0.12] {
        let c = check("sheet over sphere", &cloth, &[&ball], h);
        assert!(c.len() > last, "h = {h}: more contacts at larger h");
        last = c.len();
    }
}

#[test]
fn cloth_object_records_read_back_in_chunks_equal_one_readback() {
    // Split past 1 KiB: every cloth–object list across chunks, converted one by one.
    let g = gpu();
    let (cloth, h) = (sheet(12, 0.0), 0.12);
    let ball = sphere([0.05, -0.03, -0.41], 0.4, 10, 16);
    let config = |chunked_readback| Config {
        chunked_readback,
        ..Config::new(h)
    };
    let want = pollster::block_on(
        with_obstacles(&cloth, &[&ball], config(None)).detect(&g.device, &g.queue),
    )
    .unwrap();
    let o = &want.cloth_object;
    assert!(o.vertex_face.len() > 50 && o.face_vertex.len() > 50 && o.edge_edge.len() > 50);
    let mut det = with_obstacles(&cloth, &[&ball], config(Some(1024)));
    let mut got = selvedge::Contacts::default();
    for frame in 0..2 {
        pollster::block_on(det.detect_into(&g.device, &g.queue, &mut got)).unwrap();
        assert_eq!(got, want, "frame {frame}");
        let chunks = det.last_detect_phases().readback_chunks;
        assert_eq!(chunks as usize, selvedge::READBACK_CHUNKS, "frame {frame}");
    }
}

#[test]
fn sheet_through_a_box() {
    // The sheet cuts the box: crossing edges, vertices near faces on both sides.
    let cloth = sheet(10, 0.013);
    // Box sides off the sheet's grid lines by amounts other than h (no distance is h exactly).
    let block = cube([-0.317, -0.251, -0.2], [0.263, 0.309, 0.2]);
    let c = check("sheet through box", &cloth, &[&block], 0.035);
    assert!(!c.vertex_face.is_empty() && !c.face_vertex.is_empty() && !c.edge_edge.is_empty());
}

/// The two-tree traversal's candidate pairs, GPU == CPU mirror exactly (the same f32 box
/// arithmetic on both sides), each (cloth triangle, obstacle triangle) once.
#[test]
fn traverse_pairs_gpu_equal_cpu() {
    let g = gpu();
    let h = 0.05;
    let cloth = sheet(10, 0.0);
    let ball = sphere([0.03, 0.0, -0.3], 0.3, 8, 12);
    let mut det = with_obstacles(&cloth, &[&ball], Config::new(h));
    pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let n = pollster::block_on(det.counts(&g.device))
        .unwrap()
        .cloth_object_pairs as usize;
    let pairs = det.cloth_object_buffers().pairs.clone();
    let mut gpu_pairs: Vec<ObjectPair> = common::read(&pairs, n);
    let topo = Topology::new(cloth.num_vertices(), &cloth.triangles).unwrap();
    let cpu = CpuPipeline::new(&topo, &cloth.positions, true);
    let (nodes, _) =
        selvedge::cpu::refit(&cloth.positions, &topo.triangles, &cpu.tree, &cpu.plan, h);
    let ot = Topology::new(ball.num_vertices(), &ball.triangles).unwrap();
    let o = CpuObstacle::new(ot, &ball.positions, true);
    let (onodes, _) =
        selvedge::cpu::refit(&ball.positions, &o.topology.triangles, &o.tree, &o.plan, h);
    let mut cpu_pairs = selvedge::cpu::cloth_object::traverse(
        &nodes,
        &topo.triangles,
        &cpu.owned,
        &onodes,
        &o.topology.triangles,
        &o.owned,
    );
    let key = |p: &ObjectPair| (p.tris[0], p.tris[1]);
    gpu_pairs.sort_by_key(key);
    cpu_pairs.sort_by_key(key);
    assert!(n > 0);
    assert!(
        gpu_pairs == cpu_pairs,
        "GPU and CPU cloth_object pairs differ"
    );
    assert!(
        gpu_pairs.windows(2).all(|w| key(&w[0]) < key(&w[1])),
        "a pair twice"
    );
}

#[test]
fn two_obstacles_each_by_id() {
    let cloth = sheet(10, 0.0);
    let ball = sphere([-0.2, 0.0, -0.25], 0.24, 8, 12);
    let block = cube([0.1, -0.2, -0.3], [0.4, 0.2, 0.01]);
    let c = check("two obstacles", &cloth, &[&ball, &block], 0.04);
    for id in [0, 1] {
        assert!(
            c.vertex_face.iter().any(|x| x.obstacle == id),
            "obstacle {id}"
        );
    }
}

#[test]
fn a_moving_obstacle_is_refitted_every_frame() {
    let g = gpu();
    let h = 0.04;
    let cloth = sheet(10, 0.0);
    let ball = sphere([0.0, 0.0, -0.6], 0.3, 8, 12);
    let mut det = with_obstacles(&cloth, &[&ball], Config::new(h));
    let mut counts = Vec::new();
    for frame in 0..4 {
        let d = [0.01 * frame as f32, 0.0, 0.15 * frame as f32];
        let at = Mesh::new(moved(&ball, d), ball.triangles.clone());
        det.write_obstacle_positions(&g.queue, ObstacleId(0), &at.positions)
            .unwrap();
        let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        check_found(
            &format!("moving frame {frame}"),
            &found.cloth_object,
            &cloth,
            &[&at],
            h,
        );
        counts.push(found.cloth_object.len());
    }
    // Far below the sheet (top at -0.3, then -0.15), then touching it, then through it.
    assert_eq!(counts[0], 0, "{counts:?}");
    assert!(counts[2] > 0 && counts[3] > 0, "{counts:?}");
}

#[test]
fn a_coarse_cloth_on_a_fine_obstacle_is_ordered_on_the_gpu_up_to_the_rank_limit() {
    // One cloth triangle 0.01 above m x m small separate obstacle triangles: its face-vertex
    // segment holds all 3 m^2 obstacle vertices. m = 42: 5,292 records, ranked on the GPU;
    // m = 56: 9,408, past the rank limit (8,192), so copied complete and unordered and sorted
    // on the host. Both equal the CPU mirror, and the brute force outside the band.
    let g = gpu();
    let h = 0.02;
    let cloth = Mesh::new(
        vec![[-1.0, -1.0, 0.0], [3.0, -1.0, 0.0], [-1.0, 3.0, 0.0]],
        vec![[0, 1, 2]],
    );
    for (m, host_sorts) in [(42u32, 0), (56, 1)] {
        let soup = common::triangle_grid(m, -0.01);
        let mut det = with_obstacles(&cloth, &[&soup], Config::new(h));
        let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        let c = &found.cloth_object;
        assert_eq!(c.face_vertex.len(), 3 * (m * m) as usize, "m = {m}");
        assert_eq!(det.host_sorts(), host_sorts, "m = {m}: host sorts");
        check_found(&format!("m = {m}"), c, &cloth, &[&soup], h);
        assert_eq!(*c, cpu_cloth_object(&cloth, &[&soup], h), "m = {m}");
    }
}

/// The obstacle's tree nodes as the GPU holds them.
fn obstacle_nodes(det: &Detector, id: ObstacleId, mesh: &Mesh) -> Vec<Node> {
    let n = TreeShape::new(mesh.num_triangles() as u32).nodes as usize;
    read(&det.obstacle_tree_buffers(id).nodes, n)
}

#[test]
fn a_deformed_obstacle_is_rebuilt_on_request_and_with_the_cloth() {
    // A ball stretched into a spindle along another axis: refitting keeps the ball's tree (the
    // node boxes grow, the order of the leaves stays), a rebuild gives the spindle its own, the
    // one a newly added obstacle gets, bit for bit, and the contacts either way are exact.
    let g = gpu();
    let h = 0.04;
    let cloth = sheet(10, 0.0);
    let ball = sphere([0.0, 0.0, -0.25], 0.3, 8, 12);
    let spindle = Mesh::new(
        ball.positions
            .iter()
            .map(|p| [p[0] * 0.2, p[1] * 0.2, (p[2] + 0.25) * 3.0 - 0.25])
            .collect(),
        ball.triangles.clone(),
    );
    let id = ObstacleId(0);
    let fresh = |mesh: &Mesh| {
        let mut det = with_obstacles(&cloth, &[mesh], Config::new(h));
        let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        (obstacle_nodes(&det, id, mesh), found.cloth_object)
    };
    let (ball_tree, _) = fresh(&ball);
    let (spindle_tree, spindle_contacts) = fresh(&spindle);
    assert_ne!(
        ball_tree, spindle_tree,
        "the deformation must change the tree"
    );
    let mut det = with_obstacles(&cloth, &[&ball], Config::new(h));
    pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(obstacle_nodes(&det, id, &ball) == ball_tree);

    det.write_obstacle_positions(&g.queue, id, &spindle.positions)
        .unwrap();
    let refitted = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    check_found("refitted", &refitted.cloth_object, &cloth, &[&spindle], h);
    assert!(!refitted.cloth_object.is_empty());
    assert!(
        obstacle_nodes(&det, id, &spindle) != spindle_tree,
        "refit only"
    );

    det.rebuild_obstacle(id);
    let rebuilt = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(
        obstacle_nodes(&det, id, &spindle) == spindle_tree,
        "rebuilt on request"
    );
    assert_eq!(rebuilt.cloth_object, spindle_contacts);
    assert_eq!(refitted.cloth_object, spindle_contacts);

    // Back to the ball, then the cloth's rebuild: the moved obstacle is rebuilt with it.
    det.write_obstacle_positions(&g.queue, id, &ball.positions)
        .unwrap();
    det.request_rebuild();
    pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(
        obstacle_nodes(&det, id, &ball) == ball_tree,
        "rebuilt with the cloth"
    );
}

/// vec4 positions, as an engine lays them out.
fn words(p: &[[f32; 3]]) -> Vec<f32> {
    p.iter().flat_map(|q| [q[0], q[1], q[2], 1.0]).collect()
}

/// An engine's storage buffer holding these words.
fn engine_buffer(words: &[f32]) -> wgpu::Buffer {
    let g = gpu();
    let buffer = g.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("engine obstacle"),
        size: 4 * words.len() as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    g.queue
        .write_buffer(&buffer, 0, bytemuck::cast_slice(words));
    buffer
}

#[test]
fn an_engine_buffer_obstacle_marked_moving() {
    let g = gpu();
    let h = 0.05;
    let cloth = sheet(8, 0.0);
    let ball = sphere([0.0, 0.0, -0.8], 0.3, 8, 12);
    let buffer = engine_buffer(&words(&ball.positions));
    let mut det = with_obstacles(&cloth, &[], Config::new(h));
    let vb = VertexBuffer {
        buffer: &buffer,
        offset_bytes: 0,
        stride_bytes: 16,
        num_vertices: ball.num_vertices(),
    };
    let id = det
        .add_obstacle_vertex_buffer(&g.queue, vb, &ball.triangles)
        .unwrap();
    let far = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(far.cloth_object.is_empty());
    det.set_obstacle_moving(id, true);
    let near = moved(&ball, [0.0, 0.0, 0.52]);
    g.queue
        .write_buffer(&buffer, 0, bytemuck::cast_slice(&words(&near)));
    let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let at = Mesh::new(near, ball.triangles.clone());
    check_found("engine obstacle", &found.cloth_object, &cloth, &[&at], h);
    assert!(!found.cloth_object.is_empty());
    let b = det.obstacle_buffers(id);
    assert_eq!((b.offset_words, b.stride_words), (0, 4));
    assert_eq!(b.num_triangles as usize, ball.num_triangles());
    // A NaN in the engine's buffer is found by the obstacle's refit and reported.
    let mut bad = words(&at.positions);
    bad[4] = f32::NAN;
    g.queue.write_buffer(&buffer, 0, bytemuck::cast_slice(&bad));
    match pollster::block_on(det.detect(&g.device, &g.queue)) {
        Err(Error::NonFiniteOnGpu) => {}
        other => panic!("expected NonFiniteOnGpu, got {other:?}"),
    }
}

/// A static engine-buffer obstacle holding a NaN before the first detect: its tree is built in
/// the same submission as the frame, and the refit that meets the NaN must run after the
/// frame clears the counters (a refit in the build had its flag wiped: contacts silently lost).
#[test]
fn a_nan_in_a_static_engine_obstacle_is_reported_on_the_building_frame() {
    let g = gpu();
    let cloth = sheet(8, 0.0);
    let ball = sphere([0.0, 0.0, -0.25], 0.3, 8, 12);
    let mut bad = words(&ball.positions);
    bad[4] = f32::NAN;
    let buffer = engine_buffer(&bad);
    let mut det = with_obstacles(&cloth, &[], Config::new(0.05));
    let vb = VertexBuffer {
        buffer: &buffer,
        offset_bytes: 0,
        stride_bytes: 16,
        num_vertices: ball.num_vertices(),
    };
    det.add_obstacle_vertex_buffer(&g.queue, vb, &ball.triangles)
        .unwrap();
    match pollster::block_on(det.detect(&g.device, &g.queue)) {
        Err(Error::NonFiniteOnGpu) => {}
        other => panic!("expected NonFiniteOnGpu, got {other:?}"),
    }
}

/// Host obstacle positions are checked as the cloth's are: typed errors, no panic, nothing
/// written.
#[test]
fn bad_obstacle_positions_are_typed_errors() {
    let g = gpu();
    let cloth = sheet(8, 0.0);
    let ball = sphere([0.0, 0.0, -0.8], 0.3, 8, 12);
    let mut det = with_obstacles(&cloth, &[&ball], Config::new(0.05));
    let id = ObstacleId(0);
    let before = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(matches!(
        det.write_obstacle_positions(&g.queue, id, &ball.positions[1..]),
        Err(Error::PositionCount { .. })
    ));
    let mut nan = ball.positions.clone();
    nan[3][2] = f32::NAN;
    assert!(matches!(
        det.write_obstacle_positions(&g.queue, id, &nan),
        Err(Error::NonFinitePosition { vertex: 3, .. })
    ));
    let after = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert_eq!(before.cloth_object, after.cloth_object);
}

#[test]
fn tiny_capacities_regrow_to_the_same_set_or_report_the_exact_count() {
    let g = gpu();
    let h = 0.05;
    let cloth = sheet(10, 0.0);
    let ball = sphere([0.0, 0.0, -0.32], 0.3, 8, 12);
    let want = check("regrow reference", &cloth, &[&ball], h);
    let tiny = Capacities {
        pairs: 1,
        vertex_face: 1,
        edge_edge: 1,
        cloth_object_pairs: 1,
        cloth_object_vf: 1,
        cloth_object_fv: 1,
        cloth_object_ee: 1,
        ccd: 0,
        cloth_object_ccd: 0,
    };
    let config = Config {
        capacities: Some(tiny),
        ..Config::new(h)
    };
    let mut det = with_obstacles(&cloth, &[&ball], config);
    let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(found.cloth_object.same_sets(&want));
    let caps = det.capacities();
    assert!(caps.cloth_object_pairs > 1 && caps.cloth_object_vf as usize >= want.vertex_face.len());

    // OverflowPolicy::Error: the exact count of the list that overflowed.
    let roomy = Capacities {
        cloth_object_vf: 1,
        cloth_object_fv: 1 << 12,
        cloth_object_ee: 1 << 12,
        ..Capacities::for_triangles(1 << 12)
    };
    let config = Config {
        capacities: Some(roomy),
        overflow: OverflowPolicy::Error,
        ..Config::new(h)
    };
    let mut det = with_obstacles(&cloth, &[&ball], config);
    match pollster::block_on(det.detect(&g.device, &g.queue)) {
        Err(Error::Overflow {
            needed, capacity, ..
        }) => {
            assert_eq!(capacity, 1);
            assert_eq!(needed as usize, want.vertex_face.len());
        }
        other => panic!("expected an overflow, got {other:?}"),
    }
}

#[test]
fn zero_obstacles_leave_the_self_contacts_unchanged() {
    let g = gpu();
    let mesh = scene::folded_cloth(600, 2);
    let h = scene::median_edge_length(&mesh);
    let mut plain = with_obstacles(&mesh, &[], Config::new(h));
    let bytes = plain.gpu_bytes();
    let a = pollster::block_on(plain.detect(&g.device, &g.queue)).unwrap();
    assert!(a.cloth_object.is_empty());
    // An obstacle far away adds its own lists and nothing to the self contacts.
    let far = sphere([100.0, 0.0, 0.0], 1.0, 6, 8);
    let mut with = with_obstacles(&mesh, &[&far], Config::new(h));
    assert!(with.gpu_bytes() > bytes);
    let b = pollster::block_on(with.detect(&g.device, &g.queue)).unwrap();
    assert!(a.same_sets(&b) && b.cloth_object.is_empty());
    assert!(!a.vertex_face.is_empty());
    // An obstacle added after the cloth's tree is built: the next frame builds its tree.
    let p = mesh.positions[0];
    let near = sphere([p[0], p[1], p[2] - 0.2 * h], 2.0 * h, 6, 8);
    plain.add_obstacle(&g.queue, &near).unwrap();
    let c = pollster::block_on(plain.detect(&g.device, &g.queue)).unwrap();
    assert!(a.vertex_face == c.vertex_face && a.edge_edge == c.edge_edge);
    check_found("added late", &c.cloth_object, &mesh, &[&near], h);
    assert!(!c.cloth_object.is_empty());
}

fn external(path: &str) -> Mesh {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/external/ipc-toolkit-tests-data")
        .join(path);
    selvedge_scenes::mesh_io::load_mesh(&p)
        .unwrap_or_else(|e| panic!("loading {}: {e}", p.display()))
        .mesh
}

/// The mesh's connected components (by shared vertices), each re-indexed, in order of their
/// lowest vertex.
fn components(mesh: &Mesh) -> Vec<Mesh> {
    let mut parent: Vec<usize> = (0..mesh.num_vertices()).collect();
    fn root(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for t in &mesh.triangles {
        for s in 1..3 {
            let (a, b) = (
                root(&mut parent, t[0] as usize),
                root(&mut parent, t[s] as usize),
            );
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut out: Vec<(usize, Mesh, Vec<u32>)> = Vec::new();
    for t in &mesh.triangles {
        let r = root(&mut parent, t[0] as usize);
        let i = match out.iter().position(|c| c.0 == r) {
            Some(i) => i,
            None => {
                out.push((
                    r,
                    Mesh::new(Vec::new(), Vec::new()),
                    vec![u32::MAX; mesh.num_vertices()],
                ));
                out.len() - 1
            }
        };
        let (_, m, map) = &mut out[i];
        let t = t.map(|v| {
            if map[v as usize] == u32::MAX {
                map[v as usize] = m.positions.len() as u32;
                m.positions.push(mesh.positions[v as usize]);
            }
            map[v as usize]
        });
        m.triangles.push(t);
    }
    out.sort_by_key(|c| c.0);
    out.into_iter().map(|c| c.1).collect()
}

#[test]
fn two_cubes_close_one_cloth_one_obstacle() {
    let both = external("two-cubes-close.ply");
    let parts = components(&both);
    assert_eq!(parts.len(), 2, "two cubes");
    let h = scene::median_edge_length(&both) * 0.5;
    let c = check("two-cubes-close", &parts[0], &[&parts[1]], h);
    assert!(!c.is_empty(), "the cubes are close: contacts at h = {h}");
}

#[test]
fn bunny_obstacle_under_a_sheet() {
    let bunny = external("bunny.ply");
    let (lo, hi) = bunny
        .positions
        .iter()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            (
                std::array::from_fn(|i| lo[i].min(p[i])),
                std::array::from_fn(|i| hi[i].max(p[i])),
            )
        });
    // A sheet across the bunny's middle (along the longest horizontal extent), cutting it.
    let size = (0..3).map(|i| hi[i] - lo[i]).fold(0.0, f32::max);
    let mut cloth = scene::grid_sheet(16, 16, 1.2 * size / 16.0);
    let mid: [f32; 3] = std::array::from_fn(|i| 0.5 * (lo[i] + hi[i]));
    for p in &mut cloth.positions {
        *p = [
            p[0] + mid[0] - 0.6 * size,
            mid[1] + 0.013 * size,
            p[1] + mid[2] - 0.6 * size,
        ];
    }
    let h = scene::median_edge_length(&bunny) * 0.5;
    let c = check("bunny under a sheet", &cloth, &[&bunny], h);
    assert!(!c.edge_edge.is_empty(), "the sheet cuts the bunny");
}
