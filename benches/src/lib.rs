//! The benchmark suite behind `selvedge bench` and `cargo bench`: the paper's tables, scaling
//! with per-stage GPU time, Newton's two-sheet scenes, a peer crate, real frames, and speed
//! against accuracy, on whichever adapter is chosen. One file per section; [`measure`] is the
//! per-mesh sequence they share (detector, contacts, end-to-end `detect`, GPU time, CPU time,
//! accuracy). Every timing is a median (and minimum) after warm-up, with its run count; every
//! speed figure comes with an accuracy figure (exact comparison with the f64 brute force
//! where it is affordable, GPU == CPU path above).

mod ccd;
pub mod device;
mod engine_frame;
pub mod error;
pub mod measure;
pub mod newton;
mod paper;
mod peer;
mod real_frames;
pub mod report;
mod report_charts;
pub mod rows;
mod scaling;
pub mod soak;
mod speed_accuracy;
pub mod timing;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

use crate::error::Result;
pub use crate::rows::*;
use crate::timing::{Sampling, WarmUp};
use selvedge::Pipelines;

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    pub adapter: Option<String>,
    /// Scaling sizes (triangles); empty: chosen from the adapter (smaller on software adapters).
    pub sizes: Vec<usize>,
    pub out: PathBuf,
    /// Timed runs per measurement (after warm-up; split into rounds on hardware adapters).
    pub runs: usize,
    /// Largest mesh checked against the f64 brute force (above: GPU == CPU path).
    pub max_oracle: usize,
    /// Smoke mode: smallest sizes, few runs (CI).
    pub quick: bool,
    /// Folder with the real frames (`*.ply`, searched recursively); None skips them.
    pub data: Option<PathBuf>,
    /// Wall-time budget for the whole suite: once spent, the remaining sections (and sizes)
    /// are skipped with a note, and the report is still written.
    pub budget: Option<Duration>,
    /// Which sections to run, by key ([`SECTIONS`]); empty: every one. The others are noted
    /// in the report as not selected (a suite longer than one call on a shared machine runs in
    /// two).
    pub sections: Vec<String>,
}

/// The suite's sections, in order: (key for [`Options::sections`], name in the report).
pub const SECTIONS: [(&str, &str); 5] = [
    ("paper", "paper tables"),
    ("peers", "peer scenes"),
    ("scaling", "scaling, per-stage and peer"),
    ("real", "real frames"),
    ("speed", "speed vs accuracy"),
];

impl Default for Options {
    fn default() -> Self {
        Self {
            adapter: None,
            sizes: vec![],
            out: PathBuf::from("bench-out"),
            runs: 20,
            max_oracle: 300_000,
            quick: false,
            data: None,
            budget: None,
            sections: vec![],
        }
    }
}

/// The paper's Tables 1-3 (ms): build GPU, CPU; refit GPU, CPU; traversal GPU, CPU.
pub const PAPER: [(usize, [f64; 6]); 3] = [
    (2_244, [23.94, 5.71, 0.16e-3, 0.31e-3, 1.19, 10.28]),
    (27_030, [59.12, 45.18, 0.18e-3, 1.28e-3, 12.52, 162.92]),
    (35_992, [120.0, 980.0, 0.35e-3, 4.81e-3, 410.0, 8650.0]),
];

/// What every section works with: the device, the options, the sampling and the clock.
pub struct Ctx {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub pipelines: Arc<Pipelines>,
    pub opts: Options,
    pub software: bool,
    pub timestamps: bool,
    /// Warm-up and rounds for this adapter, with `opts.runs` runs.
    pub sampling: Sampling,
    bar: ProgressBar,
    started: Instant,
}

impl Ctx {
    /// Whether the suite's time budget is spent (sections skip what is left).
    pub fn over_budget(&self) -> bool {
        self.opts.budget.is_some_and(|b| self.started.elapsed() > b)
    }
    fn step(&self, msg: String) {
        self.bar.set_message(msg);
    }
    fn done(&self) {
        self.bar.inc(1);
    }
}

/// A section of the suite: fills its part of the report.
type Section = fn(&Ctx, &mut Report) -> Result<()>;

/// Runs the suite and writes `report.md`, `report.json` and the SVG charts into `opts.out`
/// (after every section, so a run cut short still leaves its figures).
///
/// # Errors
/// No adapter, device errors, I/O errors.
pub fn run(opts: Options) -> Result<Report> {
    let started = Instant::now();
    let (adapter, device, queue, pipelines) =
        pollster::block_on(device::open(opts.adapter.as_deref()))?;
    let info = adapter.get_info();
    let software = info.device_type == wgpu::DeviceType::Cpu;
    let mut opts = opts;
    if opts.quick {
        opts.runs = opts.runs.min(3);
    }
    if opts.sizes.is_empty() {
        opts.sizes = match (opts.quick, software) {
            (true, _) => vec![2_000],
            (false, true) => vec![2_000, 8_000, 36_000, 100_000],
            (false, false) => vec![
                2_000, 8_000, 36_000, 128_000, 512_000, 1_000_000, 2_000_000, 4_000_000,
            ],
        };
    }
    let mut sampling = Sampling::for_adapter(&info, opts.runs);
    if opts.quick {
        sampling.rounds = 1;
        sampling.warmup = WarmUp::Frames(1);
    }
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}")
            .expect("template"),
    );
    let timestamps = device.features().contains(wgpu::Features::TIMESTAMP_QUERY);
    let ctx = Ctx {
        device,
        queue,
        pipelines,
        opts: opts.clone(),
        software,
        timestamps,
        sampling,
        bar,
        started,
    };
    let mut report = Report {
        date: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
        adapter: AdapterReport {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver: info.driver.clone(),
            driver_info: info.driver_info.clone(),
            timestamps,
        },
        cpu_threads: rayon::current_num_threads(),
        runs: opts.runs,
        sampling: SamplingReport {
            warmup: match sampling.warmup {
                WarmUp::Frames(n) => format!("{n} frame(s), submitted and waited for"),
                WarmUp::Settle { tolerance, max } => format!(
                    "batches of frames back to back (one submission each) until a batch's \
                     per-frame GPU median is within {:.0}% of the previous one's (at most {} s); \
                     each timed run and timed detect call right after ~4 ms of frames back to \
                     back (keeps the clock from falling between single submissions)",
                    tolerance * 100.0,
                    max.as_secs_f64()
                ),
            },
            rounds: sampling.rounds,
            runs: sampling.runs,
            max_s: sampling.max.map(|d| d.as_secs_f64()),
        },
        scene: "folded cloth (scene::folded_cloth, seed 1), h = half the median edge".into(),
        paper: vec![],
        stages: vec![],
        scaling: vec![],
        peer_scenes: vec![],
        published: newton::published(),
        speed_accuracy: vec![],
        stale: vec![],
        ccd: vec![],
        peers: vec![],
        real: vec![],
        sections: vec![],
        notes: vec![],
    };
    if !timestamps {
        report.notes.push(
            "adapter lacks TIMESTAMP_QUERY: GPU columns are host wall time (submit + wait)".into(),
        );
    }
    let steps = paper::sizes(&ctx).len()
        + 2 * opts.sizes.len()
        + newton::scenes(&ctx).len()
        + 2
        + usize::from(opts.data.is_some());
    ctx.bar.set_length(steps as u64);
    let runs: [Section; 5] = [
        paper::run,
        newton::run,
        scaling::run,
        real_frames::run,
        speed_accuracy::run,
    ];
    for ((key, name), section) in SECTIONS.into_iter().zip(runs) {
        if !opts.sections.is_empty() && !opts.sections.iter().any(|s| s == key) {
            report
                .notes
                .push(format!("{name}: not selected (--sections)"));
            continue;
        }
        if ctx.over_budget() {
            report
                .notes
                .push(format!("{name}: skipped (the time budget was spent)"));
            continue;
        }
        let t0 = Instant::now();
        section(&ctx, &mut report)?;
        report.sections.push(SectionTime {
            section: name.into(),
            seconds: t0.elapsed().as_secs_f64(),
        });
        report::write(&report, &opts.out)?;
    }
    report.sections.push(SectionTime {
        section: "total".into(),
        seconds: started.elapsed().as_secs_f64(),
    });
    ctx.bar.finish_with_message("writing report");
    report::write(&report, &opts.out)?;
    Ok(report)
}
