//! What the suite reports: one struct per table row, and the [`Report`] that holds them
//! (serialized as `report.json`; field names are kept across versions, new ones added).

use serde::Serialize;

use crate::timing::{CpuRuns, DetectTimes, GpuTimes, Stat};

pub(crate) fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[derive(Clone, Debug, Serialize)]
pub struct AdapterReport {
    pub name: String,
    pub backend: String,
    pub device_type: String,
    pub driver: String,
    pub driver_info: String,
    pub timestamps: bool,
}

/// How every GPU figure was sampled (see [`crate::timing`]).
#[derive(Clone, Debug, Default, Serialize)]
pub struct SamplingReport {
    /// "sustained batches until within 5% (at most 2 s)" or "1 frame".
    pub warmup: String,
    pub rounds: usize,
    /// Timed runs per measurement (fewer above 1M triangles: see each row's counts).
    pub runs: usize,
    /// A measurement stops after this many seconds (and at least three runs), if set.
    pub max_s: Option<f64>,
}

/// Exactness of one measured configuration.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Accuracy {
    /// "brute force" or "cpu path" (what the GPU was compared with).
    pub against: String,
    pub missing: usize,
    pub extra: usize,
    pub borderline: usize,
    pub band: f64,
}

/// The per-frame figures every scaling, Newton and real-frame row carries (flattened into
/// the row's JSON).
#[derive(Clone, Debug, Default, Serialize)]
pub struct FrameFigures {
    /// End-to-end [`selvedge::Detector::detect`] on a contacts-only detector
    /// (`Config::new(h)`): host wall time of warm calls, median and minimum over `detect_runs`.
    pub detect_wall_ms: f64,
    pub detect_wall_min_ms: f64,
    /// `detect` with new lists each call, interleaved with the `detect_into` calls above.
    pub detect_fresh_ms: f64,
    pub detect_fresh_min_ms: f64,
    /// `detect_view()` (records read in place), interleaved with `detect_wall`'s calls.
    pub detect_view_ms: f64,
    pub detect_view_min_ms: f64,
    /// `detect_view()` reading a word of every record before the view drops, interleaved
    /// the same way.
    pub detect_view_read_ms: f64,
    pub detect_view_read_min_ms: f64,
    /// Medians of `detect_into`'s phases: record + submit, wait (GPU, copy, mapping), convert.
    pub detect_phases_ms: [f64; 3],
    /// `detect_into()` with the records in one submission (`Config::chunked_readback` None),
    /// interleaved with `detect_wall`'s calls, and its phases.
    pub detect_whole_ms: f64,
    pub detect_whole_min_ms: f64,
    pub detect_whole_phases_ms: [f64; 3],
    /// Readback submissions of `detect_wall`'s last call (1 + the chunks past the first).
    pub readback_chunks: u32,
    pub detect_runs: usize,
    /// Submit-and-wait trips per `detect` (1 + second trips per call).
    pub round_trips: f64,
    /// Share of `detect` calls that ordered their results on the host.
    pub host_sorts_per_detect: f64,
    /// One frame on the GPU (refit + traverse + narrow phase + canonical order): timestamps
    /// (host wall time where the adapter has none), median and minimum over `gpu_runs`.
    pub gpu_frame_ms: f64,
    pub gpu_frame_min_ms: f64,
    /// Host wall time of that frame (record + submit + wait, no readback of records).
    pub gpu_frame_wall_ms: f64,
    pub gpu_runs: usize,
    pub gpu_rounds: usize,
    /// The frame's GPU median in each round (a clock regime change shows here).
    pub gpu_round_medians_ms: Vec<f64>,
    pub warmup_frames: usize,
    pub warmup_ms: f64,
    pub warmup_settled: bool,
    /// The CPU path's frame (refit + traverse + narrow phase + host sort), same machine.
    pub cpu_frame_ms: f64,
    pub cpu_frame_min_ms: f64,
    pub cpu_frame_runs: usize,
}

impl FrameFigures {
    pub(crate) fn new(gpu: &GpuTimes, detect: &DetectTimes, cpu: &CpuRuns) -> Self {
        let f: &Stat = gpu.frame();
        Self {
            detect_wall_ms: ms(detect.wall.median),
            detect_wall_min_ms: ms(detect.wall.min),
            detect_fresh_ms: ms(detect.fresh.median),
            detect_fresh_min_ms: ms(detect.fresh.min),
            detect_view_ms: ms(detect.view.median),
            detect_view_min_ms: ms(detect.view.min),
            detect_view_read_ms: ms(detect.view_read.median),
            detect_view_read_min_ms: ms(detect.view_read.min),
            detect_phases_ms: detect.phases.each_ref().map(|p| ms(p.median)),
            detect_whole_ms: ms(detect.whole.median),
            detect_whole_min_ms: ms(detect.whole.min),
            detect_whole_phases_ms: detect.whole_phases.each_ref().map(|p| ms(p.median)),
            readback_chunks: detect.readback_chunks,
            detect_runs: detect.wall.runs,
            round_trips: detect.round_trips,
            host_sorts_per_detect: detect.host_sorts,
            gpu_frame_ms: ms(f.median),
            gpu_frame_min_ms: ms(f.min),
            gpu_frame_wall_ms: ms(gpu.frame_wall.median),
            gpu_runs: f.runs,
            gpu_rounds: gpu.rounds,
            gpu_round_medians_ms: f.round_medians.iter().map(|d| ms(*d)).collect(),
            warmup_frames: gpu.warmup.frames,
            warmup_ms: ms(gpu.warmup.elapsed),
            warmup_settled: gpu.warmup.settled,
            cpu_frame_ms: ms(cpu.frame.median),
            cpu_frame_min_ms: ms(cpu.frame.min),
            cpu_frame_runs: cpu.frame.runs,
        }
    }
}

/// Tables 1-3 of the paper: build, refit and traversal, GPU against the CPU path.
#[derive(Clone, Debug, Serialize)]
pub struct PaperRow {
    pub paper_triangles: usize,
    pub triangles: usize,
    pub gpu_build_ms: f64,
    pub cpu_build_ms: f64,
    pub gpu_refit_ms: f64,
    pub cpu_refit_ms: f64,
    pub gpu_traverse_ms: f64,
    pub cpu_traverse_ms: f64,
    pub gpu_narrow_ms: f64,
    pub cpu_narrow_ms: f64,
    /// The paper's (GTX 1080 Ti, i7-7700K, 2024): build GPU/CPU, refit GPU/CPU, traversal GPU/CPU.
    pub paper_ms: [f64; 6],
    pub contacts: usize,
    pub accuracy: Accuracy,
    /// [`selvedge::Contacts::fingerprint`] of the GPU and of the CPU path's results
    /// (determinism across runs and adapters: compare reports).
    pub fingerprint_gpu: String,
    pub fingerprint_cpu: String,
}

/// Per-pass GPU time and host wall time at one size.
#[derive(Clone, Debug, Serialize)]
pub struct StageRow {
    pub scene: String,
    pub triangles: usize,
    /// (pass label, median GPU ms) from a pass-per-stage build and the frame's passes.
    pub passes: Vec<(String, f64)>,
    /// Per pass label recorded more than once in that build, its median GPU ms at each
    /// occurrence in recording order (the levels, top-down).
    pub levels: Vec<(String, Vec<f64>)>,
    pub build_fused_gpu_ms: f64,
    pub build_fused_wall_ms: f64,
    pub build_dispatches: usize,
    pub frame_dispatches: usize,
    pub frame_gpu_ms: f64,
    pub frame_wall_ms: f64,
    /// The same mesh under `Schedule::PER_LEVEL` (one dispatch per level and stage), in the
    /// same run: what the fewer-dispatch schedule saves on this adapter.
    pub per_level: ScheduleRow,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct ScheduleRow {
    pub build_gpu_ms: f64,
    pub build_dispatches: usize,
    pub refit_gpu_ms: f64,
    pub frame_gpu_ms: f64,
    pub frame_dispatches: usize,
    /// Its contacts equal the default schedule's.
    pub same_contacts: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct ScaleRow {
    pub triangles: usize,
    pub gpu_build_ms: f64,
    pub gpu_build_wall_ms: f64,
    pub gpu_refit_ms: f64,
    pub cpu_build_ms: f64,
    pub gpu_bytes_per_triangle: f64,
    pub pairs: usize,
    pub contacts: usize,
    pub accuracy: Accuracy,
    #[serde(flatten)]
    pub frame: FrameFigures,
}

/// One method on one animated scene: time per frame against recall.
#[derive(Clone, Debug, Serialize)]
pub struct AccuracyPoint {
    pub scene: String,
    pub method: String,
    pub h: f64,
    /// Median per frame: end to end (GPU: positions upload + `detect`, contacts only; CPU
    /// path: build + frame + host sort; brute force: the whole oracle).
    pub ms_per_frame: f64,
    pub frames: usize,
    /// Found / true contacts at the frame times (discrete truth, f64 brute force). None for
    /// the brute force itself, which is that truth (it is never graded against itself).
    pub recall: Option<f64>,
    /// Found / contacts at any sub-step between frames (steps of at most h/2 of vertex travel:
    /// what a swept test would catch). The brute force at the frame times is graded here too:
    /// the sub-steps are a reference other than itself.
    pub recall_swept: f64,
    /// Found contacts farther than h + band (None for the brute force: see `recall`).
    pub extra: Option<usize>,
    pub true_contacts: usize,
}

/// One step of a scene timed discrete and with CCD (same detector shape, same step).
#[derive(Clone, Debug, Serialize)]
pub struct CcdRow {
    pub scene: String,
    pub triangles: usize,
    pub h: f64,
    /// The step ends at this frame.
    pub step: u32,
    /// Frame times are GPU timestamps (else host wall time of record + submit + wait).
    pub frame_gpu_timestamps: bool,
    pub discrete_frame_ms: f64,
    pub ccd_frame_ms: f64,
    /// `detect()` end to end, median.
    pub discrete_detect_ms: f64,
    pub ccd_detect_ms: f64,
    /// Vertex-face + edge-edge impacts CCD reported over the step.
    pub impacts: usize,
}

/// Refit-only against rebuild over frames of motion: tree quality vs time.
#[derive(Clone, Debug, Serialize)]
pub struct StaleRow {
    pub scene: String,
    pub frame: u32,
    pub refit_pairs: usize,
    pub rebuild_pairs: usize,
    pub refit_ms: f64,
    pub rebuild_ms: f64,
    pub refit_box_area: f64,
    pub rebuild_box_area: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct PeerRow {
    pub triangles: usize,
    /// parry3d `Bvh` (binned build + parallel self-traversal), CPU, all cores.
    pub parry_ms: f64,
    /// selvedge CPU path, broad phase only (build + refit + traverse).
    pub cpu_ms: f64,
    /// selvedge GPU, broad phase per frame (refit + traverse; timestamps, else wall).
    pub gpu_ms: f64,
    /// selvedge GPU, rebuild + refit + traverse.
    pub gpu_rebuild_ms: f64,
    pub same_pairs: bool,
    pub pairs: usize,
}

/// A real frame from a public test suite (static proximity at its own h).
#[derive(Clone, Debug, Serialize)]
pub struct RealRow {
    pub name: String,
    pub triangles: usize,
    pub h: f64,
    pub gpu_build_ms: f64,
    pub cpu_build_ms: f64,
    pub pairs: usize,
    pub contacts: usize,
    pub accuracy: Accuracy,
    #[serde(flatten)]
    pub frame: FrameFigures,
}

/// Newton's two-sheet scenes (see [`crate::newton`]).
#[derive(Clone, Debug, Serialize)]
pub struct PeerSceneRow {
    pub scene: String,
    pub triangles: usize,
    pub h: f64,
    pub gpu_build_ms: f64,
    /// (pass label, median GPU ms) of the frame: refit, traverse, narrow phase, canonical order.
    pub passes: Vec<(String, f64)>,
    pub vertex_face: usize,
    pub edge_edge: usize,
    /// The peer's counts for the scene (vertex-face, edge-edge), where published.
    pub check: Option<(usize, usize)>,
    /// GPU counts equal the peer's.
    pub matches_check: Option<bool>,
    /// CPU path counts equal the peer's.
    pub cpu_matches_check: Option<bool>,
    pub accuracy: Accuracy,
    /// The peer (Newton, Warp BVH) and its own time per detection on its card (see `published`).
    pub peer: String,
    pub peer_ms: Option<f64>,
    #[serde(flatten)]
    pub frame: FrameFigures,
    /// The same frame without the GPU ordering (see [`EngineFrame`]), unless it failed (a
    /// note says why).
    pub engine_frame: Option<EngineFrame>,
}

/// The engine path's frame without the GPU ordering (`Config::order_on_gpu` off: refit,
/// traverse, narrow phase), the work a peer's unordered detector does. GPU times: medians of
/// `gpu_rounds` × `gpu_runs` (timestamps; host wall where the adapter has none).
#[derive(Clone, Debug, Default, Serialize)]
pub struct EngineFrame {
    pub gpu_frame_ms: f64,
    pub gpu_frame_min_ms: f64,
    /// Host wall time of the frame: record + submit + wait, no readback of records.
    pub gpu_frame_wall_ms: f64,
    pub gpu_runs: usize,
    pub gpu_rounds: usize,
    pub refit_ms: f64,
    pub traverse_ms: f64,
    pub narrow_ms: f64,
    /// One frame's counts.
    pub vertex_face: usize,
    pub edge_edge: usize,
    /// Nothing overflowed or was cut short: the counts are exact.
    pub exact: bool,
    /// The counts equal the ordered frame's contacts.
    pub same_counts: bool,
}

/// A figure quoted from another project (not measured here): which card, which date.
#[derive(Clone, Debug, Serialize)]
pub struct Published {
    pub what: String,
    pub card: String,
    pub date: String,
    pub figures: String,
}

#[derive(Clone, Debug, Serialize)]
pub struct SectionTime {
    pub section: String,
    pub seconds: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub date: String,
    pub adapter: AdapterReport,
    pub cpu_threads: usize,
    pub runs: usize,
    pub sampling: SamplingReport,
    pub scene: String,
    pub paper: Vec<PaperRow>,
    pub stages: Vec<StageRow>,
    pub scaling: Vec<ScaleRow>,
    pub peer_scenes: Vec<PeerSceneRow>,
    pub published: Vec<Published>,
    pub speed_accuracy: Vec<AccuracyPoint>,
    pub stale: Vec<StaleRow>,
    pub ccd: Vec<CcdRow>,
    pub peers: Vec<PeerRow>,
    pub real: Vec<RealRow>,
    pub sections: Vec<SectionTime>,
    pub notes: Vec<String>,
}
