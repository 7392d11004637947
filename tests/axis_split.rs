//! `axis_split` (one sort per axis, a stable partition per level) against the per-level sort
//! build and the CPU mirror: every node array bit for bit, on meshes full of ties.

mod common;

use common::*;
use selvedge::cpu;
use selvedge::low_level::sizes::{Plan, TreeShape};
use selvedge::low_level::types::Node;
use selvedge::{Config, Mesh, PassMode, Schedule};
use selvedge_scenes as scene;

/// Every array the build and the first refit write.
#[derive(Debug, PartialEq)]
struct TreeArrays {
    node_bounds: Vec<u32>,
    node_axis: Vec<u32>,
    node_range: Vec<[u32; 2]>,
    leaf_tri: Vec<u32>,
    nodes: Vec<Node>,
    owned: Vec<u32>,
}

/// `axis_split` at every size (by default it waits for five levels above `subtree`).
fn split_always() -> Schedule {
    Schedule {
        axis_split_min_levels: 1,
        ..Schedule::default()
    }
}

fn built(mesh: &Mesh, schedule: Schedule, mode: PassMode) -> (TreeArrays, selvedge::Detector) {
    let g = gpu();
    let config = Config {
        schedule,
        ..Config::new(0.01)
    };
    let mut det = detector(mesh, config);
    let mut encoder = g.device.create_command_encoder(&Default::default());
    det.record_build(&mut encoder, mode, None);
    det.record_frame(&mut encoder, None);
    g.queue.submit([encoder.finish()]);
    let s = det.plan().shape;
    let b = det.buffers();
    let internal = s.internal_nodes() as usize;
    let arrays = TreeArrays {
        node_bounds: read(&b.node_bounds, 6 * internal),
        node_axis: read(&b.node_axis, internal),
        node_range: read(&b.node_range, s.nodes as usize),
        leaf_tri: read(&b.leaf_tri, s.triangles as usize),
        nodes: read(&b.nodes, s.nodes as usize),
        owned: read(&b.owned, s.triangles as usize),
    };
    (arrays, det)
}

/// `mesh` with every triangle repeated `copies` times on vertices of its own at the same
/// coordinates: equal centroids, told apart only by the triangle index.
fn repeated(mesh: &Mesh, copies: usize) -> Mesh {
    let mut positions = vec![];
    let mut triangles = vec![];
    for t in &mesh.triangles {
        for _ in 0..copies {
            let base = positions.len() as u32;
            positions.extend(t.iter().map(|&v| mesh.positions[v as usize]));
            triangles.push([base, base + 1, base + 2]);
        }
    }
    Mesh::new(positions, triangles)
}

/// A flat grid (every centroid on z = 0) with -0.0 on every third vertex.
fn flat_signed_zeros(triangles: usize) -> Mesh {
    let (nx, ny) = scene::grid_dims_for(triangles);
    let mut mesh = scene::grid_sheet(nx, ny, 0.01);
    for (i, p) in mesh.positions.iter_mut().enumerate() {
        if i % 3 == 0 {
            p[2] = -0.0;
        }
    }
    mesh
}

fn meshes() -> Vec<(String, Mesh)> {
    let mut out = vec![];
    for k in [1usize, 2, 3, 1025, 1500, 4097] {
        out.push((
            format!("random {k}"),
            scene::random_triangles(k, 0.2, k as u64),
        ));
    }
    let soup = scene::random_triangles(700, 0.2, 9);
    out.push(("700 x 3 duplicates".into(), repeated(&soup, 3)));
    let one = scene::random_triangles(1, 0.2, 3);
    out.push(("2100 identical".into(), repeated(&one, 2100)));
    out.push(("flat grid, signed zeros".into(), flat_signed_zeros(5000)));
    out.push(("folded 3000".into(), scene::folded_cloth(3000, 1)));
    out
}

fn check(name: &str, mesh: &Mesh) {
    let per_level_sort = Schedule {
        axis_split: false,
        ..Schedule::default()
    };
    let (split, det) = built(mesh, split_always(), PassMode::Fused);
    let (sorted, old) = built(mesh, per_level_sort, PassMode::Fused);
    let k = det.plan().shape.triangles;
    // Above 1024 triangles subtree leaves levels above it: axis_split builds those.
    assert_eq!(det.plan().axis_split.is_some(), k > 1024, "{name}");
    assert!(old.plan().axis_split.is_none());
    // radix_sort's 16 dispatches pay off from the default's six levels above subtree.
    if det.plan().per_level().len() >= 6 {
        assert!(det.plan().build_dispatches() <= old.plan().build_dispatches());
    }
    assert!(
        split == sorted,
        "{name}: axis_split tree differs from the per-level sort's"
    );
    let tree = cpu::build(&mesh.positions, &mesh.triangles, det.plan());
    assert_eq!(
        split.node_bounds, tree.node_bounds,
        "{name}: centroid bounds"
    );
    assert_eq!(split.node_axis, tree.node_axis, "{name}: axes");
    assert_eq!(split.node_range, tree.node_range, "{name}: ranges");
    assert_eq!(split.leaf_tri, tree.leaf_tri, "{name}: leaves");
    let (cpu_nodes, _) = cpu::refit(&mesh.positions, &mesh.triangles, &tree, det.plan(), 0.01);
    assert!(split.nodes == cpu_nodes, "{name}: refit nodes");
    // One timestamped pass per stage and level: the same tree.
    let (per_stage, _) = built(mesh, split_always(), PassMode::PerStage);
    assert!(per_stage == split, "{name}: PerStage passes");
    // A radix count dispatch per pass (large meshes' default) instead of the scatters' own.
    let count_each_pass = Schedule {
        radix_fused_max_triangles: 0,
        ..split_always()
    };
    let (counted, det2) = built(mesh, count_each_pass, PassMode::Fused);
    if let Some(a) = det2.plan().axis_split.as_ref() {
        assert!(!a.fused_histograms && det.plan().axis_split.as_ref().unwrap().fused_histograms);
    }
    assert!(counted == split, "{name}: a count dispatch per radix pass");
}

#[test]
fn axis_split_builds_the_per_level_sort_tree() {
    for (name, mesh) in meshes() {
        check(&name, &mesh);
    }
}

#[test]
fn cpu_mirror_of_axis_split_builds_the_same_tree() {
    let mut cases = meshes();
    for k in [2049usize, 3000, 8193, 20_000] {
        cases.push((
            format!("random {k}"),
            scene::random_triangles(k, 0.05, k as u64),
        ));
    }
    for (name, mesh) in cases {
        let plan = Plan::new(TreeShape::new(mesh.triangles.len() as u32), split_always());
        let a = cpu::build(&mesh.positions, &mesh.triangles, &plan);
        let b = cpu::build_axis_split(&mesh.positions, &mesh.triangles, &plan);
        assert_eq!(a.node_bounds, b.node_bounds, "{name}: centroid bounds");
        assert_eq!(a.node_axis, b.node_axis, "{name}: axes");
        assert_eq!(a.node_range, b.node_range, "{name}: ranges");
        assert_eq!(a.leaf_tri, b.leaf_tri, "{name}: leaves");
    }
}

#[test]
fn axis_split_at_70k() {
    check("folded 70000", &scene::folded_cloth(70_000, 4));
}

/// Host wall time of `record_build` + submit + wait (median of 7 after 2 warm-ups) for
/// axis_split (at any number of levels above `subtree`) and the per-level sort, same device and
/// binary, from 2 levels (4096 triangles) up (`Schedule::axis_split_min_levels`' measurement):
/// `cargo test --release -p selvedge --test axis_split build_time -- --ignored --nocapture`.
#[test]
#[ignore]
fn build_time() {
    let g = gpu();
    for k in [3000usize, 4096, 8060, 16_000, 27_120, 36_000, 100_000] {
        let mesh = scene::folded_cloth(k, 1);
        for (label, axis_split) in [("axis_split", true), ("per-level sort", false)] {
            let schedule = Schedule {
                axis_split,
                axis_split_min_levels: 1,
                ..Schedule::default()
            };
            let mut det = detector(
                &mesh,
                Config {
                    schedule,
                    ..Config::new(0.01)
                },
            );
            let mut times = vec![];
            let mut cpu0 = 0.0;
            for round in 0..9 {
                let t0 = std::time::Instant::now();
                let mut encoder = g.device.create_command_encoder(&Default::default());
                det.record_build(&mut encoder, PassMode::Fused, None);
                g.queue.submit([encoder.finish()]);
                g.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
                if round == 1 {
                    cpu0 = cpu_ms();
                }
                if round >= 2 {
                    times.push(t0.elapsed().as_secs_f64() * 1e3);
                }
            }
            let cpu = (cpu_ms() - cpu0) / 7.0;
            times.sort_by(f64::total_cmp);
            println!(
                "{k} triangles, {label}: build {:.2} ms (median of 7, min {:.2}), CPU time {:.0} ms per build, {} dispatches",
                times[3],
                times[0],
                cpu,
                det.plan().build_dispatches()
            );
        }
    }
}

/// CPU time of this process (all threads: lavapipe's work, whatever else the machine runs), ms.
fn cpu_ms() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap();
    let fields: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap()
        .split_whitespace()
        .collect();
    // utime and stime (fields 14 and 15 of the whole line), in clock ticks of 10 ms.
    let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
    ticks * 10.0
}
