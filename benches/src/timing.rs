//! Timing the GPU pipeline and the CPU path the same way for the CLI and the benchmarks: warm-up
//! runs first, then medians. GPU times come from timestamp queries (per compute pass) where the
//! device has them; host wall time (record + submit + wait) is measured beside them.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use selvedge::cpu;
use selvedge::gpu::poll_wait;
use selvedge::low_level::sizes::{Plan, Schedule, TreeShape};
use selvedge::Contacts;
use selvedge::Profiler;
use selvedge::Result;
use selvedge::Topology;
use selvedge::{Detector, PassMode};

/// Median of a list of durations (zero for an empty list).
pub fn median(mut xs: Vec<Duration>) -> Duration {
    if xs.is_empty() {
        return Duration::ZERO;
    }
    xs.sort();
    xs[xs.len() / 2]
}

/// Medians over the timed runs.
#[derive(Clone, Debug, Default)]
pub struct GpuTimes {
    /// GPU time per pass label (summed over passes with the same label in one run).
    pub passes: BTreeMap<&'static str, Duration>,
    /// GPU time of the whole build / frame (sum of its passes).
    pub build_gpu: Duration,
    pub frame_gpu: Duration,
    /// Host wall time: record + submit + wait.
    pub build_wall: Duration,
    pub frame_wall: Duration,
    pub has_timestamps: bool,
    pub runs: usize,
}

impl GpuTimes {
    pub fn pass(&self, label: &str) -> Duration {
        self.passes.get(label).copied().unwrap_or_default()
    }
}

async fn timed(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    profiler: &mut Option<Profiler>,
    record: impl FnOnce(&mut wgpu::CommandEncoder, Option<&mut Profiler>),
) -> Result<(Duration, Vec<(&'static str, Duration)>)> {
    let t0 = Instant::now();
    let mut encoder = device.create_command_encoder(&Default::default());
    record(&mut encoder, profiler.as_mut());
    if let Some(p) = profiler.as_ref() {
        p.resolve(&mut encoder);
    }
    queue.submit([encoder.finish()]);
    poll_wait(device)?;
    let wall = t0.elapsed();
    let passes = match profiler.as_mut() {
        Some(p) => p.read(device).await?,
        None => Vec::new(),
    };
    Ok((wall, passes))
}

/// Times `runs` builds and `runs` frames (after `warmup` of each) of a detector.
/// `build_mode`: `Fused` for the real cost, `PerStage` for the per-stage breakdown.
///
/// # Errors
/// GPU errors from polling or mapping.
pub async fn time_gpu(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    build_mode: PassMode,
    warmup: usize,
    runs: usize,
) -> Result<GpuTimes> {
    let passes_needed = 9 + 4 * det.plan().levels.len() as u32;
    let mut profiler = Profiler::new(device, queue, passes_needed);
    let has_timestamps = profiler.is_some();
    let mut per: BTreeMap<&'static str, Vec<Duration>> = BTreeMap::new();
    let (mut bw, mut fw, mut bg, mut fg) = (vec![], vec![], vec![], vec![]);
    for i in 0..warmup + runs {
        let (wall, passes) = timed(device, queue, &mut profiler, |e, p| {
            det.record_build(e, build_mode, p)
        })
        .await?;
        let (fwall, fpasses) = timed(device, queue, &mut profiler, |e, p| {
            det.record_frame(e, p);
        })
        .await?;
        if i < warmup {
            continue;
        }
        bw.push(wall);
        fw.push(fwall);
        bg.push(passes.iter().map(|p| p.1).sum());
        fg.push(fpasses.iter().map(|p| p.1).sum());
        let mut sums: BTreeMap<&'static str, Duration> = BTreeMap::new();
        for (l, d) in passes.into_iter().chain(fpasses) {
            *sums.entry(l).or_default() += d;
        }
        for (l, d) in sums {
            per.entry(l).or_default().push(d);
        }
    }
    Ok(GpuTimes {
        passes: per.into_iter().map(|(l, v)| (l, median(v))).collect(),
        build_gpu: median(bg),
        frame_gpu: median(fg),
        build_wall: median(bw),
        frame_wall: median(fw),
        has_timestamps,
        runs,
    })
}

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

/// Medians of the CPU path, each run from scratch (build, then one frame).
#[derive(Clone, Debug, Default)]
pub struct CpuRuns {
    /// Per-stage medians (the pipeline's own stage timers).
    pub stages: CpuTimes,
    /// Host wall time of the build and of the frame.
    pub build: Duration,
    pub frame: Duration,
    /// Contacts of the warm-up run.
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
    let t1 = Instant::now();
    let (nodes, _) = cpu::refit(positions, &topo.triangles, &tree, &plan, h);
    let t2 = Instant::now();
    let (pairs, _) = cpu::traverse::traverse(&nodes, &topo.triangles);
    let t3 = Instant::now();
    let (vertex_face, edge_edge) =
        cpu::narrow_phase::narrow_phase(positions, &topo.triangles, &owned, &pairs, h * h);
    let t4 = Instant::now();
    let raw = selvedge::RawContacts {
        pairs,
        vertex_face,
        edge_edge,
    };
    let times = CpuTimes {
        build: tb - t0,
        r_triangle: t1 - tb,
        refit: t2 - t1,
        traverse: t3 - t2,
        narrow_phase: t4 - t3,
    };
    (raw.into_contacts(), times)
}

/// Times the CPU path: one warm-up run (whose contacts are kept), then `runs` timed runs.
pub fn time_cpu(topo: &Topology, positions: &[[f32; 3]], h: f32, runs: usize) -> CpuRuns {
    let mut out = CpuRuns::default();
    let (mut build, mut frame) = (vec![], vec![]);
    let mut stages: [Vec<Duration>; 5] = Default::default();
    for i in 0..runs + 1 {
        let (contacts, c) = run_cpu(topo, positions, h);
        if i == 0 {
            out.contacts = contacts;
            continue;
        }
        build.push(c.build + c.r_triangle);
        frame.push(c.refit + c.traverse + c.narrow_phase);
        for (v, d) in
            stages
                .iter_mut()
                .zip([c.build, c.r_triangle, c.refit, c.traverse, c.narrow_phase])
        {
            v.push(d);
        }
    }
    let [b, r, f, t, n] = stages.map(median);
    out.stages = CpuTimes {
        build: b,
        r_triangle: r,
        refit: f,
        traverse: t,
        narrow_phase: n,
    };
    out.build = median(build);
    out.frame = median(frame);
    out
}
