//! Detectors over an engine's vertex buffers (positions never copied to the host): the layout
//! checks and the bound range.

use std::sync::Arc;

use super::Detector;
use crate::buffers::PositionBuffer;
use crate::config::Config;
use crate::error::{Error, Result};
use crate::pipelines::Pipelines;
use crate::topology::Topology;

/// Positions in an engine's vertex buffer: f32 triples at `offset_bytes + i * stride_bytes`.
#[derive(Clone, Copy, Debug)]
pub struct VertexBuffer<'a> {
    pub buffer: &'a wgpu::Buffer,
    pub offset_bytes: u64,
    pub stride_bytes: u64,
    pub num_vertices: usize,
}

impl Detector {
    /// Like [`Detector::new`], reading positions from the engine's vertex buffer (it needs
    /// `BufferUsages::STORAGE`). Positions are f32 triples at `offset_bytes + i * stride_bytes`
    /// (both multiples of 4). Non-finite values there are detected on the GPU and reported.
    /// With [`Config::ccd`] the step's end is written with [`Detector::write_end_positions`]
    /// before each frame (or comes from a second buffer: [`Detector::with_vertex_buffers`]).
    ///
    /// # Errors
    /// As [`Detector::new`], plus [`Error::BadPositionLayout`].
    pub fn with_vertex_buffer(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        vertices: VertexBuffer<'_>,
        triangles: &[[u32; 3]],
        config: Config,
    ) -> Result<Self> {
        let pos = engine_positions(device, vertices)?;
        let topology = Topology::new(vertices.num_vertices, triangles)?;
        Self::with_topology(device, queue, pipelines, topology, Some(pos), None, config)
    }

    /// CCD over an engine's step: start and end positions from two vertex buffers of the same
    /// layout rules (and the same stride, in words). Turns [`Config::ccd`] on.
    ///
    /// # Errors
    /// As [`Detector::with_vertex_buffer`], plus [`Error::BadPositionLayout`] when the two
    /// buffers differ in vertex count or stride.
    pub fn with_vertex_buffers(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        start: VertexBuffer<'_>,
        end: VertexBuffer<'_>,
        triangles: &[[u32; 3]],
        config: Config,
    ) -> Result<Self> {
        if start.num_vertices != end.num_vertices || start.stride_bytes != end.stride_bytes {
            return Err(Error::BadPositionLayout(format!(
                "start and end buffers: {} and {} positions, strides {} and {} bytes (must match)",
                start.num_vertices, end.num_vertices, start.stride_bytes, end.stride_bytes
            )));
        }
        let pos = engine_positions(device, start)?;
        let end_pos = engine_positions(device, end)?;
        let topology = Topology::new(start.num_vertices, triangles)?;
        let config = Config {
            ccd: true,
            ..config
        };
        Self::with_topology(
            device,
            queue,
            pipelines,
            topology,
            Some(pos),
            Some(end_pos),
            config,
        )
    }
}

/// The bound range of an engine's vertex buffer, after checking its layout and the device's
/// binding limit.
pub(super) fn engine_positions(
    device: &wgpu::Device,
    vertices: VertexBuffer<'_>,
) -> Result<PositionBuffer> {
    let VertexBuffer {
        buffer: vertex_buffer,
        offset_bytes,
        stride_bytes,
        num_vertices,
    } = vertices;
    if !offset_bytes.is_multiple_of(4) || !stride_bytes.is_multiple_of(4) || stride_bytes < 12 {
        return Err(Error::BadPositionLayout(format!(
            "offset {offset_bytes} and stride {stride_bytes} must be multiples of 4, stride >= 12"
        )));
    }
    if !vertex_buffer.usage().contains(wgpu::BufferUsages::STORAGE) {
        return Err(Error::BadPositionLayout(
            "the vertex buffer needs BufferUsages::STORAGE".into(),
        ));
    }
    let needed = if num_vertices == 0 {
        0
    } else {
        offset_bytes + (num_vertices as u64 - 1) * stride_bytes + 12
    };
    if needed > vertex_buffer.size() {
        return Err(Error::BadPositionLayout(format!(
            "{num_vertices} positions need {needed} bytes, the buffer has {}",
            vertex_buffer.size()
        )));
    }
    // Bind only the range the positions span, from an aligned start: the rest of the
    // engine's buffer may be larger than a binding can be.
    let align = u64::from(device.limits().min_storage_buffer_offset_alignment);
    let start = offset_bytes / align * align;
    let range = needed.saturating_sub(start).max(16).next_multiple_of(4);
    let limit = device.limits().max_storage_buffer_binding_size;
    if range > limit {
        return Err(Error::DeviceLimit {
            what: "the engine vertex buffer's position range",
            limit: "max_storage_buffer_binding_size",
            needed: range,
            available: limit,
        });
    }
    Ok(PositionBuffer {
        buffer: vertex_buffer.clone(),
        binding_offset: start,
        binding_size: range.min(vertex_buffer.size() - start),
        offset_words: ((offset_bytes - start) / 4) as u32,
        stride_words: (stride_bytes / 4) as u32,
        owned: false,
    })
}
