//! Scaling over mesh sizes on the folded cloth: end-to-end `detect` beside the GPU frame and
//! the CPU path, per-stage GPU time, the `Schedule::PER_LEVEL` comparison, and the parry3d
//! peer row of each size.

use crate::error::Result;
use crate::measure::{same_contacts, Measured, Reference};
use crate::paper::thickness;
use crate::rows::{ms, Report, ScaleRow, ScheduleRow, StageRow};
use crate::Ctx;
use selvedge::{Config, PassMode, Schedule};
use selvedge_scenes as scene;

pub(crate) fn run(ctx: &Ctx, report: &mut Report) -> Result<()> {
    for &k in &ctx.opts.sizes {
        if ctx.over_budget() {
            report.notes.push(format!(
                "scaling: {k} triangles skipped (time budget spent)"
            ));
            continue;
        }
        ctx.step(format!("scaling, {k} triangles"));
        let mesh = scene::folded_cloth(k, 1);
        let h = thickness(&mesh);
        let mut m = match ctx.measure(&mesh, h, Reference::Auto) {
            Ok(m) => m,
            Err(e) => {
                report.notes.push(format!("{k} triangles skipped: {e}"));
                ctx.done();
                ctx.done();
                continue;
            }
        };
        report.scaling.push(scale_row(&mesh, &m));
        ctx.done();
        ctx.step(format!("per-stage and peer, {k} triangles"));
        report
            .stages
            .push(stage_row(ctx, "folded cloth", &mesh, h, &mut m)?);
        let t = &m.gpu;
        report.peers.push(crate::peer::row(
            &mesh,
            h,
            &m.found,
            t,
            m.cpu.build + m.cpu.stages.refit + m.cpu.stages.traverse,
        ));
        ctx.done();
    }
    Ok(())
}

fn scale_row(mesh: &selvedge::Mesh, m: &Measured) -> ScaleRow {
    let t = &m.gpu;
    ScaleRow {
        triangles: mesh.num_triangles(),
        gpu_build_ms: ms(t.build().median),
        gpu_build_wall_ms: ms(t.build_wall.median),
        gpu_refit_ms: ms(t.pass("selvedge.refit")),
        cpu_build_ms: ms(m.cpu.build),
        gpu_bytes_per_triangle: m.det.gpu_bytes() as f64 / mesh.num_triangles() as f64,
        pairs: m.found.triangle_pairs.len(),
        contacts: m.contacts(),
        accuracy: m.accuracy.clone(),
        frame: m.frame(),
    }
}

/// Per-pass times from a pass-per-stage build, and the same mesh under `Schedule::PER_LEVEL`.
pub(crate) fn stage_row(
    ctx: &Ctx,
    scene: &str,
    mesh: &selvedge::Mesh,
    h: f32,
    m: &mut Measured,
) -> Result<StageRow> {
    let split = ctx.time(&mut m.det, PassMode::PerStage)?;
    let mut flat = ctx.detector_with(
        mesh,
        Config {
            schedule: Schedule::PER_LEVEL,
            ..Config::new(h)
        },
    )?;
    let got = pollster::block_on(flat.detect(&ctx.device, &ctx.queue))?;
    let same = same_contacts(&got, &m.found);
    let tf = ctx.time(&mut flat, PassMode::Fused)?;
    let per_level = ScheduleRow {
        build_gpu_ms: ms(tf.build().median),
        build_dispatches: flat.plan().build_dispatches(),
        refit_gpu_ms: ms(tf.pass("selvedge.refit")),
        frame_gpu_ms: ms(tf.frame().median),
        frame_dispatches: flat.plan().frame_dispatches(),
        same_contacts: same,
    };
    let t = &m.gpu;
    let mut levels: Vec<(String, Vec<f64>)> = Vec::new();
    for &(l, d) in &split.build_sequence {
        match levels.iter_mut().find(|(n, _)| n == l) {
            Some((_, v)) => v.push(ms(d)),
            None => levels.push((l.to_string(), vec![ms(d)])),
        }
    }
    levels.retain(|(_, v)| v.len() > 1);
    Ok(StageRow {
        scene: scene.into(),
        triangles: mesh.num_triangles(),
        levels,
        passes: split
            .passes
            .iter()
            .map(|(l, d)| (l.to_string(), ms(*d)))
            .collect(),
        build_fused_gpu_ms: ms(t.build_gpu.median),
        build_fused_wall_ms: ms(t.build_wall.median),
        build_dispatches: m.det.plan().build_dispatches(),
        frame_dispatches: m.det.plan().frame_dispatches(),
        frame_gpu_ms: ms(t.frame_gpu.median),
        frame_wall_ms: ms(t.frame_wall.median),
        per_level,
    })
}
