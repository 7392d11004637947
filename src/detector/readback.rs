//! Counters and records from the GPU to the host, and [`Detector::detect`], the one-call frame.

use super::Detector;
use crate::config::{OverflowPolicy, PassMode};
use crate::contacts::{Contacts, RawContacts};
use crate::error::{Error, Result};
use crate::gpu::read_buffer;
use crate::types::{
    GpuEdgeEdge, GpuVertexFace, C_EE, C_FLAGS, C_PAIRS, C_VF, C_VISITS, NUM_COUNTERS,
};

/// Counter values after a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    pub pairs: u32,
    pub vertex_face: u32,
    pub edge_edge: u32,
    pub flags: u32,
    /// Nodes the traversal tested (its cost; grows as a refitted tree goes stale).
    pub visits: u32,
}

impl Detector {
    /// Counters of the last submitted frame.
    ///
    /// # Errors
    /// Mapping errors (device lost).
    pub async fn counts(&self, device: &wgpu::Device) -> Result<Counts> {
        let bytes = read_buffer(
            device,
            &self.buffers.counters_readback,
            4 * NUM_COUNTERS as u64,
        )
        .await?;
        let c: &[u32] = bytemuck::cast_slice(&bytes);
        Ok(Counts {
            pairs: c[C_PAIRS],
            vertex_face: c[C_VF],
            edge_edge: c[C_EE],
            flags: c[C_FLAGS],
            visits: c[C_VISITS],
        })
    }

    /// Reads back the records of the last submitted frame (unsorted, as written).
    ///
    /// # Errors
    /// [`Error::Overflow`] (the exact count needed), [`Error::NonFiniteOnGpu`], mapping errors.
    pub async fn read_raw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RawContacts> {
        let c = self.counts(device).await?;
        self.read_records(device, queue, c).await
    }

    /// The records of the last frame, given its counters (read once by the caller).
    async fn read_records(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        c: Counts,
    ) -> Result<RawContacts> {
        self.check(&c)?;
        let b = &self.buffers;
        let parts = [
            (&b.pairs, 8 * c.pairs as u64),
            (&b.vertex_face, 24 * c.vertex_face as u64),
            (&b.edge_edge, 32 * c.edge_edge as u64),
        ];
        let total: u64 = parts.iter().map(|p| p.1).sum();
        // Grow-only staging, so steady-state readback allocates nothing either.
        if self.readback.as_ref().is_none_or(|r| r.size() < total) {
            self.readback = Some(crate::gpu::staging(
                device,
                "selvedge.readback",
                total.next_power_of_two(),
            ));
        }
        let stage = self.readback.as_ref().expect("staging");
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("selvedge.readback"),
        });
        let mut offset = 0;
        for (buf, size) in parts {
            if size > 0 {
                encoder.copy_buffer_to_buffer(buf, 0, stage, offset, size);
            }
            offset += size;
        }
        queue.submit([encoder.finish()]);
        let bytes = read_buffer(device, stage, offset).await?;
        let (p, rest) = bytes.split_at(parts[0].1 as usize);
        let (vf, ee) = rest.split_at(parts[1].1 as usize);
        Ok(RawContacts {
            pairs: bytemuck::pod_collect_to_vec::<u8, [u32; 2]>(p),
            vertex_face: bytemuck::pod_collect_to_vec::<u8, GpuVertexFace>(vf),
            edge_edge: bytemuck::pod_collect_to_vec::<u8, GpuEdgeEdge>(ee),
        })
    }

    /// Everything in one call: builds if needed, runs a frame, reads back canonical contacts;
    /// on overflow grows and reruns (or errors, per [`OverflowPolicy`]). One submission per try.
    ///
    /// # Errors
    /// As [`Detector::read_raw`].
    pub async fn detect(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Contacts> {
        Ok(self.detect_raw(device, queue).await?.into_contacts())
    }

    /// [`Detector::detect`] without sorting (for throughput measurements and A/B checks).
    ///
    /// # Errors
    /// As [`Detector::read_raw`].
    pub async fn detect_raw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RawContacts> {
        loop {
            // wgpu errors of this call (a lost device, say) come back as errors, not panics.
            let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("selvedge.detect"),
            });
            if !self.built {
                self.record_build(&mut encoder, PassMode::Fused, None);
            }
            self.record_frame(&mut encoder, None);
            queue.submit([encoder.finish()]);
            if let Some(e) = scope.pop().await {
                return Err(Error::Wgpu {
                    context: "recording a frame".into(),
                    message: e.to_string(),
                });
            }
            let c = self.counts(device).await?;
            match self.read_records(device, queue, c).await {
                Err(Error::Overflow { .. }) if self.config.overflow == OverflowPolicy::Regrow => {
                    self.regrow(device, queue, &c)?;
                }
                r => {
                    if r.is_ok() {
                        self.observe_visits(c.visits);
                    }
                    return r;
                }
            }
        }
    }
}
