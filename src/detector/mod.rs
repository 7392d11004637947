//! The detector: buffers and bind groups sized from one mesh, over pipelines compiled once per
//! device. One file per concern: construction and accessors here, [`record`] (the only place
//! that lists the stages in order), [`readback`] (counters and records to the host), [`policy`]
//! (overflow and rebuild).

mod bind;
mod chunks;
mod engine;
mod obstacle;
mod phases;
mod policy;
mod readback;
mod record;
mod ring;
mod view;

use std::sync::Arc;

pub use chunks::READBACK_CHUNKS;
pub use engine::VertexBuffer;
pub use obstacle::{ClothObjectBuffers, ObjectBuffers, ObstacleBuffers, ObstacleId};
pub use phases::DetectPhases;
pub use readback::Counts;
pub use ring::FrameId;
pub use view::ContactsView;

use crate::buffers::{Buffers, PositionBuffer};
use crate::config::{Config, PassMode};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::pipelines::Pipelines;
use crate::sizes::{BufferSizes, Capacities, OrderPlan, Plan, TreeShape};
use crate::stages::{CcdKernels, Kernels, ObjectKernels};
use crate::topology::{check_positions, check_thickness, Topology};
use crate::types::{Params, PAD_REL};
use bind::Bound;
use policy::check_limits;

/// The GPU outputs, for callers who keep results on the GPU. Record counts are in `counters`
/// (u32 each: pairs, vertex_face, edge_edge, flags, visits, the cloth–object counts,
/// vertex_face_ccd, edge_edge_ccd: see `types::C_*`); records past capacity were not
/// written. The contact lists are in canonical order unless the frame's flags have
/// `FLAG_UNORDERED` ([`Config::order_on_gpu`] off, or an ordering the adapter cut short: then
/// complete, each record once, in no fixed order); `pairs` is the traversal's candidate
/// list (in canonical order too with [`Config::read_pairs`], else unordered); the CCD lists are
/// in canonical order too. Bind groups over these buffers stay valid while `generation` does not
/// change ([`Detector::grow`] replaces them).
pub struct OutputBuffers<'a> {
    pub pairs: &'a wgpu::Buffer,
    pub vertex_face: &'a wgpu::Buffer,
    pub edge_edge: &'a wgpu::Buffer,
    /// CCD impacts (canonical order), [`crate::types::GpuVertexFaceCcd`] and
    /// [`crate::types::GpuEdgeEdgeCcd`] records.
    pub vertex_face_ccd: &'a wgpu::Buffer,
    pub edge_edge_ccd: &'a wgpu::Buffer,
    pub counters: &'a wgpu::Buffer,
    /// Cloth–object contacts (counters slots 5, 6, 7), in canonical order.
    pub cloth_object: ClothObjectBuffers<'a>,
    pub capacities: Capacities,
    pub generation: u64,
}

/// A collision detector for one mesh topology on one device.
pub struct Detector {
    pipelines: Arc<Pipelines>,
    topology: Topology,
    plan: Plan,
    order: OrderPlan,
    params: Params,
    config: Config,
    capacities: Capacities,
    buffers: Buffers,
    /// Every entry point with this detector's bind groups.
    kernels: Kernels<Bound>,
    /// The CCD entry points' (with [`Config::ccd`] only).
    ccd_kernels: Option<CcdKernels<Bound>>,
    built: bool,
    /// The device, for buffers the per-frame path may need to add (the counters ring).
    device: wgpu::Device,
    /// Counter readback slots, one per frame in flight.
    ring: Vec<ring::Slot>,
    /// Frames recorded so far (the last one's [`FrameId`]).
    frames: u64,
    /// The last counters read, and their frame.
    last_counts: Option<(FrameId, Counts)>,
    /// Obstacles, in add order (their index is their [`ObstacleId`]).
    obstacles: Vec<obstacle::Obstacle>,
    /// The cloth_object lists (placeholders while there are no obstacles).
    object: obstacle::ObjectBuffers,
    /// With CCD and obstacles: `cloth_object_order` bound over the impact lists.
    impact_order: Option<ObjectKernels<Bound>>,
    /// Grow-only staging per readback chunk and list (pairs, vertex-face, edge-edge, the CCD
    /// lists, then the cloth–object vertex-face, face-vertex, edge-edge and their CCD lists).
    staging: Vec<[Option<wgpu::Buffer>; readback::LISTS]>,
    /// Which staging buffers are mapped (or being mapped) now, per chunk.
    mapped: Vec<[bool; readback::LISTS]>,
    second_trips: usize,
    host_sorts: usize,
    /// Host time of the last `detect` call, by phase.
    last_phases: DetectPhases,
    /// Bumped whenever the output buffers are replaced (bind groups over them go stale).
    generation: u64,
    /// Traversal cost of the first frame after the last build (None until measured).
    visits_at_build: Option<u32>,
    rebuilds: usize,
    /// How [`Detector::record_frame`] splits its multi-step stages into passes.
    frame_mode: PassMode,
}

impl Detector {
    /// Validates the mesh, uploads it and allocates every buffer. Nothing runs until
    /// [`Detector::record_build`].
    ///
    /// # Errors
    /// Bad indices, non-finite positions or thickness, or a mesh over the device's limits.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        mesh: &Mesh,
        config: Config,
    ) -> Result<Self> {
        check_positions(&mesh.positions)?;
        let topology = Topology::new(mesh.num_vertices(), &mesh.triangles)?;
        let det = Self::with_topology(device, queue, pipelines, topology, None, None, config)?;
        det.write_positions(queue, &mesh.positions);
        if config.ccd {
            // No motion until the caller writes the step's end.
            det.write_end(queue, &mesh.positions);
        }
        Ok(det)
    }

    pub(super) fn with_topology(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        topology: Topology,
        positions: Option<PositionBuffer>,
        end_positions: Option<PositionBuffer>,
        config: Config,
    ) -> Result<Self> {
        check_thickness(config.thickness)?;
        if config.ccd && pipelines.ccd.is_none() {
            return Err(Error::NotCompiled("ccd"));
        }
        let shape = TreeShape::new(topology.num_triangles());
        let plan = Plan::new(shape, config.schedule.for_adapter(&device.adapter_info()));
        let capacities = match config.capacities {
            Some(given) => given.with_ccd(config.ccd, shape.triangles),
            // A guess: within the device's binding limit (regrowth finds what a frame needs).
            None => Capacities::for_triangles(shape.triangles)
                .with_ccd(config.ccd, shape.triangles)
                .fit_binding(device.limits().max_storage_buffer_binding_size),
        };
        let sizes = BufferSizes::new(
            topology.num_vertices,
            topology.edges.len() as u32,
            &shape,
            &capacities,
            &plan,
            config.read_pairs,
        );
        check_limits(device, sizes.largest())?;
        let buffers = Buffers::new(
            device,
            sizes,
            positions,
            end_positions,
            bytemuck::cast_slice(&topology.triangles),
            bytemuck::cast_slice(&topology.tri_edges),
            &plan.table_bytes(),
        );
        let kernels = bind::bind_all(device, &pipelines, &buffers);
        let ccd_kernels = config
            .ccd
            .then(|| bind::bind_ccd(device, &pipelines, &buffers));
        let params = Params {
            sort_pairs: config.read_pairs as u32,
            cap_pairs: capacities.pairs,
            cap_vf: capacities.vertex_face,
            cap_ee: capacities.edge_edge,
            end_offset: buffers.end_positions.offset_words,
            cap_ccd: capacities.ccd,
            ..mesh_params(&topology, &shape, &buffers.positions, &config)
        };
        queue.write_buffer(&buffers.params, 0, bytemuck::bytes_of(&params));
        let order = OrderPlan::new(
            shape.triangles,
            topology.num_vertices,
            topology.edges.len() as u32,
        );
        Ok(Self {
            pipelines,
            topology,
            plan,
            order,
            params,
            config,
            capacities,
            buffers,
            kernels,
            ccd_kernels,
            built: false,
            device: device.clone(),
            ring: (0..ring::RING_START)
                .map(|_| ring::Slot::new(device))
                .collect(),
            frames: 0,
            last_counts: None,
            obstacles: Vec::new(),
            object: obstacle::ObjectBuffers::new(device, &capacities, 0),
            impact_order: None,
            staging: Vec::new(),
            mapped: Vec::new(),
            second_trips: 0,
            host_sorts: 0,
            last_phases: DetectPhases::default(),
            generation: 0,
            visits_at_build: None,
            rebuilds: 0,
            frame_mode: PassMode::Fused,
        })
    }

    fn write_positions(&self, queue: &wgpu::Queue, positions: &[[f32; 3]]) {
        queue.write_buffer(
            &self.buffers.positions.buffer,
            0,
            bytemuck::cast_slice(positions),
        );
    }

    fn write_end(&self, queue: &wgpu::Queue, positions: &[[f32; 3]]) {
        queue.write_buffer(
            &self.buffers.end_positions.buffer,
            0,
            bytemuck::cast_slice(positions),
        );
    }

    /// End-of-step positions for the next frame's continuous detection ([`Config::ccd`]); the
    /// start of the step is [`Detector::set_positions`]'s. Contacts within h are still those at
    /// the start; `vertex_face_ccd`/`edge_edge_ccd` hold the earliest impacts over the step.
    ///
    /// # Errors
    /// CCD off, wrong count, non-finite values, or end positions in an engine's vertex buffer.
    pub fn write_end_positions(&self, queue: &wgpu::Queue, positions: &[[f32; 3]]) -> Result<()> {
        if !self.config.ccd {
            return Err(Error::BadPositionLayout(
                "end positions need Config::ccd".into(),
            ));
        }
        self.check_host_positions(positions, &self.buffers.end_positions)?;
        self.write_end(queue, positions);
        Ok(())
    }

    fn check_host_positions(&self, positions: &[[f32; 3]], to: &PositionBuffer) -> Result<()> {
        if positions.len() != self.topology.num_vertices as usize {
            return Err(Error::PositionCount {
                expected: self.topology.num_vertices as usize,
                got: positions.len(),
            });
        }
        if !to.owned {
            return Err(Error::BadPositionLayout(
                "positions come from the engine's vertex buffer; write that buffer instead".into(),
            ));
        }
        check_positions(positions)
    }

    /// New positions for the next frame (same topology). Not needed with a vertex buffer.
    ///
    /// # Errors
    /// Wrong count, non-finite values, or a detector reading an engine's vertex buffer.
    pub fn set_positions(&self, queue: &wgpu::Queue, positions: &[[f32; 3]]) -> Result<()> {
        self.check_host_positions(positions, &self.buffers.positions)?;
        self.write_positions(queue, positions);
        Ok(())
    }

    /// Changes h (takes effect at the next frame; the tree need not be rebuilt).
    ///
    /// # Errors
    /// [`Error::BadThickness`].
    pub fn set_thickness(&mut self, queue: &wgpu::Queue, h: f32) -> Result<()> {
        check_thickness(h)?;
        self.config.thickness = h;
        self.params.half_h = h * 0.5;
        self.params.h2 = h * h;
        queue.write_buffer(&self.buffers.params, 0, bytemuck::bytes_of(&self.params));
        // Obstacle boxes are inflated by h/2 too: refit them at the next frame.
        for o in &mut self.obstacles {
            o.params.half_h = h * 0.5;
            o.params.h2 = h * h;
            queue.write_buffer(&o.buffers.params, 0, bytemuck::bytes_of(&o.params));
            o.dirty = true;
        }
        Ok(())
    }

    pub fn topology(&self) -> &Topology {
        &self.topology
    }
    /// [`PassMode::PerStage`]: [`Detector::record_frame`] gives each step of the canonical
    /// ordering a timestamped pass of its own (`selvedge.canonical_order.count`, ...), for a
    /// per-step profile; [`PassMode::Fused`] (the default): one pass for the ordering.
    pub fn set_frame_pass_mode(&mut self, mode: PassMode) {
        self.frame_mode = mode;
    }

    /// [`Config::chunked_readback`] from the next `detect` on (an A/B of the split readback
    /// against one submission on the same detector).
    pub fn set_chunked_readback(&mut self, above: Option<u64>) {
        self.config.chunked_readback = above;
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }
    pub fn config(&self) -> &Config {
        &self.config
    }
    pub fn capacities(&self) -> Capacities {
        self.capacities
    }
    /// Bytes of GPU memory this detector holds (excluding an engine's vertex buffer).
    pub fn gpu_bytes(&self) -> u64 {
        let engine = |p: &PositionBuffer, size: u64| if p.owned { 0 } else { size };
        let own = |b: &Buffers| {
            b.total_bytes()
                - engine(&b.positions, b.sizes.positions)
                - engine(&b.end_positions, b.sizes.end_positions)
        };
        let obstacles: u64 = self.obstacles.iter().map(|o| own(&o.buffers)).sum();
        let object = if self.obstacles.is_empty() {
            0
        } else {
            self.object.sizes.total()
        };
        own(&self.buffers) + obstacles + object
    }
    pub fn outputs(&self) -> OutputBuffers<'_> {
        OutputBuffers {
            pairs: &self.buffers.pairs,
            vertex_face: &self.buffers.vertex_face,
            edge_edge: &self.buffers.edge_edge,
            vertex_face_ccd: &self.buffers.vertex_face_ccd,
            edge_edge_ccd: &self.buffers.edge_edge_ccd,
            counters: &self.buffers.counters,
            cloth_object: ClothObjectBuffers {
                vertex_face: &self.object.vertex_face,
                face_vertex: &self.object.face_vertex,
                edge_edge: &self.object.edge_edge,
                vertex_face_ccd: &self.object.vertex_face_ccd,
                face_vertex_ccd: &self.object.face_vertex_ccd,
                edge_edge_ccd: &self.object.edge_edge_ccd,
            },
            capacities: self.capacities,
            generation: self.generation,
        }
    }
    /// Bumped each time [`Detector::grow`] replaces the output buffers.
    pub fn generation(&self) -> u64 {
        self.generation
    }
    /// Internal buffers, for stage tests and validators.
    pub fn buffers(&self) -> &Buffers {
        &self.buffers
    }
}

/// A mesh's tree parameters (the cloth adds its capacities; an obstacle has no self lists).
fn mesh_params(
    topology: &Topology,
    shape: &TreeShape,
    pos: &PositionBuffer,
    config: &Config,
) -> Params {
    Params {
        num_tris: shape.triangles,
        num_verts: topology.num_vertices,
        levels: shape.levels,
        virtual_len: shape.virtual_len,
        pos_offset: pos.offset_words,
        pos_stride: pos.stride_words,
        ownership: config.ownership as u32,
        half_h: config.thickness * 0.5,
        h2: config.thickness * config.thickness,
        pad_rel: PAD_REL,
        num_edges: topology.edges.len() as u32,
        ..Default::default()
    }
}
