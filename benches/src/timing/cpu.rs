//! Timing the CPU path (the reference and the baseline every GPU figure is shown beside):
//! builds from scratch, then frames on the last tree, each stage on its own clock.

use std::time::{Duration, Instant};

use super::{median, Stat};
use selvedge::cpu;
use selvedge::low_level::sizes::{Plan, Schedule, TreeShape};
use selvedge::{Contacts, Topology};

/// Resident host memory of this process in bytes (Linux; 0 elsewhere).
pub fn resident_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .nth(1)
                .and_then(|p| p.parse::<u64>().ok())
        })
        .map_or(0, |pages| pages * 4096)
}

/// Medians of the CPU path: builds from scratch, then frames on the last tree.
#[derive(Clone, Debug, Default)]
pub struct CpuRuns {
    /// Per-stage medians (the pipeline's own stage timers).
    pub stages: CpuTimes,
    /// Host wall time of the build (with ownership) and of the frame.
    pub build: Duration,
    pub frame: Stat,
    pub builds: usize,
    /// Contacts of the first (untimed) frame.
    pub contacts: Contacts,
}

/// Wall time of each CPU stage.
#[derive(Clone, Copy, Debug, Default)]
pub struct CpuTimes {
    pub build: Duration,
    pub r_triangle: Duration,
    pub refit: Duration,
    pub traverse: Duration,
    pub narrow_phase: Duration,
}

/// One run of the CPU path from scratch, each stage timed: its contacts and stage times.
pub fn run_cpu(topo: &Topology, positions: &[[f32; 3]], h: f32) -> (Contacts, CpuTimes) {
    let (tree, mut times) = cpu_build(topo, positions);
    let (contacts, frame) = cpu_frame(topo, positions, h, &tree);
    times.refit = frame.refit;
    times.traverse = frame.traverse;
    times.narrow_phase = frame.narrow_phase;
    (contacts, times)
}

/// The once-per-topology part of the CPU path: tree, plan and ownership.
struct CpuTree {
    plan: Plan,
    tree: cpu::Tree,
    owned: Vec<u32>,
}

fn cpu_build(topo: &Topology, positions: &[[f32; 3]]) -> (CpuTree, CpuTimes) {
    // The steps of `CpuPipeline::new` and `CpuPipeline::frame`, one clock reading between each.
    let plan = Plan::new(TreeShape::new(topo.num_triangles()), Schedule::default());
    let t0 = Instant::now();
    let tree = cpu::build(positions, &topo.triangles, &plan);
    let tb = Instant::now();
    let owned = cpu::r_triangle::owned(
        topo.num_vertices,
        topo.edges.len(),
        &topo.triangles,
        &topo.tri_edges,
        true,
    );
    let times = CpuTimes {
        build: tb - t0,
        r_triangle: tb.elapsed(),
        ..Default::default()
    };
    (CpuTree { plan, tree, owned }, times)
}

fn cpu_frame(topo: &Topology, positions: &[[f32; 3]], h: f32, t: &CpuTree) -> (Contacts, CpuTimes) {
    let t1 = Instant::now();
    let (nodes, _) = cpu::refit(positions, &topo.triangles, &t.tree, &t.plan, h);
    let t2 = Instant::now();
    let (mut pairs, _) = cpu::traverse::traverse(&nodes, &topo.triangles, t.plan.traverse_wide);
    let t3 = Instant::now();
    let (vertex_face, edge_edge) = cpu::narrow_phase::narrow_phase(
        positions,
        &topo.triangles,
        &topo.tri_edges,
        &t.owned,
        &mut pairs,
        h * h,
    );
    let t4 = Instant::now();
    let raw = selvedge::RawContacts {
        pairs,
        vertex_face,
        edge_edge,
        ..Default::default()
    };
    let times = CpuTimes {
        refit: t2 - t1,
        traverse: t3 - t2,
        narrow_phase: t4 - t3,
        ..Default::default()
    };
    (raw.into_contacts(), times)
}

/// How many CPU runs to take.
#[derive(Clone, Copy, Debug)]
pub struct CpuSampling {
    /// Timed builds (from scratch).
    pub builds: usize,
    /// Timed frames (after one untimed frame), at most.
    pub frames: usize,
    /// Frames stop once they have taken this long (after at least one).
    pub max: Duration,
}

/// Times the CPU path: `builds` builds, then one untimed frame (whose contacts are kept), then
/// up to `frames` timed frames on the same tree. The frame time includes sorting the records
/// into canonical order (as `detect`'s does).
pub fn time_cpu(topo: &Topology, positions: &[[f32; 3]], h: f32, s: CpuSampling) -> CpuRuns {
    let mut builds: [Vec<Duration>; 2] = Default::default();
    let mut tree = None;
    for _ in 0..s.builds.max(1) {
        let (t, c) = cpu_build(topo, positions);
        builds[0].push(c.build);
        builds[1].push(c.r_triangle);
        tree = Some(t);
    }
    let tree = tree.expect("one build");
    let (contacts, _) = cpu_frame(topo, positions, h, &tree);
    let mut stages: [Vec<Duration>; 3] = Default::default();
    let mut frames = vec![];
    let t0 = Instant::now();
    while frames.len() < s.frames.max(1) && (frames.is_empty() || t0.elapsed() < s.max) {
        let f0 = Instant::now();
        let (_, c) = cpu_frame(topo, positions, h, &tree);
        frames.push(f0.elapsed());
        for (v, d) in stages.iter_mut().zip([c.refit, c.traverse, c.narrow_phase]) {
            v.push(d);
        }
    }
    let [b, r] = builds.clone().map(median);
    let [f, t, n] = stages.map(median);
    let build_total: Vec<Duration> = builds[0]
        .iter()
        .zip(&builds[1])
        .map(|(a, b)| *a + *b)
        .collect();
    CpuRuns {
        stages: CpuTimes {
            build: b,
            r_triangle: r,
            refit: f,
            traverse: t,
            narrow_phase: n,
        },
        builds: build_total.len(),
        build: median(build_total),
        frame: Stat::of(&[frames]),
        contacts,
    }
}
