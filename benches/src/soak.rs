//! Soak: many frames of refit + detect on a procedurally moving scene, checking that GPU and
//! host memory stay flat and that every `check_every`-th frame equals the CPU path.

use std::time::Instant;

use selvedge::cpu::CpuPipeline;
use selvedge::Result;
use selvedge::{Config, Detector, Pipelines, Topology};
use selvedge_scenes::{self as scene, Animation, Crumpling};

#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct SoakReport {
    pub frames: u32,
    pub triangles: usize,
    pub checked_frames: u32,
    pub mismatches: u32,
    pub first_mismatch: Option<u32>,
    pub rebuilds: usize,
    /// Device buffer memory (wgpu's internal counters) at the second checked frame and at the end.
    pub gpu_bytes_first: i64,
    pub gpu_bytes_last: i64,
    /// Live buffers (wgpu's internal counters) after the first frame and at the end.
    pub gpu_buffers_first: i64,
    pub gpu_buffers_last: i64,
    /// Resident host memory at the second checked frame and at the end.
    pub host_bytes_first: u64,
    pub host_bytes_last: u64,
    /// Growth of resident host memory from the baseline on, counting only the frames between
    /// CPU-path checks: what the detector's own frames add (a check's CPU path allocates on
    /// every rayon thread, and the allocator keeps some of it).
    pub host_bytes_growth_outside_checks: i64,
    pub seconds: f64,
}

/// Runs `frames` frames of a crumpling sheet (100 frames one way, then back), checking every
/// `check_every`-th frame against the CPU path. Mismatches are counted in the report
/// (`mismatches`, `first_mismatch`), not returned as errors.
///
/// # Errors
/// Any detector error.
pub fn soak(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipelines: std::sync::Arc<Pipelines>,
    triangles: usize,
    frames: u32,
    check_every: u32,
) -> Result<SoakReport> {
    let period = 100;
    let anim = Crumpling::new(triangles, period, 7);
    let rest = anim.mesh().clone();
    let h = 0.5 * scene::median_edge_length(&rest);
    let topo = Topology::new(rest.num_vertices(), &rest.triangles)?;
    let mut det = Detector::new(device, queue, pipelines, &rest, Config::new(h))?;
    let mut positions = Vec::new();
    let mut report = SoakReport {
        frames,
        triangles: rest.num_triangles(),
        ..Default::default()
    };
    let check_every = check_every.max(1);
    // Steady state once the motion has gone back and forth once: every size the outputs and
    // the grow-only readback staging need has been seen, so from then on nothing may grow.
    let baseline = if frames > 2 * period {
        2 * period
    } else {
        check_every.min(frames.saturating_sub(1))
    };
    // One `Contacts` refilled every frame, as an engine would: steady host memory.
    let mut got = selvedge::Contacts::default();
    // Resident bytes after the last check (from the baseline on).
    let mut since: Option<u64> = None;
    let grown = |from: u64| crate::timing::resident_bytes() as i64 - from as i64;
    let t0 = Instant::now();
    for f in 0..frames {
        // Back and forth so the motion never stops.
        let phase = f % (2 * period);
        anim.positions(
            if phase <= period {
                phase
            } else {
                2 * period - phase
            },
            &mut positions,
        );
        det.set_positions(queue, &positions)?;
        pollster::block_on(det.detect_into(device, queue, &mut got))?;
        if f == baseline {
            let c = device.get_internal_counters().hal;
            report.gpu_bytes_first = c.buffer_memory.read() as i64;
            report.gpu_buffers_first = c.buffers.read() as i64;
            report.host_bytes_first = crate::timing::resident_bytes();
            since = Some(report.host_bytes_first);
        }
        if f % check_every == 0 {
            if let Some(s) = since {
                report.host_bytes_growth_outside_checks += grown(s);
            }
            let mut cpu = CpuPipeline::new(&topo, &positions, true);
            let raw = cpu.frame(&topo, &positions, h)?;
            report.checked_frames += 1;
            // Contacts only: the detector reads no triangle pairs (`Config::read_pairs`).
            if !crate::measure::same_contacts(&raw.into_contacts(), &got) {
                report.mismatches += 1;
                report.first_mismatch.get_or_insert(f);
            }
            if since.is_some() {
                since = Some(crate::timing::resident_bytes());
            }
        }
    }
    if let Some(s) = since {
        report.host_bytes_growth_outside_checks += grown(s);
    }
    let c = device.get_internal_counters().hal;
    report.gpu_bytes_last = c.buffer_memory.read() as i64;
    report.gpu_buffers_last = c.buffers.read() as i64;
    report.host_bytes_last = crate::timing::resident_bytes();
    report.rebuilds = det.rebuilds_requested();
    report.seconds = t0.elapsed().as_secs_f64();
    Ok(report)
}
