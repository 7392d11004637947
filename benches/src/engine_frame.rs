//! The engine path's frame without the GPU ordering (`Config::order_on_gpu` off): refit,
//! traverse and narrow phase, the contacts left in the narrow phase's order, as an engine
//! that reads them on the GPU records it. This is the work Newton's detector does (refit +
//! vertex-face + edge-edge into unordered slots), so it is the figure its time compares with;
//! `detect`'s frame adds the canonical order on top.

use pollster::block_on;

use crate::error::Result;
use crate::measure::GpuMeasured;
use crate::rows::{ms, EngineFrame};
use crate::Ctx;
use selvedge::{Config, Mesh, PassMode};

/// Times the unordered frame of `mesh` at `h` with `m`'s grown capacities (so no frame
/// overflows), and checks one frame's counts against `m`'s ordered contacts. Right after `m`'s
/// GPU timing, before any long host work (see [`Ctx::measure_gpu`]).
pub(crate) fn measure(ctx: &Ctx, mesh: &Mesh, h: f32, m: &GpuMeasured) -> Result<EngineFrame> {
    let (device, queue) = (&ctx.device, &ctx.queue);
    let mut det = ctx.detector_with(
        mesh,
        Config {
            capacities: Some(m.det.capacities()),
            order_on_gpu: false,
            ..Config::new(h)
        },
    )?;
    let mut encoder = device.create_command_encoder(&Default::default());
    det.record_build(&mut encoder, PassMode::Fused, None);
    let frame = det.record_frame(&mut encoder, None);
    queue.submit([encoder.finish()]);
    let c = block_on(det.wait_counts(device, frame))?;
    let counts = (c.vertex_face as usize, c.edge_edge as usize);
    let ordered = (m.found.vertex_face.len(), m.found.edge_edge.len());
    let gpu = ctx.time(&mut det, PassMode::Fused)?;
    let f = gpu.frame();
    let pass = |l: &str| ms(gpu.pass(l));
    Ok(EngineFrame {
        gpu_frame_ms: ms(f.median),
        gpu_frame_min_ms: ms(f.min),
        gpu_frame_wall_ms: ms(gpu.frame_wall.median),
        gpu_runs: f.runs,
        gpu_rounds: gpu.rounds,
        refit_ms: pass("selvedge.refit"),
        traverse_ms: pass("selvedge.traverse"),
        narrow_ms: pass("selvedge.narrow_phase"),
        vertex_face: counts.0,
        edge_edge: counts.1,
        exact: !c.overflowed() && c.contacts_exact(),
        same_counts: counts == ordered,
    })
}
