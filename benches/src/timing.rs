//! Timing the GPU pipeline and the CPU path the same way for the CLI and the benchmarks.
//!
//! A GPU whose clocks are managed by its driver (a shared H100 under bursty submit-and-wait
//! load) can run the same frame 4× slower in one process than in another. So on a hardware
//! adapter the warm-up is sustained work: batches of frames recorded back to back into one
//! submission, until the per-frame GPU time of a batch is within 5% of the previous batch's
//! (at most ~2 s). Each timed run (and each timed `detect` call) is preceded by ~4 ms of
//! frames back to back, waited for: one submit-and-wait at a time leaves the GPU idle most of
//! the time, and its clock falls within a few hundred ms of that (a 36k frame's round medians
//! 0.284, 0.379, 0.378 ms on an H200: `benches/results/nvidia-h200/clocks_summary.txt`), so
//! without it the rounds of a small mesh are timed at a falling clock.
//! The timed runs then come in rounds, and every figure is reported as the
//! median and the minimum over all rounds, with the per-round medians beside them (a regime
//! change shows there). On a software adapter (lavapipe) the warm-up stays one frame and
//! there is one round. GPU times come from timestamp queries (per compute pass) where the
//! device has them; host wall time (record + submit + wait) is measured beside them.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use selvedge::gpu::poll_wait;
use selvedge::Contacts;
use selvedge::Profiler;
use selvedge::Result;
use selvedge::{Detector, PassMode};

mod cpu;
pub use cpu::{resident_bytes, run_cpu, time_cpu, CpuRuns, CpuSampling, CpuTimes};

/// Median of a list of durations (zero for an empty list).
pub fn median(mut xs: Vec<Duration>) -> Duration {
    if xs.is_empty() {
        return Duration::ZERO;
    }
    xs.sort();
    xs[xs.len() / 2]
}

/// How a measurement warms up and how its runs are taken.
#[derive(Clone, Copy, Debug)]
pub struct Sampling {
    pub warmup: WarmUp,
    /// Rounds of timed runs (back to back).
    pub rounds: usize,
    /// Timed runs in all (split evenly over the rounds, rounded up).
    pub runs: usize,
    /// Runs stop once a measurement has taken this long (after at least three): software
    /// adapters, where a large mesh's frame takes a second.
    pub max: Option<Duration>,
}

#[derive(Clone, Copy, Debug)]
pub enum WarmUp {
    /// This many untimed frames, each submitted and waited for (software adapters).
    Frames(usize),
    /// Batches of back-to-back frames until the per-frame GPU time settles within
    /// `tolerance` (relative) of the previous batch's, or `max` has passed.
    Settle { tolerance: f64, max: Duration },
}

impl Sampling {
    /// Sustained warm-up and three rounds on a hardware adapter; one warm-up frame and one
    /// round on a software one (device type `Cpu`: no clocks to wait for, and every frame
    /// costs real time).
    pub fn for_adapter(info: &wgpu::AdapterInfo, runs: usize) -> Self {
        if info.device_type == wgpu::DeviceType::Cpu {
            Self {
                warmup: WarmUp::Frames(1),
                rounds: 1,
                runs: runs.max(1),
                max: Some(Duration::from_secs(8)),
            }
        } else {
            Self {
                warmup: WarmUp::Settle {
                    tolerance: 0.05,
                    max: Duration::from_secs(2),
                },
                rounds: 3,
                runs: runs.max(3),
                max: None,
            }
        }
    }

    /// The same warm-up and rounds with `runs` timed runs in all.
    pub fn with_runs(self, runs: usize) -> Self {
        Self {
            runs: runs.max(self.rounds),
            ..self
        }
    }

    fn per_round(&self) -> usize {
        self.runs.div_ceil(self.rounds.max(1)).max(1)
    }

    /// Whether a measurement that started at `t0` and has `done` runs should stop.
    fn spent(&self, t0: Instant, done: usize) -> bool {
        done >= 3 && self.max.is_some_and(|m| t0.elapsed() > m)
    }
}

/// Median and minimum over every timed run, the count, and each round's median.
#[derive(Clone, Debug, Default)]
pub struct Stat {
    pub median: Duration,
    pub min: Duration,
    pub runs: usize,
    pub round_medians: Vec<Duration>,
}

impl Stat {
    pub fn of(rounds: &[Vec<Duration>]) -> Self {
        let all: Vec<Duration> = rounds.iter().flatten().copied().collect();
        Self {
            min: all.iter().copied().min().unwrap_or_default(),
            runs: all.len(),
            median: median(all),
            round_medians: rounds.iter().map(|r| median(r.clone())).collect(),
        }
    }
}

/// What the warm-up did.
#[derive(Clone, Copy, Debug, Default)]
pub struct WarmupLog {
    pub frames: usize,
    pub elapsed: Duration,
    /// The last two batches agreed within the tolerance (always true for a fixed warm-up).
    pub settled: bool,
    /// Per-frame GPU time of the last batch (zero for a fixed warm-up).
    pub last_frame: Duration,
}

/// The timed runs of [`time_gpu`].
#[derive(Clone, Debug, Default)]
pub struct GpuTimes {
    /// Median GPU time per pass label (summed over passes with the same label in one run).
    pub passes: BTreeMap<&'static str, Duration>,
    /// The build's passes in recording order (levels top-down), each its median over the runs:
    /// a pass-per-stage build's per-level breakdown.
    pub build_sequence: Vec<(&'static str, Duration)>,
    /// GPU time of the whole build / frame (sum of its passes; zero without timestamps).
    pub build_gpu: Stat,
    pub frame_gpu: Stat,
    /// Host wall time: record + submit + wait.
    pub build_wall: Stat,
    pub frame_wall: Stat,
    pub has_timestamps: bool,
    pub rounds: usize,
    pub warmup: WarmupLog,
}

impl GpuTimes {
    pub fn pass(&self, label: &str) -> Duration {
        self.passes.get(label).copied().unwrap_or_default()
    }
    /// The frame's GPU time, or its host wall time where the device has no timestamps.
    pub fn frame(&self) -> &Stat {
        if self.has_timestamps {
            &self.frame_gpu
        } else {
            &self.frame_wall
        }
    }
    /// As [`GpuTimes::frame`], for the build.
    pub fn build(&self) -> &Stat {
        if self.has_timestamps {
            &self.build_gpu
        } else {
            &self.build_wall
        }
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

/// Frames per warm-up batch at most (4 timed passes each: 1,024 timestamp queries).
const MAX_BATCH: usize = 128;
/// GPU work run back to back right before each timed run (see the module docs).
const KEEP_WARM: Duration = Duration::from_millis(4);

/// About [`KEEP_WARM`] of `det`'s frames in one submission, waited for; `per_frame` is the
/// warm-up's last per-frame time (zero after a fixed warm-up: nothing to do on a software
/// adapter, which has no clock to keep up). Nothing either while the tree needs a build.
async fn keep_warm(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    per_frame: Duration,
) -> Result<()> {
    // A stale tree (the rebuild policy asked for one) is `detect`'s to rebuild, not ours.
    if per_frame.is_zero() || det.needs_build() {
        return Ok(());
    }
    let n = (KEEP_WARM.as_secs_f64() / per_frame.as_secs_f64()).ceil() as usize;
    run_frames(det, device, queue, n.clamp(1, MAX_BATCH), None).await
}

/// `n` of `det`'s frames back to back in one submission (timed by `profiler`, resolved into
/// the same encoder), waited for: the first wait covers the batch, each frees its counters'
/// ring slot.
async fn run_frames(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    n: usize,
    mut profiler: Option<&mut Profiler>,
) -> Result<()> {
    let mut encoder = device.create_command_encoder(&Default::default());
    let frames: Vec<_> = (0..n)
        .map(|_| det.record_frame(&mut encoder, profiler.as_deref_mut()))
        .collect();
    if let Some(p) = profiler {
        p.resolve(&mut encoder);
    }
    queue.submit([encoder.finish()]);
    for f in frames {
        det.wait_counts(device, f).await?;
    }
    Ok(())
}

/// A batch grows until it keeps the device busy this long.
const BATCH_TARGET: Duration = Duration::from_millis(25);

/// Warms the device up with `det`'s frames (see [`WarmUp`]). The detector must be built.
///
/// # Errors
/// GPU errors from polling or mapping.
pub async fn warm_up(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    warmup: WarmUp,
) -> Result<WarmupLog> {
    let t0 = Instant::now();
    let (tolerance, max) = match warmup {
        WarmUp::Frames(n) => {
            for _ in 0..n {
                run_frames(det, device, queue, 1, None).await?;
            }
            return Ok(WarmupLog {
                frames: n,
                elapsed: t0.elapsed(),
                settled: true,
                last_frame: Duration::ZERO,
            });
        }
        WarmUp::Settle { tolerance, max } => (tolerance, max),
    };
    let mut profiler = Profiler::new(device, queue, 4 * MAX_BATCH as u32);
    let mut log = WarmupLog::default();
    let (mut batch, mut previous, mut batches) = (4usize, None::<Duration>, 0usize);
    while t0.elapsed() < max {
        let started = Instant::now();
        run_frames(det, device, queue, batch, profiler.as_mut()).await?;
        let wall = started.elapsed();
        let per_frame = match profiler.as_mut() {
            Some(p) => {
                // One frame per `refit` pass: sum each frame's passes.
                let mut sums: Vec<Duration> = vec![];
                for (label, d) in p.read(device).await? {
                    if label == "selvedge.refit" || sums.is_empty() {
                        sums.push(Duration::ZERO);
                    }
                    *sums.last_mut().expect("a frame") += d;
                }
                median(sums)
            }
            None => wall / batch as u32,
        };
        log.frames += batch;
        batches += 1;
        let settled = previous.is_some_and(|p| {
            let (p, c) = (p.as_secs_f64(), per_frame.as_secs_f64());
            (c - p).abs() <= tolerance * p.max(c)
        });
        previous = Some(per_frame);
        log.last_frame = per_frame;
        if settled && batches >= 3 {
            log.settled = true;
            break;
        }
        if wall < BATCH_TARGET && batch < MAX_BATCH {
            batch *= 2;
        }
    }
    log.elapsed = t0.elapsed();
    Ok(log)
}

/// Times builds and frames of a detector: a warm-up per `sampling`, then rounds of runs, each
/// run one build and one frame, each submitted and waited for.
/// `build_mode`: `Fused` for the real cost, `PerStage` for the per-stage breakdown (the
/// frame's canonical ordering split into its steps too, restored to `Fused` on return, an
/// error's included). Its frames' counters are read here, so [`Detector::read_raw`] after it
/// has no frame to read: read the records of a `detect` before timing.
///
/// # Errors
/// GPU errors from polling or mapping.
pub async fn time_gpu(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    build_mode: PassMode,
    sampling: Sampling,
) -> Result<GpuTimes> {
    // Per stage, the frame's orderings (contacts, impacts) give each step a pass too.
    det.set_frame_pass_mode(build_mode);
    let times = time_gpu_in(det, device, queue, build_mode, sampling).await;
    det.set_frame_pass_mode(PassMode::Fused);
    times
}

async fn time_gpu_in(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    build_mode: PassMode,
    sampling: Sampling,
) -> Result<GpuTimes> {
    let passes_needed = 9 + 12 + 4 * det.plan().levels.len() as u32;
    let mut profiler = Profiler::new(device, queue, passes_needed);
    let has_timestamps = profiler.is_some();
    // The first build (untimed) so that frames can warm up.
    timed(device, queue, &mut None, |e, _| {
        det.record_build(e, build_mode, None)
    })
    .await?;
    // Outputs grown to what a frame needs, as `detect` would: a frame that overflows stops
    // writing and does less than a real one (after a pair overflow the contact counts are lower
    // bounds, hence the loop).
    loop {
        let mut frame = None;
        timed(device, queue, &mut None, |e, _| {
            frame = Some(det.record_frame(e, None));
        })
        .await?;
        let c = det.wait_counts(device, frame.expect("recorded")).await?;
        if !c.overflowed() || !det.grow(device, queue, &c)? {
            break;
        }
    }
    let warmup = warm_up(det, device, queue, sampling.warmup).await?;
    let mut per: BTreeMap<&'static str, Vec<Duration>> = BTreeMap::new();
    let mut sequence: Vec<(&'static str, Vec<Duration>)> = Vec::new();
    let mut rounds: [Vec<Vec<Duration>>; 4] = Default::default();
    let (t0, mut done) = (Instant::now(), 0);
    for _ in 0..sampling.rounds {
        let mut this: [Vec<Duration>; 5] = Default::default();
        for _ in 0..sampling.per_round() {
            if sampling.spent(t0, done) {
                break;
            }
            done += 1;
            keep_warm(det, device, queue, warmup.last_frame).await?;
            let (bwall, bpasses) = timed(device, queue, &mut profiler, |e, p| {
                det.record_build(e, build_mode, p)
            })
            .await?;
            let mut frame = None;
            let (fwall, fpasses) = timed(device, queue, &mut profiler, |e, p| {
                frame = Some(det.record_frame(e, p));
            })
            .await?;
            if let Some(f) = frame {
                det.wait_counts(device, f).await?;
            }
            this[0].push(bpasses.iter().map(|p| p.1).sum());
            if sequence.is_empty() {
                sequence = bpasses.iter().map(|&(l, _)| (l, Vec::new())).collect();
            }
            for ((_, v), &(_, d)) in sequence.iter_mut().zip(&bpasses) {
                v.push(d);
            }
            this[1].push(fpasses.iter().map(|p| p.1).sum());
            this[2].push(bwall);
            this[3].push(fwall);
            let mut sums: BTreeMap<&'static str, Duration> = BTreeMap::new();
            for (l, d) in bpasses.into_iter().chain(fpasses) {
                *sums.entry(l).or_default() += d;
            }
            for (l, d) in sums {
                per.entry(l).or_default().push(d);
            }
        }
        for (r, t) in rounds.iter_mut().zip(this) {
            r.push(t);
        }
    }
    let [bg, fg, bw, fw] = rounds.map(|r| Stat::of(&r));
    Ok(GpuTimes {
        passes: per.into_iter().map(|(l, v)| (l, median(v))).collect(),
        build_sequence: sequence.into_iter().map(|(l, v)| (l, median(v))).collect(),
        build_gpu: bg,
        frame_gpu: fg,
        build_wall: bw,
        frame_wall: fw,
        has_timestamps,
        rounds: sampling.rounds,
        warmup,
    })
}

/// End-to-end [`Detector::detect`] wall time: what a caller pays per frame.
#[derive(Clone, Debug, Default)]
pub struct DetectTimes {
    /// `detect_into` refilling one `Contacts` (the per-frame call).
    pub wall: Stat,
    /// `detect` returning new lists, interleaved call for call with `wall`'s (same runs).
    pub fresh: Stat,
    /// `detect_view`: the records in place in the mapped readback buffers (no conversion;
    /// reading them is the caller's), interleaved the same way, the view dropped in the time.
    pub view: Stat,
    /// `detect_view` with a word of every record read before the view is dropped: what a
    /// caller that walks the records once pays (first touches of the mapped pages included;
    /// against `view` and `detect_into`'s convert it tells reading the mapping from converting).
    pub view_read: Stat,
    /// `wall`'s calls by phase ([`selvedge::DetectPhases`]): record, wait, convert.
    pub phases: [Stat; 3],
    /// `detect_into` with the records read back in one submission
    /// ([`selvedge::Config::chunked_readback`] None), interleaved the same way: against `wall`, what
    /// the chunked readback saves (the same where the records fit one chunk).
    pub whole: Stat,
    /// `whole`'s calls by phase.
    pub whole_phases: [Stat; 3],
    /// Chunks the last `wall` call read its records in.
    pub readback_chunks: u32,
    /// Submit-and-wait trips per call: 1 + the second trips the timed calls needed, per call.
    pub round_trips: f64,
    /// Calls that ordered their results on the host (the adapter cut the GPU ordering short),
    /// per call.
    pub host_sorts: f64,
    pub warmup: WarmupLog,
    /// The contacts of the last call.
    pub contacts: Contacts,
}

/// One word of every vertex–face and edge–edge record of `view`, summed: a pass over all of
/// the mapped records that the optimiser cannot drop.
fn read_every_record(view: &selvedge::ContactsView<'_>) -> u64 {
    let vf: u64 = view.vertex_face().iter().map(|c| u64::from(c.v)).sum();
    vf + view
        .edge_edge()
        .iter()
        .map(|c| u64::from(c.edge))
        .sum::<u64>()
}

/// The calls `time_detect` interleaves, in their order within a run.
#[derive(Clone, Copy, PartialEq)]
enum Call {
    /// `detect_into` refilling one `Contacts`.
    Into,
    /// `detect`, new lists each call.
    Fresh,
    /// `detect_view`, the records left unread.
    View,
    /// `detect_view`, a word of every record read.
    ViewRead,
    /// `detect_into` with the records in one submission, refilling a second `Contacts`.
    Whole,
}

impl Call {
    const ALL: [Call; 5] = [
        Call::Into,
        Call::Fresh,
        Call::View,
        Call::ViewRead,
        Call::Whole,
    ];
}

/// Times `detect` on a built (or not yet built) detector: warm-up per `sampling` plus two
/// untimed calls (the first also builds; both size the readback guess), then rounds of calls.
///
/// # Errors
/// As [`Detector::detect`].
pub async fn time_detect(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    sampling: Sampling,
) -> Result<DetectTimes> {
    det.detect(device, queue).await?;
    let warmup = match sampling.warmup {
        w @ WarmUp::Settle { .. } => warm_up(det, device, queue, w).await?,
        WarmUp::Frames(_) => WarmupLog {
            frames: 1,
            settled: true,
            ..Default::default()
        },
    };
    let mut contacts = det.detect(device, queue).await?;
    let mut whole_contacts = contacts.clone();
    let chunked = det.config().chunked_readback;
    let (trips0, sorts0) = (det.second_trips(), det.host_sorts());
    // Per call kind (see `Call`), its rounds of timed calls.
    let mut rounds: [Vec<Vec<Duration>>; 5] = Default::default();
    let mut phases: [Vec<Duration>; 3] = Default::default();
    let mut whole_phases: [Vec<Duration>; 3] = Default::default();
    let mut readback_chunks = 1;
    let (started, mut done) = (Instant::now(), 0);
    for _ in 0..sampling.rounds {
        let mut this: [Vec<Duration>; 5] = Default::default();
        for _ in 0..sampling.per_round() {
            if sampling.spent(started, done) {
                break;
            }
            done += 1;
            for (call, times) in Call::ALL.into_iter().zip(this.iter_mut()) {
                keep_warm(det, device, queue, warmup.last_frame).await?;
                let t0 = Instant::now();
                match call {
                    Call::Into => det.detect_into(device, queue, &mut contacts).await?,
                    // The last call's lists are dropped inside the timing, as a caller's would be.
                    Call::Fresh => drop(det.detect(device, queue).await?),
                    Call::View => drop(det.detect_view(device, queue).await?),
                    Call::ViewRead => {
                        std::hint::black_box(read_every_record(
                            &det.detect_view(device, queue).await?,
                        ));
                    }
                    Call::Whole => {
                        det.set_chunked_readback(None);
                        let r = det.detect_into(device, queue, &mut whole_contacts).await;
                        det.set_chunked_readback(chunked);
                        r?;
                    }
                }
                times.push(t0.elapsed());
                let p = det.last_detect_phases();
                let into = match call {
                    Call::Into => {
                        readback_chunks = p.readback_chunks;
                        &mut phases
                    }
                    Call::Whole => &mut whole_phases,
                    _ => continue,
                };
                for (all, d) in into.iter_mut().zip([p.record, p.wait, p.convert]) {
                    all.push(d);
                }
            }
        }
        for (all, round) in rounds.iter_mut().zip(this) {
            all.push(round);
        }
    }
    let [wall, fresh, view, view_read, whole] = rounds.map(|r| Stat::of(&r));
    let calls = (Call::ALL.len() * wall.runs).max(1) as f64;
    Ok(DetectTimes {
        round_trips: 1.0 + (det.second_trips() - trips0) as f64 / calls,
        host_sorts: (det.host_sorts() - sorts0) as f64 / calls,
        wall,
        fresh,
        view,
        view_read,
        phases: phases.map(|p| Stat::of(&[p])),
        whole,
        whole_phases: whole_phases.map(|p| Stat::of(&[p])),
        readback_chunks,
        warmup,
        contacts,
    })
}
