//! Obstacles: meshes the cloth collides with, each with its own tree (built by the same stages
//! as the cloth's), static (built and refitted once) or moving (refitted every frame, rebuilt
//! with the cloth's tree or on request).

use super::bind::{self, Bound};
use super::engine::engine_positions;
use super::policy::check_limits;
use super::{mesh_params, Detector, VertexBuffer};
use crate::buffers::{Buffers, PositionBuffer};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::sizes::{BufferSizes, Capacities, ObjectSizes, Plan, TreeShape};
use crate::stages::{Kernels, ObjectCcdKernels, ObjectKernels};
use crate::topology::{check_positions, Topology};
use crate::types::{ObjectParams, Params, C_OVF, C_OVF_CCD};

/// An obstacle of one detector: its index in add order (0, 1, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObstacleId(pub u32);

/// An obstacle's GPU buffers, for a response or render pass. Positions are f32 triples at word
/// `offset_words + i * stride_words` of `positions` (the bound range of an engine buffer).
pub struct ObstacleBuffers<'a> {
    pub positions: &'a wgpu::Buffer,
    pub offset_words: u32,
    pub stride_words: u32,
    pub triangles: &'a wgpu::Buffer,
    pub num_vertices: u32,
    pub num_triangles: u32,
}

/// The cloth–object lists on the GPU, in canonical order (unless the frame's flags have
/// `FLAG_UNORDERED`, as for the self lists).
/// Counts in `counters` slots `C_OVF`, `C_OFV`, `C_OEE` (5, 6, 7); the continuous impacts
/// (with [`Config::ccd`](crate::Config::ccd), in canonical order too) in `C_OVF_CCD`,
/// `C_OFV_CCD`, `C_OEE_CCD` (11, 12, 13).
pub struct ClothObjectBuffers<'a> {
    pub vertex_face: &'a wgpu::Buffer,
    pub face_vertex: &'a wgpu::Buffer,
    pub edge_edge: &'a wgpu::Buffer,
    pub vertex_face_ccd: &'a wgpu::Buffer,
    pub face_vertex_ccd: &'a wgpu::Buffer,
    pub edge_edge_ccd: &'a wgpu::Buffer,
}

pub(super) struct Obstacle {
    pub topology: Topology,
    pub plan: Plan,
    pub params: Params,
    /// Its tree's buffers (self-contact outputs at their minimum size: they are never used).
    pub buffers: Buffers,
    /// The build and refit stages over its buffers.
    pub kernels: Kernels<Bound>,
    /// With CCD and host positions: the refit on boxes swept to its end positions.
    pub refit_swept: Option<Bound>,
    /// `cloth_object` over the cloth's and its buffers; its `ObjectParams` uniform.
    pub object: Option<ObjectKernels<Bound>>,
    /// With CCD: `cloth_object_ccd` over the same.
    pub object_ccd: Option<ObjectCcdKernels<Bound>>,
    pub uniform: wgpu::Buffer,
    pub moving: bool,
    /// Positions written since its last refit.
    pub dirty: bool,
    pub built: bool,
}

impl Obstacle {
    /// Its refit: on swept boxes when it has end positions of its own (CCD).
    pub fn refit_kernel(&self) -> &Bound {
        self.refit_swept.as_ref().unwrap_or(&self.kernels.refit)
    }
}

/// The lists all obstacles append to, and each obstacle's pair range and indirect grid.
pub struct ObjectBuffers {
    pub sizes: ObjectSizes,
    pub pairs: wgpu::Buffer,
    pub vertex_face: wgpu::Buffer,
    pub face_vertex: wgpu::Buffer,
    pub edge_edge: wgpu::Buffer,
    /// `cloth_object_order`'s scratch: the records bucketed by cloth index, before the rank
    /// writes them back over the lists above in canonical order.
    pub vertex_face_sorted: wgpu::Buffer,
    pub face_vertex_sorted: wgpu::Buffer,
    pub edge_edge_sorted: wgpu::Buffer,
    /// `cloth_object_ccd`'s impacts, in canonical order once `cloth_object_order` has run
    /// over them (the `*_sorted` lists are its scratch for both passes).
    pub vertex_face_ccd: wgpu::Buffer,
    pub face_vertex_ccd: wgpu::Buffer,
    pub edge_edge_ccd: wgpu::Buffer,
    /// The ordering's indirect grid at 0, obstacle o's narrow-phase grid at 16 (o + 1).
    pub args: wgpu::Buffer,
    pub ranges: wgpu::Buffer,
    /// `cloth_object_order`'s uniform for its pass over the impact lists.
    pub impact_order_params: wgpu::Buffer,
}

impl ObjectBuffers {
    /// Sized for `caps` and `obstacles` (placeholders of 16 bytes while there are none).
    pub fn new(device: &wgpu::Device, caps: &Capacities, obstacles: u32) -> Self {
        let caps = if obstacles == 0 {
            Capacities::default()
        } else {
            *caps
        };
        let sizes = ObjectSizes::new(&caps, obstacles);
        let st = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST;
        let make = |label: &str, size: u64, usage: wgpu::BufferUsages| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        Self {
            pairs: make("selvedge.cloth_object.pairs", sizes.pairs, st),
            vertex_face: make("selvedge.cloth_object.vertex_face", sizes.vf, st),
            face_vertex: make("selvedge.cloth_object.face_vertex", sizes.fv, st),
            edge_edge: make("selvedge.cloth_object.edge_edge", sizes.ee, st),
            vertex_face_sorted: make(
                "selvedge.cloth_object.vertex_face_sorted",
                sizes.vf.max(sizes.ccd),
                st,
            ),
            face_vertex_sorted: make(
                "selvedge.cloth_object.face_vertex_sorted",
                sizes.fv.max(sizes.ccd),
                st,
            ),
            edge_edge_sorted: make(
                "selvedge.cloth_object.edge_edge_sorted",
                sizes.ee.max(sizes.ccd),
                st,
            ),
            vertex_face_ccd: make("selvedge.cloth_object_ccd.vertex_face", sizes.ccd, st),
            face_vertex_ccd: make("selvedge.cloth_object_ccd.face_vertex", sizes.ccd, st),
            edge_edge_ccd: make("selvedge.cloth_object_ccd.edge_edge", sizes.ccd, st),
            args: make(
                "selvedge.cloth_object.args",
                sizes.args,
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::INDIRECT,
            ),
            ranges: make("selvedge.cloth_object.ranges", sizes.ranges, st),
            impact_order_params: make(
                "selvedge.cloth_object_order.impact_params",
                std::mem::size_of::<ObjectParams>() as u64,
                wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            ),
            sizes,
        }
    }
}

impl Detector {
    /// Adds an obstacle mesh with its own tree (built by the next `record_build`, or by the
    /// next `record_frame` if the cloth's tree is already built). Host positions.
    ///
    /// # Errors
    /// Bad indices, non-finite positions, or buffers over the device's limits.
    pub fn add_obstacle(&mut self, queue: &wgpu::Queue, mesh: &Mesh) -> Result<ObstacleId> {
        check_positions(&mesh.positions)?;
        let topology = Topology::new(mesh.num_vertices(), &mesh.triangles)?;
        let id = self.add_obstacle_topology(queue, topology, None)?;
        self.write_obstacle_positions(queue, id, &mesh.positions)?;
        Ok(id)
    }

    /// Adds an obstacle whose positions are in an engine's vertex buffer (same layout rules as
    /// [`Detector::with_vertex_buffer`]). Static until [`Detector::set_obstacle_moving`].
    ///
    /// # Errors
    /// As [`Detector::add_obstacle`], plus [`Error::BadPositionLayout`].
    pub fn add_obstacle_vertex_buffer(
        &mut self,
        queue: &wgpu::Queue,
        vertices: VertexBuffer<'_>,
        triangles: &[[u32; 3]],
    ) -> Result<ObstacleId> {
        let pos = engine_positions(&self.device, vertices)?;
        let topology = Topology::new(vertices.num_vertices, triangles)?;
        self.add_obstacle_topology(queue, topology, Some(pos))
    }

    fn add_obstacle_topology(
        &mut self,
        queue: &wgpu::Queue,
        topology: Topology,
        positions: Option<PositionBuffer>,
    ) -> Result<ObstacleId> {
        if self.pipelines.object.is_none() {
            return Err(Error::NotCompiled("cloth-object"));
        }
        let device = self.device.clone();
        let shape = TreeShape::new(topology.num_triangles());
        let plan = Plan::new(shape, self.config.schedule);
        let mut sizes = BufferSizes::new(
            topology.num_vertices,
            topology.edges.len() as u32,
            &shape,
            &Capacities::default(),
            &plan,
            false,
        );
        check_limits(&device, sizes.largest())?;
        let object_sizes = ObjectSizes::new(&self.capacities, self.obstacles.len() as u32 + 1);
        check_limits(&device, object_sizes.largest())?;
        // With CCD a host obstacle gets end-of-step positions of its own (in gpu_bytes as the
        // cloth's are); an engine buffer's obstacle is bound as its own end (no motion within
        // the step).
        let end = match (&positions, self.config.ccd) {
            (Some(p), true) => Some(p.clone()),
            (None, true) => {
                sizes.end_positions = 12 * u64::from(topology.num_vertices.max(1));
                Some(PositionBuffer {
                    buffer: device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some("selvedge.obstacle.end_positions"),
                        size: sizes.end_positions,
                        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    }),
                    binding_offset: 0,
                    binding_size: sizes.end_positions,
                    offset_words: 0,
                    stride_words: 3,
                    owned: true,
                })
            }
            (_, false) => None,
        };
        let buffers = Buffers::new(
            &device,
            sizes,
            positions,
            end,
            bytemuck::cast_slice(&topology.triangles),
            bytemuck::cast_slice(&topology.tri_edges),
            &plan.table_bytes(),
        );
        let params = Params {
            end_offset: buffers.end_positions.offset_words,
            ..mesh_params(&topology, &shape, &buffers.positions, &self.config)
        };
        queue.write_buffer(&buffers.params, 0, bytemuck::bytes_of(&params));
        let kernels = bind::bind_all_counting_into(
            &device,
            &self.pipelines,
            &buffers,
            &self.buffers.counters,
        );
        let refit_swept = (self.config.ccd && buffers.positions.owned).then(|| {
            bind::bind_refit_swept(&device, &self.pipelines, &buffers, &self.buffers.counters)
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("selvedge.cloth_object.params"),
            size: std::mem::size_of::<ObjectParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let id = ObstacleId(self.obstacles.len() as u32);
        self.obstacles.push(Obstacle {
            topology,
            plan,
            params,
            buffers,
            kernels,
            refit_swept,
            object: None,
            object_ccd: None,
            uniform,
            moving: false,
            dirty: false,
            built: false,
        });
        // Per-obstacle grids and ranges grow with the count: new lists, bound again.
        self.regrow_object(queue);
        Ok(id)
    }

    /// Replaces the cloth_object buffers (sized from the capacities and obstacle count), writes
    /// every obstacle's uniform and binds its `cloth_object` kernels again.
    pub(super) fn regrow_object(&mut self, queue: &wgpu::Queue) {
        let n = self.obstacles.len() as u32;
        self.object = ObjectBuffers::new(&self.device, &self.capacities, n);
        let caps = self.capacities;
        for (i, o) in self.obstacles.iter_mut().enumerate() {
            let uniform = ObjectParams {
                obstacle: i as u32,
                num_tris: o.topology.num_triangles(),
                pos_offset: o.buffers.positions.offset_words,
                pos_stride: o.buffers.positions.stride_words,
                cap_pairs: caps.cloth_object_pairs,
                cap_vf: caps.cloth_object_vf,
                cap_fv: caps.cloth_object_fv,
                cap_ee: caps.cloth_object_ee,
                end_offset: o.buffers.end_positions.offset_words,
                cap_ccd: caps.cloth_object_ccd,
                order_counters: C_OVF as u32,
                _pad: 0,
            };
            queue.write_buffer(&o.uniform, 0, bytemuck::bytes_of(&uniform));
            if i == 0 && self.config.ccd {
                // The impact lists' ordering: obstacle 0's values, the impact lists' counters
                // and capacity.
                let c = caps.cloth_object_ccd;
                let impacts = ObjectParams {
                    order_counters: C_OVF_CCD as u32,
                    cap_vf: c,
                    cap_fv: c,
                    cap_ee: c,
                    ..uniform
                };
                let u = &self.object.impact_order_params;
                queue.write_buffer(u, 0, bytemuck::bytes_of(&impacts));
                let meshes = (&self.buffers, &o.buffers, u);
                self.impact_order = Some(bind::bind_object(
                    &self.device,
                    &self.pipelines,
                    meshes,
                    &self.object,
                    bind::Lists::Impacts,
                ));
            }
            let meshes = (&self.buffers, &o.buffers, &o.uniform);
            o.object = Some(bind::bind_object(
                &self.device,
                &self.pipelines,
                meshes,
                &self.object,
                bind::Lists::Contacts,
            ));
            o.object_ccd = self.config.ccd.then(|| {
                bind::bind_object_ccd(&self.device, &self.pipelines, meshes, &self.object)
            });
        }
        self.generation += 1;
    }

    /// New host positions for an obstacle (same count); the next `record_frame` refits its tree.
    /// With [`Config::ccd`](crate::Config::ccd) they are the start and the end of the step
    /// (no motion): call [`Detector::write_obstacle_end_positions`] after it to move it.
    ///
    /// # Errors
    /// A wrong count ([`Error::PositionCount`]), non-finite values, or an obstacle reading an
    /// engine's vertex buffer (write that instead and mark it moving).
    pub fn write_obstacle_positions(
        &mut self,
        queue: &wgpu::Queue,
        id: ObstacleId,
        positions: &[[f32; 3]],
    ) -> Result<()> {
        let ccd = self.config.ccd;
        let o = self.host_obstacle(id, positions)?;
        let bytes = bytemuck::cast_slice(positions);
        queue.write_buffer(&o.buffers.positions.buffer, 0, bytes);
        if ccd {
            queue.write_buffer(&o.buffers.end_positions.buffer, 0, bytes);
        }
        o.dirty = true;
        Ok(())
    }

    /// The obstacle's positions at the end of the step (CCD): within the step it moves
    /// linearly from its positions to these, its tree is refitted on swept boxes at the next
    /// `record_frame` and the continuous cloth–object tests see the motion. Write them after
    /// [`Detector::write_obstacle_positions`] (which sets both ends), every step it moves.
    ///
    /// # Errors
    /// CCD off, a wrong count, non-finite values, or an obstacle reading an engine's vertex
    /// buffer (it has no motion within a step).
    pub fn write_obstacle_end_positions(
        &mut self,
        queue: &wgpu::Queue,
        id: ObstacleId,
        positions: &[[f32; 3]],
    ) -> Result<()> {
        if !self.config.ccd {
            return Err(Error::BadPositionLayout(
                "end positions need Config::ccd".into(),
            ));
        }
        let o = self.host_obstacle(id, positions)?;
        let bytes = bytemuck::cast_slice(positions);
        queue.write_buffer(&o.buffers.end_positions.buffer, 0, bytes);
        o.dirty = true;
        Ok(())
    }

    /// A host-positioned obstacle taking these positions: the right count, finite.
    fn host_obstacle(&mut self, id: ObstacleId, positions: &[[f32; 3]]) -> Result<&mut Obstacle> {
        let o = &mut self.obstacles[id.0 as usize];
        if !o.buffers.positions.owned {
            return Err(Error::BadPositionLayout(format!(
                "obstacle {id:?} reads an engine buffer: write that buffer instead"
            )));
        }
        let expected = o.topology.num_vertices as usize;
        if positions.len() != expected {
            return Err(Error::PositionCount {
                expected,
                got: positions.len(),
            });
        }
        check_positions(positions)?;
        Ok(o)
    }

    /// Marks an obstacle as moving: `record_frame` refits its tree every frame and
    /// `record_build` rebuilds it with the cloth's.
    pub fn set_obstacle_moving(&mut self, id: ObstacleId, moving: bool) {
        self.obstacles[id.0 as usize].moving = moving;
    }

    /// Builds the obstacle's tree again at the next `record_build` or `record_frame`. A refitted
    /// tree stays exact however the mesh deforms, but one deformed far from the shape it was
    /// built on (stretched, folded, limbs crossing) has loose boxes and traverses slower; the
    /// rebuilt tree is the one a newly added obstacle would get.
    pub fn rebuild_obstacle(&mut self, id: ObstacleId) {
        self.obstacles[id.0 as usize].built = false;
    }

    /// The obstacle's tree buffers (nodes, sorted order), for stage tests and validators.
    pub fn obstacle_tree_buffers(&self, id: ObstacleId) -> &Buffers {
        &self.obstacles[id.0 as usize].buffers
    }

    /// Obstacles added so far.
    pub fn num_obstacles(&self) -> usize {
        self.obstacles.len()
    }

    /// The obstacle's GPU buffers (positions and triangles), for a response or render pass.
    pub fn obstacle_buffers(&self, id: ObstacleId) -> ObstacleBuffers<'_> {
        let o = &self.obstacles[id.0 as usize];
        ObstacleBuffers {
            positions: &o.buffers.positions.buffer,
            // From the buffer's start (an engine buffer is bound from an aligned offset).
            offset_words: (o.buffers.positions.binding_offset / 4) as u32
                + o.buffers.positions.offset_words,
            stride_words: o.buffers.positions.stride_words,
            triangles: &o.buffers.triangles,
            num_vertices: o.topology.num_vertices,
            num_triangles: o.topology.num_triangles(),
        }
    }

    /// The cloth_object buffers (candidate pairs, raw and ordered lists), for stage tests.
    pub fn cloth_object_buffers(&self) -> &ObjectBuffers {
        &self.object
    }

    /// The obstacle's mesh topology.
    pub fn obstacle_topology(&self, id: ObstacleId) -> &Topology {
        &self.obstacles[id.0 as usize].topology
    }
}
