//! The cloth model on lavapipe: one step GPU vs the CPU mirror, determinism, a short drape that
//! stays penetration-free with the GPU's contacts equal to the CPU path's, a snapshot of a small
//! scene's per-frame counts, and a rendered picture.

mod common;

use selvedge_cloth::model::{anchor_state, initial_state};
use selvedge_cloth::render::{view_proj, Renderer};
use selvedge_cloth::{cpu, Iterations, Run, Scene};

fn run_of(name: &str, triangles: usize) -> Run {
    run_with(Scene::new(name, triangles, 1).unwrap())
}

fn run_with(scene: Scene) -> Run {
    let g = common::gpu();
    Run::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        scene,
        Iterations::default(),
        false,
    )
    .unwrap()
}

fn steps(run: &mut Run, n: u32) {
    let g = common::gpu();
    for _ in 0..n {
        pollster::block_on(run.step(&g.device, &g.queue)).unwrap();
    }
}

#[test]
fn one_step_gpu_equals_the_cpu_mirror() {
    let g = common::gpu();
    // The fold scene is in dense self-contact after 60 steps. Its ground acts through the
    // analytic `shapes` stage here (the cloth-object passes have their own test, objects.rs).
    let scene = Scene {
        analytic: true,
        ..Scene::new("fold", 800, 1).unwrap()
    };
    let mut run = run_with(scene);
    steps(&mut run, 60);
    let pos0 = pollster::block_on(run.cloth.read_positions(&g.device, &g.queue)).unwrap();
    let prev0 = pollster::block_on(run.cloth.read_prev(&g.device, &g.queue)).unwrap();
    let params = run.scene.params_at(run.step);
    steps(&mut run, 1);
    let gpu = pollster::block_on(run.cloth.read_positions(&g.device, &g.queue)).unwrap();
    let contacts = pollster::block_on(run.contacts(&g.device, &g.queue)).unwrap();
    let touched = pollster::block_on(run.cloth.read_touched(&g.device, &g.queue)).unwrap();

    let (mut pos, mut prev) = (pos0, prev0);
    let it = run.cloth.iterations;
    let anchor = anchor_state(&run.scene);
    cpu::predict(
        &params,
        &run.cloth.coloured,
        it.stretch,
        &mut pos,
        &mut prev,
        &anchor,
    );
    let p = selvedge_cloth::params::StepParams {
        cap_vf: u32::MAX,
        cap_ee: u32::MAX,
        ..params
    };
    let cpu_touched = cpu::resolve(
        &p,
        it.respond,
        &mut pos,
        &prev,
        &run.scene.mesh.triangles,
        &contacts,
    );
    let moved = touched.iter().filter(|&&t| t != 0).count();
    eprintln!(
        "step {}: {} VF, {} EE records; {moved} vertices moved by contacts",
        run.step,
        contacts.vertex_face.len(),
        contacts.edge_edge.len()
    );
    assert!(
        moved > 50,
        "the step must exercise the response ({moved} vertices)"
    );
    assert_eq!(touched, cpu_touched, "same vertices moved by contacts");
    let worst = gpu
        .iter()
        .zip(&pos)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0f32, f32::max);
    eprintln!(
        "largest GPU - CPU coordinate difference after one step: {worst:e} (h = {})",
        run.scene.h
    );
    // f32 rounding (fused multiply-adds, sqrt) only: far below the contact distance.
    assert!(worst <= 1e-5, "GPU and CPU mirror differ by {worst}");
}

#[test]
fn runs_repeat_bit_for_bit() {
    let g = common::gpu();
    let state = || {
        let mut run = run_of("fold", 800);
        steps(&mut run, 40);
        pollster::block_on(run.cloth.read_positions(&g.device, &g.queue)).unwrap()
    };
    let (a, b) = (state(), state());
    assert_ne!(a, initial_state(&Scene::new("fold", 800, 1).unwrap()));
    assert!(a
        .iter()
        .zip(&b)
        .all(|(x, y)| x.map(f32::to_bits) == y.map(f32::to_bits)));
}

#[test]
fn a_short_drape_stays_penetration_free_and_its_contacts_equal_the_cpu_paths() {
    let g = common::gpu();
    let mut run = run_of("drape", 2244);
    let mut contacts = 0;
    for _ in 0..30 {
        let s = pollster::block_on(run.frame(&g.device, &g.queue)).unwrap();
        assert_eq!(
            (s.penetrations, s.obstacle_penetrations),
            (0, 0),
            "frame {}",
            s.frame
        );
        contacts = s.contacts();
    }
    // Frame N's contact set: the GPU's (`detect` on the GPU positions) vs the CPU path's.
    let positions = pollster::block_on(run.positions(&g.device, &g.queue)).unwrap();
    let found = pollster::block_on(run.cloth.detector.detect(&g.device, &g.queue)).unwrap();
    let expected = run.cpu_contacts(&positions).unwrap();
    let expected_objects = &expected.cloth_object;
    let o = &found.cloth_object;
    eprintln!(
        "drape 2244, frame 30: {contacts} contacts at the last step; now {} VF, {} EE self, {} VF {} FV {} EE cloth-object",
        found.vertex_face.len(),
        found.edge_edge.len(),
        o.vertex_face.len(),
        o.face_vertex.len(),
        o.edge_edge.len()
    );
    assert!(
        found.vertex_face.len() + found.edge_edge.len() > 0,
        "the cloth must be in self-contact"
    );
    assert!(
        !o.vertex_face.is_empty() && !o.face_vertex.is_empty(),
        "and in contact with the sphere"
    );
    assert_eq!(found.vf_keys(), expected.vf_keys());
    assert_eq!(found.ee_keys(), expected.ee_keys());
    assert_eq!(o.vf_keys(), expected_objects.vf_keys());
    assert_eq!(o.fv_keys(), expected_objects.fv_keys());
    assert_eq!(o.ee_keys(), expected_objects.ee_keys());
}

#[test]
fn per_frame_counts_of_a_small_fold() {
    let g = common::gpu();
    let mut run = run_of("fold", 200);
    let mut rows = Vec::new();
    for _ in 0..12 {
        let s = pollster::block_on(run.frame(&g.device, &g.queue)).unwrap();
        rows.push(format!(
            "frame {:>2}: self {:>4} VF {:>4} EE, cloth-object {:>3} VF {:>3} FV {:>3} EE, penetrations {}",
            s.frame,
            s.vertex_face,
            s.edge_edge,
            s.object_vf,
            s.object_fv,
            s.object_ee,
            s.penetrations + s.obstacle_penetrations
        ));
    }
    insta::assert_snapshot!(rows.join("\n"));
}

#[test]
fn the_picture_shows_the_cloth_where_it_projects() {
    let g = common::gpu();
    let run = run_of("drape", 800);
    let mut r = Renderer::new(&g.device, 128, 96);
    r.set_obstacle(&g.device, &run.scene.obstacle_mesh(0));
    let c = &run.cloth;
    let (eye, target) = (run.scene.eye, run.scene.target);
    let im = pollster::block_on(r.render(
        &g.device,
        &g.queue,
        &c.positions,
        &c.touched,
        &c.triangles,
        c.num_tris,
        eye,
        target,
    ))
    .unwrap();
    assert_eq!(
        (im.width, im.height, im.rgba.len()),
        (128, 96, 128 * 96 * 4)
    );
    let background = im.pixel(0, 0);
    // The cloth's top side is blue: b well above r. Check interior cloth vertices.
    let vp = view_proj(eye, target, 128.0 / 96.0);
    let m = &run.scene.mesh;
    let mut hits = 0;
    // The vertices nearest to a few points well inside the (still flat) cloth.
    let nearest = |x: f32, z: f32| {
        (0..m.positions.len())
            .min_by(|&a, &b| {
                let d =
                    |i: usize| (m.positions[i][0] - x).powi(2) + (m.positions[i][2] - z).powi(2);
                d(a).total_cmp(&d(b))
            })
            .unwrap()
    };
    let samples = [
        nearest(0.0, 0.0),
        nearest(0.25, 0.2),
        nearest(-0.25, -0.2),
        nearest(0.2, -0.25),
    ];
    for &i in &samples {
        let p = vp * glam::Vec3::from(m.positions[i]).extend(1.0);
        let (x, y) = (
            (p.x / p.w * 0.5 + 0.5) * 128.0,
            (0.5 - p.y / p.w * 0.5) * 96.0,
        );
        let px = im.pixel(x as u32, y as u32);
        eprintln!("vertex {i} -> pixel ({x:.0}, {y:.0}) = {px:?}");
        hits += usize::from(px != background && i32::from(px[2]) > i32::from(px[0]) + 40);
    }
    assert_eq!(hits, samples.len(), "cloth pixels where the cloth projects");
    let non_background = im.rgba.chunks(4).filter(|p| *p != background).count();
    assert!(
        non_background > 128 * 96 / 10,
        "the picture is not empty ({non_background} pixels)"
    );
    let png = selvedge_cloth::png::encode(&im);
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}
