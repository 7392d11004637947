//! Frames in flight: each recorded frame copies its counters into a slot of a small ring of
//! mappable buffers, so the engine records frame N + 1 while N's counters are on their way, and
//! reads them without stalling the device.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

use super::readback::Counts;
use super::Detector;
use crate::error::{Error, Result};
use crate::sizes::Capacities;
use crate::types::{
    C_EE, C_EE_CCD, C_FLAGS, C_OEE, C_OEE_CCD, C_OFV, C_OFV_CCD, C_OPAIRS, C_OVF, C_OVF_CCD,
    C_PAIRS, C_VF, C_VF_CCD, C_VISITS, NUM_COUNTERS,
};

/// A frame recorded by [`Detector::record_frame`]: pass it to [`Detector::map_counts`] after
/// submitting, then to [`Detector::try_counts`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub u64);

const FREE: u8 = 0;
const RECORDED: u8 = 1;
const MAPPING: u8 = 2;
const MAPPED: u8 = 3;
const FAILED: u8 = 4;

/// Slots a detector starts with: enough for an engine's usual two or three frames in flight.
pub(super) const RING_START: usize = 3;
pub(super) const COUNTERS_BYTES: u64 = 4 * NUM_COUNTERS as u64;

pub(super) struct Slot {
    buffer: wgpu::Buffer,
    frame: u64,
    /// The capacities the frame was recorded with (a later grow does not change its meaning).
    capacities: Capacities,
    state: Arc<AtomicU8>,
    /// Fires when the mapping completes (for [`Detector::wait_counts`] on the web, where the
    /// browser, not a poll, runs the callback).
    done: Option<futures_channel::oneshot::Receiver<()>>,
}

impl Slot {
    pub(super) fn new(device: &wgpu::Device) -> Self {
        Self {
            buffer: crate::gpu::staging(device, "selvedge.counters_readback", COUNTERS_BYTES),
            frame: 0,
            capacities: Capacities::default(),
            state: Arc::new(AtomicU8::new(FREE)),
            done: None,
        }
    }
}

impl Detector {
    /// A free slot for frame `frame` (the ring grows when every slot is in flight).
    pub(super) fn claim_slot(&mut self, device: &wgpu::Device) -> wgpu::Buffer {
        let i = match self
            .ring
            .iter()
            .position(|s| s.state.load(Ordering::Acquire) == FREE)
        {
            Some(i) => i,
            None => {
                self.ring.push(Slot::new(device));
                self.ring.len() - 1
            }
        };
        self.frames += 1;
        let slot = &mut self.ring[i];
        slot.frame = self.frames;
        slot.capacities = self.capacities;
        slot.state.store(RECORDED, Ordering::Release);
        slot.buffer.clone()
    }

    /// The frame most recently recorded.
    pub fn last_frame(&self) -> FrameId {
        FrameId(self.frames)
    }

    fn slot(&mut self, frame: FrameId) -> Option<&mut Slot> {
        self.ring
            .iter_mut()
            .find(|s| s.frame == frame.0 && s.state.load(Ordering::Acquire) != FREE)
    }

    /// Starts reading `frame`'s counters. Call once, after submitting the encoder the frame was
    /// recorded in (a buffer cannot be mapped while a pending submission uses it).
    pub fn map_counts(&mut self, frame: FrameId) {
        let Some(slot) = self.slot(frame) else {
            return;
        };
        if slot.state.load(Ordering::Acquire) != RECORDED {
            return;
        }
        slot.state.store(MAPPING, Ordering::Release);
        let state = slot.state.clone();
        let (tx, rx) = futures_channel::oneshot::channel();
        slot.done = Some(rx);
        slot.buffer
            .slice(..COUNTERS_BYTES)
            .map_async(wgpu::MapMode::Read, move |r| {
                state.store(if r.is_ok() { MAPPED } else { FAILED }, Ordering::Release);
                let _ = tx.send(());
            });
    }

    /// `frame`'s counters if they have arrived, without waiting: natively it polls the device
    /// once without blocking; on the web the browser delivers them. The slot is free again after.
    ///
    /// # Errors
    /// [`Error::Poll`] if the mapping failed (device lost) or the frame has no counters in
    /// flight.
    pub fn try_counts(&mut self, device: &wgpu::Device, frame: FrameId) -> Result<Option<Counts>> {
        device
            .poll(wgpu::PollType::Poll)
            .map_err(|e| Error::Poll(e.to_string()))?;
        self.take_counts(frame)
    }

    /// Waits for `frame`'s counters (it maps them first if [`Detector::map_counts`] was not
    /// called).
    ///
    /// # Errors
    /// As [`Detector::try_counts`]; an unknown or already read frame is [`Error::Poll`].
    pub async fn wait_counts(&mut self, device: &wgpu::Device, frame: FrameId) -> Result<Counts> {
        self.wait_counts_until(device, frame, None).await
    }

    /// [`Detector::wait_counts`], polling only until `submission` (the one the frame was
    /// recorded in; None: the last) has run, so later submissions may still be running.
    pub(super) async fn wait_counts_until(
        &mut self,
        device: &wgpu::Device,
        frame: FrameId,
        submission: Option<wgpu::SubmissionIndex>,
    ) -> Result<Counts> {
        self.map_counts(frame);
        crate::gpu::poll_until(device, submission)?;
        if let Some(rx) = self.slot(frame).and_then(|s| s.done.take()) {
            // Natively the poll above already ran the callback; on the web this awaits it.
            let _ = rx.await;
        }
        self.take_counts(frame)?
            .ok_or_else(|| Error::Poll("the frame's counters never arrived".into()))
    }

    fn take_counts(&mut self, frame: FrameId) -> Result<Option<Counts>> {
        let Some(slot) = self.slot(frame) else {
            return Err(Error::Poll(format!(
                "frame {} has no counters in flight (read already, or never recorded)",
                frame.0
            )));
        };
        match slot.state.load(Ordering::Acquire) {
            MAPPED => {}
            FAILED => {
                slot.state.store(FREE, Ordering::Release);
                return Err(Error::Poll("mapping the frame's counters failed".into()));
            }
            _ => return Ok(None),
        }
        let counts = {
            let view = slot
                .buffer
                .slice(..COUNTERS_BYTES)
                .get_mapped_range()
                .map_err(|e| Error::Poll(e.to_string()))?;
            let c: [u32; NUM_COUNTERS] = bytemuck::pod_read_unaligned(&view);
            Counts {
                pairs: c[C_PAIRS],
                vertex_face: c[C_VF],
                edge_edge: c[C_EE],
                vertex_face_ccd: c[C_VF_CCD],
                edge_edge_ccd: c[C_EE_CCD],
                flags: c[C_FLAGS],
                visits: c[C_VISITS],
                cloth_object_pairs: c[C_OPAIRS],
                cloth_object_vf: c[C_OVF],
                cloth_object_fv: c[C_OFV],
                cloth_object_ee: c[C_OEE],
                cloth_object_vf_ccd: c[C_OVF_CCD],
                cloth_object_fv_ccd: c[C_OFV_CCD],
                cloth_object_ee_ccd: c[C_OEE_CCD],
                capacities: slot.capacities,
            }
        };
        slot.buffer.unmap();
        slot.done = None;
        slot.state.store(FREE, Ordering::Release);
        Ok(Some(counts))
    }
}
