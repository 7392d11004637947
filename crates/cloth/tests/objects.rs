//! The cloth-object response against the obstacle API's record layouts, before the detector
//! reports those lists: hand-made records (a face under a vertex, a vertex over a face, an edge
//! under an edge) go through the GPU's respond_ovf / respond_ofv / respond_oee + apply and
//! through the CPU mirror; both must agree, and each contact must end h apart.

mod common;

use glam::Vec3;
use selvedge_cloth::cpu;
use selvedge_cloth::model::initial_state;
use selvedge_cloth::objects::{
    self, GpuObstacleEdgeEdge, GpuObstacleFaceVertex, GpuObstacleVertexFace, ObjectContacts,
    ObjectLists,
};
use selvedge_cloth::{Cloth, Iterations, Scene};
use wgpu::util::DeviceExt;

fn buffer(d: &wgpu::Device, bytes: &[u8]) -> wgpu::Buffer {
    d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("test"),
        contents: bytes,
        usage: wgpu::BufferUsages::STORAGE,
    })
}

#[test]
fn object_contacts_push_the_cloth_to_h_on_gpu_and_cpu_alike() {
    let g = common::gpu();
    let scene = Scene::new("drape", 200, 1).unwrap();
    let it = Iterations::default();
    let mut cloth = Cloth::new(&g.device, &g.queue, g.pipelines.clone(), &scene, it).unwrap();
    let h = scene.h;
    let m = &scene.mesh;
    let p = |i: u32| Vec3::from(m.positions[i as usize]);
    // A vertex, a face and an edge far apart in the middle of the flat cloth.
    let v = m.triangles[44][0];
    let face = 74u32;
    let t = m.triangles[face as usize];
    let [ea, eb] = [
        m.triangles[148][0].min(m.triangles[148][1]),
        m.triangles[148][0].max(m.triangles[148][1]),
    ];
    let y = Vec3::Y;
    let below = p(v) - 0.5 * h * y;
    let centroid = (p(t[0]) + p(t[1]) + p(t[2])) / 3.0;
    let mid = 0.5 * (p(ea) + p(eb));
    let across = (p(eb) - p(ea)).cross(y).normalize() * 0.1;
    let obstacle: Vec<[f32; 3]> = [
        below + Vec3::new(-0.1, 0.0, -0.1),
        below + Vec3::new(0.1, 0.0, -0.1),
        below + Vec3::new(0.0, 0.0, 0.1),
        centroid + 0.3 * h * y,
        mid - 0.4 * h * y - across,
        mid - 0.4 * h * y + across,
    ]
    .map(|q| q.to_array())
    .to_vec();
    let obstacle_tris = vec![[0u32, 1, 2]];
    let third = 1.0 / 3.0;
    let lists = ObjectContacts {
        vertex_face: vec![GpuObstacleVertexFace {
            v,
            obstacle: 0,
            f: 0,
            dist: 0.5 * h,
            bary: [0.25, 0.25, 0.5],
            _pad: 0,
        }],
        face_vertex: vec![GpuObstacleFaceVertex {
            f: face,
            obstacle: 0,
            v: 3,
            dist: 0.3 * h,
            bary: [third; 3],
            _pad: 0,
        }],
        edge_edge: vec![GpuObstacleEdgeEdge {
            a: [ea, eb],
            obstacle: 0,
            b: [4, 5],
            dist: 0.4 * h,
            s: 0.5,
            t: 0.5,
        }],
    };
    let mut counters = [0u32; 8];
    counters[objects::C_OVF] = 1;
    counters[objects::C_OFV] = 1;
    counters[objects::C_OEE] = 1;
    let d = &g.device;
    let bufs = [
        buffer(d, bytemuck::cast_slice(&counters)),
        buffer(d, bytemuck::cast_slice(&lists.vertex_face)),
        buffer(d, bytemuck::cast_slice(&lists.face_vertex)),
        buffer(d, bytemuck::cast_slice(&lists.edge_edge)),
        buffer(d, bytemuck::cast_slice(&obstacle)),
        buffer(d, bytemuck::cast_slice(&obstacle_tris)),
    ];
    cloth.set_object_lists(ObjectLists {
        counters: &bufs[0],
        vertex_face: &bufs[1],
        face_vertex: &bufs[2],
        edge_edge: &bufs[3],
        capacities: [1, 1, 1],
        positions: &bufs[4],
        offset_words: 0,
        stride_words: 3,
        triangles: &bufs[5],
    });
    let params = scene.params_at(0);
    cloth.write_params(&g.queue, &params);
    let mut encoder = d.create_command_encoder(&Default::default());
    cloth.record_respond(&mut encoder, None);
    g.queue.submit([encoder.finish()]);
    let gpu = pollster::block_on(cloth.read_positions(d, &g.queue)).unwrap();

    let state = initial_state(&scene);
    let (mut pos, prev) = (state.clone(), state);
    let mut touched = vec![0; pos.len()];
    // The GPU's rounds: every contact `respond` times, then the obstacles' alone.
    for _ in 0..it.respond + 1 {
        let mut accum = vec![0i32; 4 * pos.len()];
        objects::respond_objects(
            &params,
            &pos,
            &prev,
            &m.triangles,
            &lists,
            (&obstacle, &obstacle_tris),
            &mut accum,
        );
        cpu::apply(&params, &mut pos, &prev, &accum, &mut touched);
    }
    let worst = gpu
        .iter()
        .zip(&pos)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0f32, f32::max);
    assert!(worst <= 1e-6, "GPU and CPU mirror differ by {worst}");
    let at = |i: u32| Vec3::new(gpu[i as usize][0], gpu[i as usize][1], gpu[i as usize][2]);
    // The vertex is h above the obstacle face; the face h below the obstacle vertex; the edge
    // h above the obstacle edge (all three only moved along y).
    let gaps = [
        at(v).y - below.y,
        obstacle[3][1] - (at(t[0]).y + at(t[1]).y + at(t[2]).y) / 3.0,
        0.5 * (at(ea).y + at(eb).y) - obstacle[4][1],
    ];
    eprintln!("gaps after the response, in h: {:?}", gaps.map(|x| x / h));
    for gap in gaps {
        assert!((gap - h).abs() <= 1e-3 * h, "gap {gap} vs h {h}");
    }
    assert_eq!(touched.iter().filter(|&&t| t != 0).count(), 1 + 3 + 2);
}
