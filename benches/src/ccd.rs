//! CCD in the bench: the continuous variant of a scene's frames for the speed-vs-accuracy
//! chart, and one step timed with CCD against the same step discrete (GPU frame time and
//! `detect()` end to end), side by side.

use std::time::{Duration, Instant};

use crate::error::Result;
use crate::rows::{CcdRow, Report};
use crate::timing::{time_detect, time_gpu};
use crate::Ctx;
use selvedge::{Config, Contacts, Detector, Mesh, PassMode};

fn ccd_config(h: f32) -> Config {
    Config {
        ccd: true,
        ..Config::new(h)
    }
}

/// Per frame f >= 1, the step from frame f - 1 to f with CCD: both position uploads and
/// `detect`, timed together; the contacts (CCD lists over the step, proximity at its start).
pub(crate) fn frames(
    ctx: &Ctx,
    rest: &Mesh,
    positions: &[Vec<[f32; 3]>],
    h: f32,
) -> Result<(Vec<Duration>, Vec<Contacts>)> {
    let first = Mesh::new(positions[0].clone(), rest.triangles.clone());
    let mut det = ctx.detector_with(&first, ccd_config(h))?;
    pollster::block_on(det.detect(&ctx.device, &ctx.queue))?;
    let (mut times, mut found) = (vec![], vec![]);
    for w in positions.windows(2) {
        let t0 = Instant::now();
        det.set_positions(&ctx.queue, &w[0])?;
        det.write_end_positions(&ctx.queue, &w[1])?;
        let c = pollster::block_on(det.detect(&ctx.device, &ctx.queue))?;
        times.push(t0.elapsed());
        found.push(c);
    }
    Ok((times, found))
}

/// One step (frame `f - 1` to `f`) timed discrete and with CCD, on the same tree shape.
pub(crate) fn frame_row(
    ctx: &Ctx,
    scene: &str,
    rest: &Mesh,
    positions: &[Vec<[f32; 3]>],
    f: usize,
    h: f32,
    report: &mut Report,
) -> Result<()> {
    let start = Mesh::new(positions[f - 1].clone(), rest.triangles.clone());
    let measure = |det: &mut Detector| -> Result<(f64, f64, bool, Contacts)> {
        let d = pollster::block_on(time_detect(det, &ctx.device, &ctx.queue, ctx.sampling))?;
        let t = pollster::block_on(time_gpu(
            det,
            &ctx.device,
            &ctx.queue,
            PassMode::Fused,
            ctx.sampling,
        ))?;
        let ms = |s: &crate::timing::Stat| s.median.as_secs_f64() * 1e3;
        Ok((ms(t.frame()), ms(&d.wall), t.has_timestamps, d.contacts))
    };
    let mut discrete = ctx.detector_with(&start, Config::new(h))?;
    let (frame_discrete, detect_discrete, timestamps, _) = measure(&mut discrete)?;
    let mut ccd = ctx.detector_with(&start, ccd_config(h))?;
    ccd.write_end_positions(&ctx.queue, &positions[f])?;
    let (frame_ccd, detect_ccd, _, c) = measure(&mut ccd)?;
    report.ccd.push(CcdRow {
        scene: scene.into(),
        triangles: rest.num_triangles(),
        h: h as f64,
        step: f as u32,
        frame_gpu_timestamps: timestamps,
        discrete_frame_ms: frame_discrete,
        ccd_frame_ms: frame_ccd,
        discrete_detect_ms: detect_discrete,
        ccd_detect_ms: detect_ccd,
        impacts: c.vertex_face_ccd.len() + c.edge_edge_ccd.len(),
    });
    Ok(())
}
