//! Speed against accuracy on two animated scenes (a fold closing, a fast flap): each method's
//! end-to-end time per frame against its recall (f64 brute force at the frame times, and at
//! sub-steps between frames), and refit-only against rebuild over the frames.

use std::collections::HashSet;
use std::time::{Duration, Instant};

use crate::error::Result;
use crate::rows::{ms, AccuracyPoint, Report, StaleRow};
use crate::timing::median;
use crate::Ctx;
use selvedge::cpu::{brute_force, CpuPipeline};
use selvedge::{gpu, validate, Config, Contacts, Detector, Mesh, Topology};
use selvedge_scenes::{self as scene, Animation, FastFlap, FoldClosing};

/// The brute force's method name (it is the discrete truth: not graded against itself).
pub const BRUTE_FORCE: &str = "brute force f64 (CPU)";

pub(crate) fn run(ctx: &Ctx, report: &mut Report) -> Result<()> {
    let triangles = if ctx.opts.quick {
        1_000
    } else if ctx.software {
        4_000
    } else {
        16_000
    };
    ctx.step("speed vs accuracy (fold closing)".into());
    scene_points(ctx, &FoldClosing::new(triangles, 12), report)?;
    ctx.done();
    if ctx.over_budget() {
        report
            .notes
            .push("speed vs accuracy: fast flap skipped (time budget spent)".into());
        return Ok(());
    }
    crate::report::write(report, &ctx.opts.out)?;
    ctx.step("speed vs accuracy (fast flap)".into());
    scene_points(ctx, &FastFlap::new(triangles), report)?;
    ctx.done();
    Ok(())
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

/// The same for CCD's impacts over the step that ends at the frame.
fn ccd_keys(c: &Contacts) -> Keys {
    c.vf_ccd_keys()
        .into_iter()
        .map(|(v, f)| [v, f, u32::MAX, u32::MAX])
        .chain(c.ee_ccd_keys())
        .collect()
}

/// Method name of the CCD point.
pub const CCD: &str = "GPU, CCD over each step (swept boxes, refit only)";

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

fn lerp(a: &[[f32; 3]], b: &[[f32; 3]], s: f32) -> Vec<[f32; 3]> {
    a.iter()
        .zip(b)
        .map(|(p, q)| std::array::from_fn(|i| p[i] + (q[i] - p[i]) * s))
        .collect()
}

/// Truth per frame (f64 brute force) and over sub-steps since the previous frame, fine
/// enough that no vertex moves more than h/2 between two of them; and the brute force's times.
fn truth(
    rest: &Mesh,
    topo: &Topology,
    positions: &[Vec<[f32; 3]>],
    h: f32,
) -> (Vec<Truth>, Vec<Duration>) {
    let mesh_at = |p: &[[f32; 3]]| Mesh::new(p.to_vec(), rest.triangles.clone());
    let (mut out, mut times) = (vec![], vec![]);
    for f in 1..positions.len() {
        // The band of this frame's scale (the cloth moves).
        let mesh = mesh_at(&positions[f]);
        let band = validate::band(&[&mesh], h);
        let t0 = Instant::now();
        let o = brute_force::contacts(&mesh, topo, h as f64, band);
        times.push(t0.elapsed());
        let travel = positions[f - 1]
            .iter()
            .zip(&positions[f])
            .map(|(p, q)| (0..3).map(|i| (q[i] - p[i]).abs()).fold(0.0, f32::max))
            .fold(0.0, f32::max);
        let steps = ((travel / (0.5 * h)).ceil() as usize).clamp(2, 256);
        let mut swept = oracle_keys(&o, h as f64);
        for s in 1..steps {
            let m = mesh_at(&lerp(
                &positions[f - 1],
                &positions[f],
                s as f32 / steps as f32,
            ));
            swept.extend(oracle_keys(
                &brute_force::contacts(&m, topo, h as f64, 0.0),
                h as f64,
            ));
        }
        out.push(Truth {
            sure: oracle_keys(&o, h as f64 - band),
            allowed: oracle_keys(&o, h as f64 + band),
            swept,
        });
    }
    (out, times)
}

fn scene_points(ctx: &Ctx, anim: &dyn Animation, report: &mut Report) -> Result<()> {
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
    for rel_h in [0.25f32, 0.5, 1.0] {
        let h = rel_h * e;
        let (truth, bf_times) = truth(&rest, &topo, &positions, h);
        // (method, times, found keys; None: the reference itself)
        let mut points: Vec<(String, Vec<Duration>, Option<Vec<Keys>>)> = vec![];
        points.push((BRUTE_FORCE.into(), bf_times, None));
        // CPU path, rebuild every frame
        let mut times = vec![];
        let mut found = vec![];
        for p in &positions[1..] {
            let t0 = Instant::now();
            let mut cpu = CpuPipeline::new(&topo, p, true);
            let raw = cpu.frame(&topo, p, h)?;
            let c = raw.into_contacts();
            times.push(t0.elapsed());
            found.push(keys(&c));
        }
        points.push(("CPU path, rebuild each frame".into(), times, Some(found)));
        for (name, rebuild, ownership) in [
            ("GPU, rebuild each frame", true, true),
            ("GPU, refit only (built at frame 0)", false, true),
            ("GPU, no R-triangle ownership (+dedup)", false, false),
        ] {
            let (times, found) = gpu_frames(
                ctx,
                anim,
                &rest,
                &positions,
                h,
                rebuild,
                ownership,
                rel_h == 0.5,
                report,
            )?;
            points.push((name.into(), times, Some(found)));
        }
        let (times, found) = crate::ccd::frames(ctx, &rest, &positions, h)?;
        let found = found.iter().map(ccd_keys).collect();
        points.push((CCD.into(), times, Some(found)));
        if rel_h == 0.5 {
            let mid = positions.len() / 2;
            crate::ccd::frame_row(ctx, anim.name(), &rest, &positions, mid, h, report)?;
        }
        for (method, times, found) in points {
            report.speed_accuracy.push(grade(
                anim.name(),
                method,
                h,
                times,
                found.as_deref(),
                &truth,
            ));
        }
    }
    Ok(())
}

/// One GPU variant over the frames: per frame, upload the positions and `detect` (contacts
/// only), timed together. At h = half edge the refit/rebuild rows of `report.stale` are filled.
#[allow(clippy::too_many_arguments)]
fn gpu_frames(
    ctx: &Ctx,
    anim: &dyn Animation,
    rest: &Mesh,
    positions: &[Vec<[f32; 3]>],
    h: f32,
    rebuild: bool,
    ownership: bool,
    stale: bool,
    report: &mut Report,
) -> Result<(Vec<Duration>, Vec<Keys>)> {
    let first = Mesh::new(positions[0].clone(), rest.triangles.clone());
    let mut det = ctx.detector_with(
        &first,
        Config {
            ownership,
            ..Config::new(h)
        },
    )?;
    let mut c = pollster::block_on(det.detect(&ctx.device, &ctx.queue))?;
    let (mut times, mut found) = (vec![], vec![]);
    for (f, p) in positions.iter().enumerate().skip(1) {
        let t0 = Instant::now();
        det.set_positions(&ctx.queue, p)?;
        if rebuild {
            det.request_rebuild();
        }
        pollster::block_on(det.detect_into(&ctx.device, &ctx.queue, &mut c))?;
        let t = t0.elapsed();
        times.push(t);
        found.push(keys(&c));
        if !stale {
            continue;
        }
        let pairs = pollster::block_on(det.counts(&ctx.device))?.pairs as usize;
        if rebuild {
            report.stale.push(StaleRow {
                scene: anim.name().into(),
                frame: f as u32,
                refit_pairs: 0,
                rebuild_pairs: pairs,
                refit_ms: 0.0,
                rebuild_ms: ms(t),
                refit_box_area: 0.0,
                rebuild_box_area: box_area(&det, ctx),
            });
        } else if ownership {
            if let Some(row) = report
                .stale
                .iter_mut()
                .find(|r| r.scene == anim.name() && r.frame == f as u32)
            {
                row.refit_pairs = pairs;
                row.refit_ms = ms(t);
                row.refit_box_area = box_area(&det, ctx);
            }
        }
    }
    Ok((times, found))
}

/// A method's point: recall against the truth at the frame times and at the sub-steps.
/// `found` None is the brute force itself: graded only against the sub-steps.
fn grade(
    scene: &str,
    method: String,
    h: f32,
    times: Vec<Duration>,
    found: Option<&[Keys]>,
    truth: &[Truth],
) -> AccuracyPoint {
    let ratio = |hit: usize, total: usize| {
        if total == 0 {
            1.0
        } else {
            hit as f64 / total as f64
        }
    };
    let (mut hit, mut total, mut hit_s, mut total_s, mut extra) = (0, 0, 0, 0, 0);
    for (i, t) in truth.iter().enumerate() {
        // The brute force's own answer at the frame time is `allowed` (all within h + band).
        let f = found.map_or(&t.allowed, |f| &f[i]);
        hit += t.sure.iter().filter(|k| f.contains(*k)).count();
        total += t.sure.len();
        hit_s += t.swept.iter().filter(|k| f.contains(*k)).count();
        total_s += t.swept.len();
        extra += f.iter().filter(|k| !t.allowed.contains(*k)).count();
    }
    let graded = found.is_some();
    AccuracyPoint {
        scene: scene.into(),
        method,
        h: h as f64,
        frames: times.len(),
        ms_per_frame: ms(median(times)),
        recall: graded.then(|| ratio(hit, total)),
        recall_swept: ratio(hit_s, total_s),
        extra: graded.then_some(extra),
        true_contacts: total,
    }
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
