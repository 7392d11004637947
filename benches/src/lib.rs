//! The benchmark suite behind `selvedge bench` and `cargo bench`: the paper's tables, per-stage
//! GPU time, scaling, speed against accuracy, a peer crate, on whichever adapter is chosen.
//! Every timing is a median after warm-up; every speed figure comes with an accuracy figure
//! (exact comparison with the f64 brute force where it is affordable, GPU == CPU path above).

pub mod device;
pub mod error;
pub mod report;
pub mod soak;
pub mod timing;

use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use crate::error::Result;
use crate::timing::median;
use selvedge::cpu::{brute_force, CpuPipeline};
use selvedge::gpu;
use selvedge::{
    validate, Config, Contacts, Detector, Mesh, PassMode, Pipelines, Schedule, Topology,
};
use selvedge_scenes::{self as scene, Animation, FastFlap, FoldClosing};

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    pub adapter: Option<String>,
    /// Scaling sizes (triangles); empty: chosen from the adapter (smaller on software adapters).
    pub sizes: Vec<usize>,
    pub out: PathBuf,
    /// Timed runs per measurement (after warm-up).
    pub runs: usize,
    pub warmup: usize,
    /// Largest mesh checked against the f64 brute force (above: GPU == CPU path).
    pub max_oracle: usize,
    /// Smoke mode: smallest sizes, few runs (CI).
    pub quick: bool,
    /// Folder with the real frames (`*.ply`, searched recursively); None skips them.
    pub data: Option<PathBuf>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            adapter: None,
            sizes: vec![],
            out: PathBuf::from("bench-out"),
            runs: 20,
            warmup: 3,
            max_oracle: 300_000,
            quick: false,
            data: None,
        }
    }
}

fn ms(d: Duration) -> f64 {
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
    /// [`Contacts::fingerprint`] of the GPU and of the CPU path's results (determinism across
    /// runs and adapters: compare reports).
    pub fingerprint_gpu: String,
    pub fingerprint_cpu: String,
}

/// Per-pass GPU time and host wall time at one size.
#[derive(Clone, Debug, Serialize)]
pub struct StageRow {
    pub triangles: usize,
    /// (pass label, median GPU ms) from a pass-per-stage build and the frame's passes.
    pub passes: Vec<(String, f64)>,
    pub build_fused_gpu_ms: f64,
    pub build_fused_wall_ms: f64,
    pub build_dispatches: usize,
    pub frame_dispatches: usize,
    pub frame_gpu_ms: f64,
    pub frame_wall_ms: f64,
    /// The same mesh under [`Schedule::PER_LEVEL`] (one dispatch per level and stage), in the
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
    /// Its contacts equal the default schedule's (fingerprint).
    pub same_contacts: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct ScaleRow {
    pub triangles: usize,
    pub gpu_build_ms: f64,
    pub gpu_build_wall_ms: f64,
    pub gpu_refit_ms: f64,
    pub gpu_frame_ms: f64,
    pub gpu_frame_wall_ms: f64,
    pub cpu_build_ms: f64,
    pub cpu_frame_ms: f64,
    pub gpu_bytes_per_triangle: f64,
    pub pairs: usize,
    pub contacts: usize,
    pub accuracy: Accuracy,
}

/// One method on one animated scene: time per frame against recall.
#[derive(Clone, Debug, Serialize)]
pub struct AccuracyPoint {
    pub scene: String,
    pub method: String,
    pub h: f64,
    pub ms_per_frame: f64,
    /// Found / true contacts at the frame times (discrete truth, f64 brute force).
    pub recall: f64,
    /// Found / contacts at any sub-step between frames (steps of at most h/2 of vertex travel:
    /// what a swept test would catch).
    pub recall_swept: f64,
    /// Found contacts farther than h + band.
    pub extra: usize,
    pub true_contacts: usize,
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
    pub gpu_frame_ms: f64,
    pub gpu_frame_wall_ms: f64,
    pub cpu_build_ms: f64,
    pub cpu_frame_ms: f64,
    pub pairs: usize,
    pub contacts: usize,
    pub accuracy: Accuracy,
}

#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub date: String,
    pub adapter: AdapterReport,
    pub cpu_threads: usize,
    pub runs: usize,
    pub scene: String,
    pub paper: Vec<PaperRow>,
    pub stages: Vec<StageRow>,
    pub scaling: Vec<ScaleRow>,
    pub speed_accuracy: Vec<AccuracyPoint>,
    pub stale: Vec<StaleRow>,
    pub peers: Vec<PeerRow>,
    pub real: Vec<RealRow>,
    pub notes: Vec<String>,
}

/// The paper's Tables 1-3 (ms): build GPU, CPU; refit GPU, CPU; traversal GPU, CPU.
pub const PAPER: [(usize, [f64; 6]); 3] = [
    (2_244, [23.94, 5.71, 0.16e-3, 0.31e-3, 1.19, 10.28]),
    (27_030, [59.12, 45.18, 0.18e-3, 1.28e-3, 12.52, 162.92]),
    (35_992, [120.0, 980.0, 0.35e-3, 4.81e-3, 410.0, 8650.0]),
];

struct Ctx {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipelines: Arc<Pipelines>,
    opts: Options,
    bar: ProgressBar,
}

/// h for the generated cloth: half the median edge (dense contact, as the paper's scenes).
fn thickness(mesh: &Mesh) -> f32 {
    0.5 * scene::median_edge_length(mesh)
}

impl Ctx {
    fn detector(&self, mesh: &Mesh, h: f32, ownership: bool) -> Result<Detector> {
        self.detector_with(
            mesh,
            Config {
                ownership,
                read_pairs: true,
                ..Config::new(h)
            },
        )
    }

    fn detector_with(&self, mesh: &Mesh, config: Config) -> Result<Detector> {
        Detector::new(
            &self.device,
            &self.queue,
            self.pipelines.clone(),
            mesh,
            config,
        )
        .map_err(Into::into)
    }

    /// GPU contacts with the outputs already grown to fit (so timing runs never overflow).
    fn gpu_contacts(&self, det: &mut Detector) -> Result<Contacts> {
        Ok(pollster::block_on(det.detect(&self.device, &self.queue))?)
    }

    fn time(&self, det: &mut Detector, mode: PassMode) -> Result<timing::GpuTimes> {
        pollster::block_on(timing::time_gpu(
            det,
            &self.device,
            &self.queue,
            mode,
            self.opts.warmup,
            // Big meshes: fewer runs (each is milliseconds of GPU work already).
            if det.plan().shape.triangles > 1_000_000 {
                self.opts.runs.min(7)
            } else {
                self.opts.runs
            },
        ))
        .map_err(Into::into)
    }

    /// CPU path medians: (build, refit, traverse, narrow, contacts).
    fn time_cpu(
        &self,
        mesh: &Mesh,
        h: f32,
        runs: usize,
    ) -> (Duration, Duration, Duration, Duration, Contacts) {
        let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).expect("valid scene");
        let c = timing::time_cpu(&topo, &mesh.positions, h, runs);
        let s = c.stages;
        (c.build, s.refit, s.traverse, s.narrow_phase, c.contacts)
    }

    fn accuracy(&self, mesh: &Mesh, h: f32, found: &Contacts, cpu: &Contacts) -> Accuracy {
        let band = validate::band(&mesh.positions, h);
        if mesh.num_triangles() <= self.opts.max_oracle {
            let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).expect("valid scene");
            let oracle = brute_force::contacts(mesh, &topo, h as f64, band);
            let c = validate::compare_with_oracle(found, &oracle, band);
            Accuracy {
                against: "brute force (f64)".into(),
                missing: c.missing.len(),
                extra: c.extra.len(),
                borderline: c.borderline,
                band,
            }
        } else {
            // Too big for the oracle: the CPU path is the reference, and every difference is
            // measured in f64 to tell a real miss from a band case.
            let c = validate::compare_with_reference(found, cpu, mesh, h as f64, band);
            Accuracy {
                against: "cpu path (differences measured in f64)".into(),
                missing: c.missing.len(),
                extra: c.extra.len(),
                borderline: c.borderline,
                band,
            }
        }
    }
}

fn total_contacts(c: &Contacts) -> usize {
    c.vertex_face.len() + c.edge_edge.len()
}

/// Runs the suite and writes `report.md`, `report.json` and the SVG charts into `opts.out`.
///
/// # Errors
/// No adapter, device errors, I/O errors.
pub fn run(opts: Options) -> Result<Report> {
    let (adapter, device, queue, pipelines) =
        pollster::block_on(device::open(opts.adapter.as_deref()))?;
    let info = adapter.get_info();
    let software = info.device_type == wgpu::DeviceType::Cpu;
    let mut opts = opts;
    if opts.quick {
        opts.runs = opts.runs.min(3);
        opts.warmup = 1;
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
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}")
            .expect("template"),
    );
    let ctx = Ctx {
        device,
        queue,
        pipelines,
        opts: opts.clone(),
        bar,
    };
    let timestamps = ctx
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY);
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
        scene: "folded cloth (scene::folded_cloth, seed 1), h = half the median edge".into(),
        paper: vec![],
        stages: vec![],
        scaling: vec![],
        speed_accuracy: vec![],
        stale: vec![],
        peers: vec![],
        real: vec![],
        notes: vec![],
    };
    if !timestamps {
        report.notes.push(
            "adapter lacks TIMESTAMP_QUERY: GPU columns are host wall time (submit + wait)".into(),
        );
    }
    let paper_sizes: Vec<_> = if opts.quick {
        PAPER[..1].to_vec()
    } else {
        PAPER.to_vec()
    };
    let sa_triangles = if opts.quick {
        1_000
    } else if software {
        4_000
    } else {
        16_000
    };
    ctx.bar
        .set_length((paper_sizes.len() + 2 * opts.sizes.len() + 2 + 1) as u64);

    for (paper_k, paper_ms) in paper_sizes {
        ctx.bar
            .set_message(format!("paper table, {paper_k} triangles"));
        let mesh = scene::folded_cloth(paper_k, 1);
        let h = thickness(&mesh);
        let mut det = ctx.detector(&mesh, h, true)?;
        let found = ctx.gpu_contacts(&mut det)?;
        let t = ctx.time(&mut det, PassMode::Fused)?;
        let (cb, cr, ct, cn, cpu) = ctx.time_cpu(&mesh, h, opts.runs.min(10));
        let pick = |gpu: Duration, wall: Duration| ms(if timestamps { gpu } else { wall });
        report.paper.push(PaperRow {
            paper_triangles: paper_k,
            triangles: mesh.num_triangles(),
            gpu_build_ms: pick(t.build_gpu, t.build_wall),
            cpu_build_ms: ms(cb),
            gpu_refit_ms: ms(t.pass("selvedge.refit")),
            cpu_refit_ms: ms(cr),
            gpu_traverse_ms: ms(t.pass("selvedge.traverse")),
            cpu_traverse_ms: ms(ct),
            gpu_narrow_ms: ms(t.pass("selvedge.narrow_phase")),
            cpu_narrow_ms: ms(cn),
            paper_ms,
            contacts: total_contacts(&found),
            accuracy: ctx.accuracy(&mesh, h, &found, &cpu),
            fingerprint_gpu: found.fingerprint(),
            fingerprint_cpu: cpu.fingerprint(),
        });
        ctx.bar.inc(1);
    }
    // Written after every section, so a run cut short still leaves its figures.
    report::write(&report, &opts.out)?;

    for &k in &opts.sizes {
        ctx.bar.set_message(format!("scaling, {k} triangles"));
        let mesh = scene::folded_cloth(k, 1);
        let h = thickness(&mesh);
        let mut det = match ctx.detector(&mesh, h, true) {
            Ok(d) => d,
            Err(e) => {
                report.notes.push(format!("{k} triangles skipped: {e}"));
                ctx.bar.inc(2);
                continue;
            }
        };
        let found = match ctx.gpu_contacts(&mut det) {
            Ok(f) => f,
            Err(e) => {
                report.notes.push(format!("{k} triangles skipped: {e}"));
                ctx.bar.inc(2);
                continue;
            }
        };
        let t = ctx.time(&mut det, PassMode::Fused)?;
        let (cb, cr, ct, cn, cpu) =
            ctx.time_cpu(&mesh, h, if k > 1_000_000 { 2 } else { 5.min(opts.runs) });
        report.scaling.push(ScaleRow {
            triangles: mesh.num_triangles(),
            gpu_build_ms: ms(t.build_gpu),
            gpu_build_wall_ms: ms(t.build_wall),
            gpu_refit_ms: ms(t.pass("selvedge.refit")),
            gpu_frame_ms: ms(t.frame_gpu),
            gpu_frame_wall_ms: ms(t.frame_wall),
            cpu_build_ms: ms(cb),
            cpu_frame_ms: ms(cr + ct + cn),
            gpu_bytes_per_triangle: det.gpu_bytes() as f64 / mesh.num_triangles() as f64,
            pairs: found.triangle_pairs.len(),
            contacts: total_contacts(&found),
            accuracy: ctx.accuracy(&mesh, h, &found, &cpu),
        });
        ctx.bar.inc(1);
        ctx.bar
            .set_message(format!("per-stage and peer, {k} triangles"));
        let split = ctx.time(&mut det, PassMode::PerStage)?;
        let mut flat = ctx.detector_with(
            &mesh,
            Config {
                schedule: Schedule::PER_LEVEL,
                ..Config::new(h)
            },
        )?;
        let same_contacts = ctx.gpu_contacts(&mut flat)?.same_sets(&found);
        let tf = ctx.time(&mut flat, PassMode::Fused)?;
        let per_level = ScheduleRow {
            build_gpu_ms: ms(if timestamps {
                tf.build_gpu
            } else {
                tf.build_wall
            }),
            build_dispatches: flat.plan().build_dispatches(),
            refit_gpu_ms: ms(tf.pass("selvedge.refit")),
            frame_gpu_ms: ms(if timestamps {
                tf.frame_gpu
            } else {
                tf.frame_wall
            }),
            frame_dispatches: flat.plan().frame_dispatches(),
            same_contacts,
        };
        drop(flat);
        report.stages.push(StageRow {
            triangles: mesh.num_triangles(),
            passes: split
                .passes
                .iter()
                .map(|(l, d)| (l.to_string(), ms(*d)))
                .collect(),
            build_fused_gpu_ms: ms(t.build_gpu),
            build_fused_wall_ms: ms(t.build_wall),
            build_dispatches: det.plan().build_dispatches(),
            frame_dispatches: det.plan().frame_dispatches(),
            frame_gpu_ms: ms(t.frame_gpu),
            frame_wall_ms: ms(t.frame_wall),
            per_level,
        });
        report
            .peers
            .push(peer(&mesh, h, &found, &t, timestamps, cb + cr + ct));
        ctx.bar.inc(1);
    }

    if let Some(dir) = &opts.data {
        real_frames(&ctx, dir, &mut report)?;
        report::write(&report, &opts.out)?;
    }

    ctx.bar.set_message("speed vs accuracy (fold closing)");
    let fold = FoldClosing::new(sa_triangles, 12);
    speed_accuracy(&ctx, &fold, &mut report)?;
    ctx.bar.inc(1);
    report::write(&report, &opts.out)?;
    ctx.bar.set_message("speed vs accuracy (fast flap)");
    let flap = FastFlap::new(sa_triangles);
    speed_accuracy(&ctx, &flap, &mut report)?;
    ctx.bar.inc(1);
    ctx.bar.finish_with_message("writing report");
    report::write(&report, &opts.out)?;
    Ok(report)
}

/// Real frames with h = a tenth of their median edge (their contacts are dense already).
fn real_frames(ctx: &Ctx, dir: &std::path::Path, report: &mut Report) -> Result<()> {
    let mut files = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "ply") {
                files.push(p);
            }
        }
    }
    files.sort();
    // One frame per scene: skip the second frame of each t/t+1 pair and the tiny cases.
    let keep = [
        "cloth_ball92.ply",
        "227.ply",
        "3036.ply",
        "326.ply",
        "balls16_18.ply",
        "bunny.ply",
    ];
    for path in files
        .into_iter()
        .filter(|p| keep.iter().any(|k| p.ends_with(k)))
    {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        ctx.bar.set_message(format!("real frame {name}"));
        let mesh = match selvedge_scenes::mesh_io::load_mesh(&path) {
            Ok(m) => m.mesh,
            Err(e) => {
                report.notes.push(format!("{name}: {e}"));
                continue;
            }
        };
        let h = 0.1 * scene::median_edge_length(&mesh);
        let mut det = ctx.detector(&mesh, h, true)?;
        let found = match ctx.gpu_contacts(&mut det) {
            Ok(f) => f,
            Err(e) => {
                report.notes.push(format!("{name}: {e}"));
                continue;
            }
        };
        let t = ctx.time(&mut det, PassMode::Fused)?;
        let (cb, cr, ct, cn, cpu) = ctx.time_cpu(&mesh, h, 3);
        report.real.push(RealRow {
            name,
            triangles: mesh.num_triangles(),
            h: h as f64,
            gpu_build_ms: ms(t.build_gpu),
            gpu_frame_ms: ms(t.frame_gpu),
            gpu_frame_wall_ms: ms(t.frame_wall),
            cpu_build_ms: ms(cb),
            cpu_frame_ms: ms(cr + ct + cn),
            pairs: found.triangle_pairs.len(),
            contacts: total_contacts(&found),
            accuracy: ctx.accuracy(&mesh, h, &found, &cpu),
        });
    }
    Ok(())
}

/// parry3d's BVH over the same inflated boxes: binned build + parallel self-traversal.
fn peer(
    mesh: &Mesh,
    h: f32,
    found: &Contacts,
    t: &timing::GpuTimes,
    timestamps: bool,
    cpu: Duration,
) -> PeerRow {
    use parry3d::bounding_volume::Aabb;
    use parry3d::math::Vector;
    use parry3d::partitioning::{Bvh, BvhBuildStrategy};
    let boxes: Vec<Aabb> = mesh
        .triangles
        .iter()
        .map(|t| {
            let (lo, hi) = selvedge::cpu::refit::triangle_box(
                t.map(|v| mesh.positions[v as usize]),
                h * 0.5,
                selvedge::low_level::types::PAD_REL,
            );
            Aabb::new(
                Vector::new(lo[0], lo[1], lo[2]),
                Vector::new(hi[0], hi[1], hi[2]),
            )
        })
        .collect();
    let mut times = vec![];
    let mut pairs = vec![];
    for _ in 0..4 {
        let t0 = Instant::now();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        pairs = bvh.traverse_bvtt_single_tree_parallel::<false>();
        times.push(t0.elapsed());
    }
    let mut ours: Vec<(u32, u32)> = found.pair_keys();
    let mut theirs: Vec<(u32, u32)> = pairs.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    ours.sort_unstable();
    theirs.sort_unstable();
    theirs.dedup();
    let gpu_bp = if timestamps {
        t.pass("selvedge.refit") + t.pass("selvedge.traverse")
    } else {
        t.frame_wall
    };
    PeerRow {
        triangles: mesh.num_triangles(),
        parry_ms: ms(median(times)),
        cpu_ms: ms(cpu),
        gpu_ms: ms(gpu_bp),
        gpu_rebuild_ms: ms(if timestamps {
            t.build_gpu
        } else {
            t.build_wall
        } + gpu_bp),
        same_pairs: ours == theirs,
        pairs: ours.len(),
    }
}

type Keys = HashSet<[u32; 4]>;

/// VF keys as [v, f, MAX, MAX] and EE keys as-is, in one set.
fn keys(c: &Contacts) -> Keys {
    c.vf_keys()
        .into_iter()
        .map(|(v, f)| [v, f, u32::MAX, u32::MAX])
        .chain(c.ee_keys())
        .collect()
}

fn oracle_keys(o: &brute_force::Oracle, below: f64) -> Keys {
    o.vertex_face
        .iter()
        .filter(|x| x.1 <= below)
        .map(|((v, f), _)| [*v, *f, u32::MAX, u32::MAX])
        .chain(o.edge_edge.iter().filter(|x| x.1 <= below).map(|x| x.0))
        .collect()
}

struct Truth {
    sure: Keys,
    allowed: Keys,
    swept: Keys,
}

fn speed_accuracy(ctx: &Ctx, anim: &dyn Animation, report: &mut Report) -> Result<()> {
    let rest = anim.mesh().clone();
    let topo = Topology::new(rest.num_vertices(), &rest.triangles)?;
    let e = scene::median_edge_length(&rest);
    let frames = 12u32;
    let positions: Vec<Vec<[f32; 3]>> = (0..=frames)
        .map(|f| {
            let mut p = vec![];
            anim.positions(f, &mut p);
            p
        })
        .collect();
    let mesh_at = |f: usize| Mesh::new(positions[f].clone(), rest.triangles.clone());
    let lerp = |a: &[[f32; 3]], b: &[[f32; 3]], s: f32| -> Vec<[f32; 3]> {
        a.iter()
            .zip(b)
            .map(|(p, q)| std::array::from_fn(|i| p[i] + (q[i] - p[i]) * s))
            .collect()
    };
    for rel_h in [0.25f32, 0.5, 1.0] {
        let h = rel_h * e;
        let band = validate::band(&positions[0], h);
        // Truth per frame (f64 brute force) and over 8 sub-steps since the previous frame.
        let mut truth = vec![];
        let mut bf_times = vec![];
        for f in 1..=frames as usize {
            let t0 = Instant::now();
            let o = brute_force::contacts(&mesh_at(f), &topo, h as f64, band);
            bf_times.push(t0.elapsed());
            // Sub-steps fine enough that no vertex moves more than h/2 between two of them.
            let travel = positions[f - 1]
                .iter()
                .zip(&positions[f])
                .map(|(p, q)| (0..3).map(|i| (q[i] - p[i]).abs()).fold(0.0, f32::max))
                .fold(0.0, f32::max);
            let steps = ((travel / (0.5 * h)).ceil() as usize).clamp(2, 256);
            let mut swept = oracle_keys(&o, h as f64);
            for s in 1..steps {
                let m = Mesh::new(
                    lerp(&positions[f - 1], &positions[f], s as f32 / steps as f32),
                    rest.triangles.clone(),
                );
                swept.extend(oracle_keys(
                    &brute_force::contacts(&m, &topo, h as f64, 0.0),
                    h as f64,
                ));
            }
            truth.push(Truth {
                sure: oracle_keys(&o, h as f64 - band),
                allowed: oracle_keys(&o, h as f64 + band),
                swept,
            });
        }
        let mut points: Vec<(String, Vec<Duration>, Vec<Keys>)> = vec![];
        // brute force itself
        points.push((
            "brute force f64 (CPU)".into(),
            bf_times.clone(),
            truth.iter().map(|t| t.allowed.clone()).collect(),
        ));
        // CPU path, rebuild every frame
        let mut times = vec![];
        let mut found = vec![];
        for p in &positions[1..] {
            let t0 = Instant::now();
            let mut cpu = CpuPipeline::new(&topo, p, true);
            let (raw, _) = cpu.frame(&topo, p, h);
            let c = raw.into_contacts();
            times.push(t0.elapsed());
            found.push(keys(&c));
        }
        points.push(("CPU path, rebuild each frame".into(), times, found));
        // GPU variants
        for (name, rebuild, ownership) in [
            ("GPU, rebuild each frame", true, true),
            ("GPU, refit only (built at frame 0)", false, true),
            ("GPU, no R-triangle ownership (+dedup)", false, false),
        ] {
            let mut det = ctx.detector(&mesh_at(0), h, ownership)?;
            ctx.gpu_contacts(&mut det)?;
            let mut times = vec![];
            let mut found = vec![];
            for (f, p) in positions.iter().enumerate().skip(1) {
                det.set_positions(&ctx.queue, p)?;
                let t0 = Instant::now();
                if rebuild {
                    det.request_rebuild();
                }
                let c = pollster::block_on(det.detect(&ctx.device, &ctx.queue))?;
                times.push(t0.elapsed());
                found.push(keys(&c));
                if rel_h == 0.5 && rebuild {
                    report.stale.push(StaleRow {
                        scene: anim.name().into(),
                        frame: f as u32,
                        refit_pairs: 0,
                        rebuild_pairs: c.triangle_pairs.len(),
                        refit_ms: 0.0,
                        rebuild_ms: ms(*times.last().unwrap()),
                        refit_box_area: 0.0,
                        rebuild_box_area: box_area(&det, ctx),
                    });
                } else if rel_h == 0.5 && ownership {
                    if let Some(row) = report
                        .stale
                        .iter_mut()
                        .find(|r| r.scene == anim.name() && r.frame == f as u32)
                    {
                        row.refit_pairs = c.triangle_pairs.len();
                        row.refit_ms = ms(*times.last().unwrap());
                        row.refit_box_area = box_area(&det, ctx);
                    }
                }
            }
            points.push((name.into(), times, found));
        }
        for (method, times, found) in points {
            let (mut hit, mut total, mut hit_s, mut total_s, mut extra) = (0, 0, 0, 0, 0);
            for (t, f) in truth.iter().zip(&found) {
                hit += t.sure.iter().filter(|k| f.contains(*k)).count();
                total += t.sure.len();
                hit_s += t.swept.iter().filter(|k| f.contains(*k)).count();
                total_s += t.swept.len();
                extra += f.iter().filter(|k| !t.allowed.contains(*k)).count();
            }
            report.speed_accuracy.push(AccuracyPoint {
                scene: anim.name().into(),
                method,
                h: h as f64,
                ms_per_frame: ms(median(times)),
                recall: if total == 0 {
                    1.0
                } else {
                    hit as f64 / total as f64
                },
                recall_swept: if total_s == 0 {
                    1.0
                } else {
                    hit_s as f64 / total_s as f64
                },
                extra,
                true_contacts: total,
            });
        }
    }
    Ok(())
}

/// Sum of internal node box areas: how loose the tree is (grows as a refit-only tree goes stale).
fn box_area(det: &Detector, ctx: &Ctx) -> f64 {
    let n = det.plan().shape.internal_nodes() as usize;
    if n == 0 {
        return 0.0;
    }
    let size = (n * 32) as u64;
    let bytes = pollster::block_on(gpu::copy_and_read(
        &ctx.device,
        &ctx.queue,
        &det.buffers().nodes,
        size,
    ))
    .unwrap_or_default();
    let nodes: Vec<selvedge::low_level::types::Node> = bytemuck::pod_collect_to_vec(&bytes);
    nodes
        .iter()
        .map(|nd| {
            let d: [f64; 3] = std::array::from_fn(|i| (nd.hi[i] - nd.lo[i]) as f64);
            2.0 * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0])
        })
        .sum()
}
