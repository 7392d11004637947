//! GPU timestamps per compute pass (begin/end writes), where the device has TIMESTAMP_QUERY.

use std::time::Duration;

use crate::error::Result;

pub struct Profiler {
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    labels: Vec<&'static str>,
    capacity: u32,
    period_ns: f64,
}

impl Profiler {
    /// None when the device lacks TIMESTAMP_QUERY. `passes`: passes per recording at most.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, passes: u32) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let capacity = 2 * passes;
        let size = 8 * capacity as u64;
        Some(Self {
            query_set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("selvedge.timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: capacity,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("selvedge.timestamps_resolve"),
                size,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            readback: crate::gpu::staging(device, "selvedge.timestamps_readback", size),
            labels: Vec::new(),
            capacity,
            period_ns: queue.get_timestamp_period() as f64,
        })
    }

    /// A compute pass labelled `label`, timestamped when a profiler is given and has room (the
    /// detector's passes and those an engine or the cloth model records beside them).
    pub fn begin_pass(
        encoder: &mut wgpu::CommandEncoder,
        label: &'static str,
        profiler: &mut Option<&mut Profiler>,
    ) -> wgpu::ComputePass<'static> {
        let timestamp_writes = profiler.as_deref_mut().and_then(|p| p.pass(label));
        encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(label),
                timestamp_writes,
            })
            .forget_lifetime()
    }

    /// Timestamp writes for the next pass (None once full: the pass runs untimed).
    pub fn pass(&mut self, label: &'static str) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        let i = 2 * self.labels.len() as u32;
        if i + 2 > self.capacity {
            return None;
        }
        self.labels.push(label);
        Some(wgpu::ComputePassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(i),
            end_of_pass_write_index: Some(i + 1),
        })
    }

    /// Resolves this recording's queries (call after the last timed pass).
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let n = 2 * self.labels.len() as u32;
        if n > 0 {
            encoder.resolve_query_set(&self.query_set, 0..n, &self.resolve, 0);
            encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 8 * n as u64);
        }
    }

    /// (label, GPU duration) per pass of the last recording; resets for the next one.
    ///
    /// # Errors
    /// Mapping errors.
    pub async fn read(&mut self, device: &wgpu::Device) -> Result<Vec<(&'static str, Duration)>> {
        let n = 2 * self.labels.len() as u64;
        let bytes = crate::gpu::read_buffer(device, &self.readback, 8 * n).await?;
        let ticks: &[u64] = bytemuck::cast_slice(&bytes);
        let out = self
            .labels
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let dt = ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64 * self.period_ns;
                (*l, Duration::from_nanos(dt as u64))
            })
            .collect();
        self.labels.clear();
        Ok(out)
    }
}
