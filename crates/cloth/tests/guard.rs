//! The model's CCD guard (`Scene::ccd`) on lavapipe: one fast step that tunnels a sheet into
//! another without it (the failure mode: intersecting triangles after the step) and stops short
//! of the impact with it; and a drape that never meets an impact runs bit for bit as without.

mod common;

use selvedge::Mesh;
use selvedge_cloth::model::initial_state;
use selvedge_cloth::penetration;
use selvedge_cloth::{Cloth, Iterations, Run, Scene};

/// An n x n grid of side 1 at height z, shifted by (dx, dy), its indices from `first`.
fn sheet(n: u32, z: f32, (dx, dy): (f32, f32), first: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let cell = 1.0 / n as f32;
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            p.push([dx + i as f32 * cell, dy + j as f32 * cell, z]);
        }
    }
    let id = |i: u32, j: u32| first + j * (n + 1) + i;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (p, t)
}

/// Two sheets 0.05 apart as one cloth, nothing pinned and no obstacles.
fn two_sheets(ccd: bool) -> Scene {
    let (mut p, mut t) = sheet(8, 0.0, (0.0, 0.0), 0);
    let (q, u) = sheet(8, 0.05, (0.013, 0.021), p.len() as u32);
    p.extend(q);
    t.extend(u);
    let mesh = Mesh::new(p.clone(), t);
    let base = Scene::new("drape", 200, 1).unwrap();
    Scene {
        pin_group: vec![0; p.len()],
        rest: p,
        mesh,
        h: 0.01,
        sphere: None,
        ground: None,
        walls: None,
        twist: None,
        ccd,
        ..base
    }
}

/// One step in which the upper sheet tilts down through the lower one (its far edge drops
/// 0.12, its near edge 0.02), from the same state each time it is called on `cloth`: the
/// penetrating triangle pairs after it and the upper sheet's lowest height.
fn fast_step(cloth: &mut Cloth, scene: &Scene) -> (usize, f32) {
    let g = common::gpu();
    let x0 = initial_state(scene);
    let half = x0.len() / 2;
    let prev: Vec<[f32; 4]> = x0
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let drop = if i > half { 0.02 + 0.1 * x[0] } else { 0.0 };
            [x[0], x[1], x[2] + drop, x[3]]
        })
        .collect();
    cloth.write_state(&g.queue, &x0, &prev);
    let params = selvedge_cloth::params::StepParams {
        gravity: [0.0; 4],
        damping: 1.0,
        max_step: 10.0,
        shapes: 0,
        ..scene.params_at(0)
    };
    let mut encoder = g.device.create_command_encoder(&Default::default());
    cloth.record_step(&g.queue, &mut encoder, &params, None);
    g.queue.submit([encoder.finish()]);
    let end = pollster::block_on(cloth.read_positions(&g.device, &g.queue)).unwrap();
    let xyz: Vec<[f32; 3]> = end.iter().map(|x| [x[0], x[1], x[2]]).collect();
    let empty = Mesh::new(Vec::new(), Vec::new());
    let (pen, _) = penetration::count(&xyz, &scene.mesh.triangles, &empty);
    let lowest = xyz[half + 1..]
        .iter()
        .map(|x| x[2])
        .fold(f32::INFINITY, f32::min);
    (pen, lowest)
}

fn cloth_of(scene: &Scene) -> Cloth {
    let g = common::gpu();
    Cloth::new(
        &g.device,
        &g.queue,
        g.pipelines.clone(),
        scene,
        Iterations::default(),
    )
    .unwrap()
}

#[test]
fn a_fast_step_tunnels_without_the_guard_and_stops_short_with_it() {
    let g = common::gpu();
    let plain = two_sheets(false);
    let (pen, lowest) = fast_step(&mut cloth_of(&plain), &plain);
    eprintln!("without the guard: {pen} penetrating pairs, upper sheet down to z = {lowest}");
    assert!(pen > 0 && lowest < 0.0, "the scene must tunnel without CCD");

    let guarded = two_sheets(true);
    let mut cloth = cloth_of(&guarded);
    // The guard's first frame overflows its starting pair list (the swept boxes of a sheet
    // falling through another): the step is undone, not trusted.
    let (pen, lowest) = fast_step(&mut cloth, &guarded);
    let det = &mut cloth.guard.as_mut().unwrap().detector;
    let c = pollster::block_on(det.counts(&g.device)).unwrap();
    eprintln!("guard, first try: {c:?}; {pen} penetrating pairs, lowest z = {lowest}");
    assert!(c.overflowed() && pen == 0 && lowest == 0.05, "undone");
    det.grow(&g.device, &g.queue, &c).unwrap();
    // Grown (as `Run::step` does): the step stops short of its earliest impact.
    let (pen, lowest) = fast_step(&mut cloth, &guarded);
    let det = &mut cloth.guard.as_mut().unwrap().detector;
    let c = pollster::block_on(det.counts(&g.device)).unwrap();
    eprintln!("guard, grown: {pen} penetrating pairs, upper sheet down to z = {lowest}");
    assert!(
        !c.overflowed() && c.vertex_face_ccd + c.edge_edge_ccd > 0,
        "{c:?}"
    );
    assert_eq!(pen, 0);
    // The far edge would touch at t = 0.05 / 0.12 of the step; it stops at 0.8 of that
    // (z = 0.01, a little lower where the response moved it).
    assert!(lowest > 0.0 && lowest < 0.03, "{lowest}");
}

/// One drape step in which the cloth drops `depth` below the sphere's top at once: the cloth's
/// penetrations of the obstacle mesh (sphere and ground) after it, and its lowest height.
fn drop_onto_sphere(ccd: bool, grow_first: bool) -> (usize, f32) {
    let g = common::gpu();
    let scene = Scene {
        ccd,
        ..Scene::new("drape", 600, 1).unwrap()
    };
    let ([_, cy, _], r) = scene.sphere.unwrap();
    let mut cloth = cloth_of(&scene);
    let x0 = initial_state(&scene);
    let above = x0.iter().map(|x| x[1]).fold(f32::INFINITY, f32::min) - (cy + r);
    let fall = above + 0.5 * r;
    let prev: Vec<[f32; 4]> = x0.iter().map(|x| [x[0], x[1] + fall, x[2], x[3]]).collect();
    let params = selvedge_cloth::params::StepParams {
        gravity: [0.0; 4],
        damping: 1.0,
        max_step: 10.0,
        ..scene.params_at(0)
    };
    let obstacle = scene.obstacle_mesh(0);
    let step = |cloth: &mut Cloth| {
        cloth.write_state(&g.queue, &x0, &prev);
        let mut encoder = g.device.create_command_encoder(&Default::default());
        cloth.record_step(&g.queue, &mut encoder, &params, None);
        g.queue.submit([encoder.finish()]);
        let end = pollster::block_on(cloth.read_positions(&g.device, &g.queue)).unwrap();
        end.iter()
            .map(|x| [x[0], x[1], x[2]])
            .collect::<Vec<[f32; 3]>>()
    };
    let mut xyz = step(&mut cloth);
    if grow_first {
        let det = &mut cloth.guard.as_mut().unwrap().detector;
        let c = pollster::block_on(det.counts(&g.device)).unwrap();
        if c.overflowed() {
            det.grow(&g.device, &g.queue, &c).unwrap();
            xyz = step(&mut cloth);
        }
    }
    let (_, pen) = penetration::count(&xyz, &scene.mesh.triangles, &obstacle);
    (pen, xyz.iter().map(|x| x[1]).fold(f32::INFINITY, f32::min))
}

#[test]
fn a_fast_step_into_an_obstacle_stops_short_of_it() {
    let (pen, lowest) = drop_onto_sphere(false, false);
    eprintln!("without the guard: {pen} cloth-obstacle penetrations, lowest y = {lowest}");
    assert!(pen > 0, "the step must go into the sphere without CCD");
    let (pen, lowest) = drop_onto_sphere(true, true);
    eprintln!("with the guard: {pen} cloth-obstacle penetrations, lowest y = {lowest}");
    assert_eq!(pen, 0);
    let scene = Scene::new("drape", 600, 1).unwrap();
    let ([_, cy, _], r) = scene.sphere.unwrap();
    assert!(lowest > cy + r, "stopped above the sphere's top: {lowest}");
}

#[test]
fn without_impacts_the_guard_changes_nothing() {
    let g = common::gpu();
    let run = |ccd: bool| {
        let scene = Scene {
            ccd,
            ..Scene::new("drape", 600, 1).unwrap()
        };
        let mut run = Run::new(
            &g.device,
            &g.queue,
            g.pipelines.clone(),
            scene,
            Iterations::default(),
            false,
        )
        .unwrap();
        for _ in 0..12 {
            pollster::block_on(run.step(&g.device, &g.queue)).unwrap();
        }
        let p = pollster::block_on(run.cloth.read_positions(&g.device, &g.queue)).unwrap();
        (p, run.guard_stops)
    };
    let (plain, _) = run(false);
    let (guarded, stops) = run(true);
    assert_eq!(stops, 0, "the drape's first steps meet no impact");
    assert_eq!(plain, guarded);
}
