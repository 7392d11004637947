//! Compiled pipelines (once per device), the detector (buffers and bind groups sized from one
//! mesh), and `record_build` / `record_frame`: the only place that lists the stages in order.

use std::sync::Arc;

use crate::buffers::{Buffers, PositionBuffer};
use crate::contacts::{Contacts, RawContacts};
use crate::error::{Error, Result};
use crate::gpu::read_buffer;
use crate::mesh::Mesh;
use crate::profile::Profiler;
use crate::sizes::{
    fold_groups, BufferSizes, Capacities, Dispatch, Plan, Schedule, SortStep, TreeShape,
    WG_TRAVERSE, WG_WIDE,
};
use crate::stages::{self, Access, StageDesc};
use crate::topology::{check_positions, check_thickness, Topology};
use crate::types::{
    GpuEdgeEdge, GpuVertexFace, Params, C_EE, C_FLAGS, C_PAIRS, C_VF, C_VISITS, FLAG_NONFINITE,
    NUM_COUNTERS, PAD_REL,
};

/// One stage's compiled entry points.
pub struct CompiledStage {
    pub desc: &'static StageDesc,
    pub layouts: Vec<wgpu::BindGroupLayout>,
    pub pipelines: Vec<wgpu::ComputePipeline>,
}

/// Every stage compiled for one device. Build once, share (`Arc`) between detectors.
pub struct Pipelines {
    stages: Vec<CompiledStage>,
}

fn layout_entry(binding: &stages::Binding) -> wgpu::BindGroupLayoutEntry {
    let ty = match binding.access {
        Access::Uniform => wgpu::BufferBindingType::Uniform,
        Access::UniformDynamic => wgpu::BufferBindingType::Uniform,
        Access::Read => wgpu::BufferBindingType::Storage { read_only: true },
        Access::ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
    };
    wgpu::BindGroupLayoutEntry {
        binding: binding.binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: binding.access == Access::UniformDynamic,
            min_binding_size: None,
        },
        count: None,
    }
}

impl Pipelines {
    /// Compiles every stage. Shaders are validated with naga first, so an error names the file.
    ///
    /// # Errors
    /// [`Error::Shader`] for a shader that does not compile, [`Error::Wgpu`] for a pipeline the
    /// device rejects.
    pub async fn new(device: &wgpu::Device) -> Result<Self> {
        let mut stages = Vec::new();
        for desc in stages::ALL {
            let (path, src) = crate::shaders::source(desc.name);
            let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(path),
                source: wgpu::ShaderSource::Wgsl(src.into()),
            });
            let mut layouts = Vec::new();
            let mut pipelines = Vec::new();
            for entry in desc.entries {
                let label = format!("selvedge.{}.{}", desc.name, entry.name);
                let entries: Vec<_> = entry.bindings.iter().map(layout_entry).collect();
                let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some(&label),
                    entries: &entries,
                });
                let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some(&label),
                    bind_group_layouts: &[Some(&bgl)],
                    immediate_size: 0,
                });
                pipelines.push(
                    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                        label: Some(&label),
                        layout: Some(&pl),
                        module: &module,
                        entry_point: Some(entry.function),
                        compilation_options: Default::default(),
                        cache: None,
                    }),
                );
                layouts.push(bgl);
            }
            if let Some(e) = scope.pop().await {
                return Err(Error::Wgpu {
                    context: format!("compiling {path}"),
                    message: e.to_string(),
                });
            }
            stages.push(CompiledStage {
                desc,
                layouts,
                pipelines,
            });
        }
        Ok(Self { stages })
    }

    fn stage(&self, name: &str) -> (usize, &CompiledStage) {
        let i = self
            .stages
            .iter()
            .position(|s| s.desc.name == name)
            .expect("stage");
        (i, &self.stages[i])
    }
}

/// What to do when a frame finds more records than the output buffers hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OverflowPolicy {
    /// Return [`Error::Overflow`] with the exact count needed.
    Error,
    /// Grow the outputs to fit and run the frame again (the default).
    Regrow,
}

/// How the build's levels are split into compute passes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassMode {
    /// All levels in one pass (fastest: a pass costs far more than a dispatch).
    Fused,
    /// One pass per stage per level, each timestamped (per-stage profiling).
    PerStage,
}

#[derive(Clone, Copy, Debug)]
pub struct Config {
    /// Contact distance h >= 0.
    pub thickness: f32,
    /// Starting output capacities (default: sized from the triangle count).
    pub capacities: Option<Capacities>,
    pub overflow: OverflowPolicy,
    /// R-triangle ownership (on by default; off tests every feature of every pair, for A/B checks).
    pub ownership: bool,
    /// Rebuild policy: [`Detector::detect`] rebuilds the tree once a refitted tree's traversal
    /// tests more than this factor times the nodes it tested right after the last build (a tree
    /// gone stale after large motion stays exact, only slower). None: never rebuild.
    pub rebuild_factor: Option<f32>,
    /// Levels per dispatch (same results; [`Schedule::PER_LEVEL`] can be faster on software
    /// adapters, where a workgroup barrier costs more than a dispatch).
    pub schedule: Schedule,
}

impl Config {
    pub fn new(thickness: f32) -> Self {
        Self {
            thickness,
            capacities: None,
            overflow: OverflowPolicy::Regrow,
            ownership: true,
            rebuild_factor: Some(2.0),
            schedule: Schedule::default(),
        }
    }
}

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

/// The GPU outputs, for callers who keep results on the GPU. Record counts are in `counters`
/// (u32 each: pairs, vertex_face, edge_edge, flags); records past capacity were not written.
pub struct OutputBuffers<'a> {
    pub pairs: &'a wgpu::Buffer,
    pub vertex_face: &'a wgpu::Buffer,
    pub edge_edge: &'a wgpu::Buffer,
    pub counters: &'a wgpu::Buffer,
    pub capacities: Capacities,
}

/// Bind groups per (stage, entry), for both ping-pong parities.
struct BindGroups(Vec<Vec<[wgpu::BindGroup; 2]>>);

impl BindGroups {
    fn new(device: &wgpu::Device, pipelines: &Pipelines, buffers: &Buffers) -> Self {
        Self(
            pipelines
                .stages
                .iter()
                .map(|st| {
                    st.desc
                        .entries
                        .iter()
                        .zip(&st.layouts)
                        .map(|(entry, layout)| {
                            std::array::from_fn(|parity| {
                                let entries: Vec<_> = entry
                                    .bindings
                                    .iter()
                                    .map(|b| wgpu::BindGroupEntry {
                                        binding: b.binding,
                                        resource: wgpu::BindingResource::Buffer(
                                            buffers.resolve(b.res, parity),
                                        ),
                                    })
                                    .collect();
                                device.create_bind_group(&wgpu::BindGroupDescriptor {
                                    label: Some(&format!(
                                        "selvedge.{}.{}.{parity}",
                                        st.desc.name, entry.name
                                    )),
                                    layout,
                                    entries: &entries,
                                })
                            })
                        })
                        .collect()
                })
                .collect(),
        )
    }
}

/// Positions in an engine's vertex buffer: f32 triples at `offset_bytes + i * stride_bytes`.
#[derive(Clone, Copy, Debug)]
pub struct VertexBuffer<'a> {
    pub buffer: &'a wgpu::Buffer,
    pub offset_bytes: u64,
    pub stride_bytes: u64,
    pub num_vertices: usize,
}

/// A collision detector for one mesh topology on one device.
pub struct Detector {
    pipelines: Arc<Pipelines>,
    topology: Topology,
    plan: Plan,
    params: Params,
    config: Config,
    capacities: Capacities,
    buffers: Buffers,
    bind_groups: BindGroups,
    built: bool,
    /// Staging for [`Detector::read_raw`], grown on demand.
    readback: Option<wgpu::Buffer>,
    /// Traversal cost of the first frame after the last build (None until measured).
    visits_at_build: Option<u32>,
    rebuilds: usize,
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
        let det = Self::with_topology(device, queue, pipelines, topology, None, config)?;
        det.write_positions(queue, &mesh.positions);
        Ok(det)
    }

    /// Like [`Detector::new`], reading positions from the engine's vertex buffer (it needs
    /// `BufferUsages::STORAGE`). Positions are f32 triples at `offset_bytes + i * stride_bytes`
    /// (both multiples of 4). Non-finite values there are detected on the GPU and reported.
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
        let topology = Topology::new(num_vertices, triangles)?;
        let pos = PositionBuffer {
            buffer: vertex_buffer.clone(),
            offset_words: (offset_bytes / 4) as u32,
            stride_words: (stride_bytes / 4) as u32,
            owned: false,
        };
        Self::with_topology(device, queue, pipelines, topology, Some(pos), config)
    }

    fn with_topology(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        topology: Topology,
        positions: Option<PositionBuffer>,
        config: Config,
    ) -> Result<Self> {
        check_thickness(config.thickness)?;
        let shape = TreeShape::new(topology.num_triangles());
        let plan = Plan::new(shape, config.schedule);
        let capacities = config
            .capacities
            .unwrap_or_else(|| Capacities::for_triangles(shape.triangles));
        let sizes = BufferSizes::new(
            topology.num_vertices,
            topology.edges.len() as u32,
            &shape,
            &capacities,
            &plan,
        );
        check_limits(device, &sizes)?;
        let buffers = Buffers::new(
            device,
            sizes,
            positions,
            bytemuck::cast_slice(&topology.triangles),
            bytemuck::cast_slice(&topology.tri_edges),
            &plan.table_bytes(),
        );
        let bind_groups = BindGroups::new(device, &pipelines, &buffers);
        let pos = &buffers.positions;
        let params = Params {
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
            cap_pairs: capacities.pairs,
            cap_vf: capacities.vertex_face,
            cap_ee: capacities.edge_edge,
            ..Default::default()
        };
        queue.write_buffer(&buffers.params, 0, bytemuck::bytes_of(&params));
        Ok(Self {
            pipelines,
            topology,
            plan,
            params,
            config,
            capacities,
            buffers,
            bind_groups,
            built: false,
            readback: None,
            visits_at_build: None,
            rebuilds: 0,
        })
    }

    fn write_positions(&self, queue: &wgpu::Queue, positions: &[[f32; 3]]) {
        queue.write_buffer(
            &self.buffers.positions.buffer,
            0,
            bytemuck::cast_slice(positions),
        );
    }

    /// New positions for the next frame (same topology). Not needed with a vertex buffer.
    ///
    /// # Errors
    /// Wrong count, non-finite values, or a detector reading an engine's vertex buffer.
    pub fn set_positions(&self, queue: &wgpu::Queue, positions: &[[f32; 3]]) -> Result<()> {
        if positions.len() != self.topology.num_vertices as usize {
            return Err(Error::PositionCount {
                expected: self.topology.num_vertices as usize,
                got: positions.len(),
            });
        }
        if !self.buffers.positions.owned {
            return Err(Error::BadPositionLayout(
                "positions come from the engine's vertex buffer; write that buffer instead".into(),
            ));
        }
        check_positions(positions)?;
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
        Ok(())
    }

    pub fn topology(&self) -> &Topology {
        &self.topology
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
        self.buffers.total_bytes()
            - if self.buffers.positions.owned {
                0
            } else {
                self.buffers.sizes.positions
            }
    }
    pub fn outputs(&self) -> OutputBuffers<'_> {
        OutputBuffers {
            pairs: &self.buffers.pairs,
            vertex_face: &self.buffers.vertex_face,
            edge_edge: &self.buffers.edge_edge,
            counters: &self.buffers.counters,
            capacities: self.capacities,
        }
    }
    /// Internal buffers, for stage tests and validators.
    pub fn buffers(&self) -> &Buffers {
        &self.buffers
    }

    fn bind(
        &self,
        stage: &str,
        entry: &str,
        parity: usize,
    ) -> (&wgpu::ComputePipeline, &wgpu::BindGroup) {
        let (i, st) = self.pipelines.stage(stage);
        let e = st.desc.entry(entry);
        (&st.pipelines[e], &self.bind_groups.0[i][e][parity])
    }

    fn dispatch(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        stage: &str,
        entry: &str,
        parity: usize,
        d: Dispatch,
        dynamic: bool,
    ) {
        let (pipeline, bg) = self.bind(stage, entry, parity);
        pass.set_pipeline(pipeline);
        let offsets = [d.offset()];
        pass.set_bind_group(0, bg, if dynamic { &offsets[..] } else { &[] });
        pass.dispatch_workgroups(d.groups[0], d.groups[1], 1);
    }

    /// Records the build (once per topology, or to rebuild a stale tree): centroids, ownership,
    /// then per level centroid bounds, longest axis, sort and subdivision, the bottom ten
    /// levels in one `subtree` dispatch. Call
    /// [`Detector::record_frame`] after it for contacts.
    pub fn record_build(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        mode: PassMode,
        profiler: Option<&mut Profiler>,
    ) {
        self.record_build_until(encoder, mode, profiler, None);
        self.built = true;
        // A new tree: the next observed frame sets the rebuild policy's baseline.
        self.visits_at_build = None;
    }

    /// The build, stopped right after the sort of level `stop` (stage tests read the keys).
    pub fn record_build_until(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        mode: PassMode,
        mut profiler: Option<&mut Profiler>,
        stop: Option<u32>,
    ) {
        let b = &self.buffers;
        let k = self.plan.shape.triangles;
        encoder.clear_buffer(&b.node_bounds, 0, None);
        encoder.clear_buffer(&b.vertex_owner, 0, None);
        encoder.clear_buffer(&b.edge_owner, 0, None);
        if k == 0 {
            return;
        }
        let begin = |encoder: &mut wgpu::CommandEncoder,
                     label: &'static str,
                     profiler: &mut Option<&mut Profiler>| {
            let timestamp_writes = profiler.as_deref_mut().and_then(|p| p.pass(label));
            encoder
                .begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(label),
                    timestamp_writes,
                })
                .forget_lifetime()
        };
        let wide = |threads| Dispatch {
            slot: 0,
            groups: fold_groups(threads, WG_WIDE),
        };
        {
            let mut pass = begin(encoder, "selvedge.centroid_aabb", &mut profiler);
            let groups = [fold_groups(self.plan.shape.virtual_len, WG_WIDE)[0], 1];
            self.dispatch(
                &mut pass,
                "centroid_aabb",
                "centroids",
                0,
                Dispatch { slot: 0, groups },
                false,
            );
        }
        {
            let mut pass = begin(encoder, "selvedge.r_triangle", &mut profiler);
            self.dispatch(&mut pass, "r_triangle", "claim", 0, wide(k), false);
            self.dispatch(&mut pass, "r_triangle", "mark", 0, wide(k), false);
        }
        // Per level: centroid_aabb.bounds -> longest_axis -> bitonic_sort -> subdivide.
        let mut fused = (mode == PassMode::Fused)
            .then(|| begin(encoder, "selvedge.build_levels", &mut profiler));
        // The bottom levels go to one `subtree` dispatch, except for stage tests that stop
        // after a level's sort (they read that level's keys, which `subtree` keeps on chip).
        let subtree = self.plan.subtree.filter(|_| stop.is_none());
        let levels = match subtree {
            Some(_) => self.plan.per_level(),
            None => &self.plan.levels[..],
        };
        for lp in levels {
            let parity = (lp.level % 2) as usize;
            let at = |groups| Dispatch {
                slot: lp.slot,
                groups,
            };
            let steps: [(&'static str, &'static str); 4] = [
                ("selvedge.centroid_aabb", "bounds"),
                ("selvedge.longest_axis", "main"),
                ("selvedge.bitonic_sort", ""),
                ("selvedge.subdivide", "main"),
            ];
            for (label, entry) in steps {
                let mut own = if fused.is_none() {
                    Some(begin(encoder, label, &mut profiler))
                } else {
                    None
                };
                let pass = fused.as_mut().or(own.as_mut()).unwrap();
                match label {
                    "selvedge.centroid_aabb" => self.dispatch(
                        pass,
                        "centroid_aabb",
                        entry,
                        parity,
                        at(lp.slot_groups),
                        true,
                    ),
                    "selvedge.longest_axis" => self.dispatch(
                        pass,
                        "longest_axis",
                        entry,
                        parity,
                        at(lp.node_groups),
                        true,
                    ),
                    "selvedge.bitonic_sort" => {
                        for step in &lp.sort {
                            match *step {
                                SortStep::Local(d) => self.dispatch(
                                    pass,
                                    "bitonic_sort",
                                    "sort_local",
                                    parity,
                                    d,
                                    true,
                                ),
                                SortStep::Global(d) => self.dispatch(
                                    pass,
                                    "bitonic_sort",
                                    "merge_global",
                                    parity,
                                    d,
                                    true,
                                ),
                            }
                        }
                        if stop == Some(lp.level) {
                            return;
                        }
                    }
                    _ => self.dispatch(pass, "subdivide", entry, parity, at(lp.slot_groups), true),
                }
            }
        }
        if let Some((first, d)) = subtree {
            let mut own = fused
                .is_none()
                .then(|| begin(encoder, "selvedge.subtree", &mut profiler));
            let pass = fused.as_mut().or(own.as_mut()).unwrap();
            self.dispatch(pass, "subtree", "main", (first % 2) as usize, d, true);
        }
        drop(fused);
    }

    /// Records one frame: refit (chunks of levels, deepest first), traversal, narrow
    /// phase, and a copy of the counters for [`Detector::counts`]. Allocates nothing.
    ///
    /// # Panics
    /// If [`Detector::record_build`] was never recorded.
    pub fn record_frame(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        mut profiler: Option<&mut Profiler>,
    ) {
        assert!(
            self.built,
            "record_build must be recorded before record_frame"
        );
        let b = &self.buffers;
        let k = self.plan.shape.triangles;
        encoder.clear_buffer(&b.counters, 0, None);
        if k > 0 {
            let mut begin = |label: &'static str, encoder: &mut wgpu::CommandEncoder| {
                let timestamp_writes = profiler.as_deref_mut().and_then(|p| p.pass(label));
                encoder
                    .begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some(label),
                        timestamp_writes,
                    })
                    .forget_lifetime()
            };
            {
                let mut pass = begin("selvedge.refit", encoder);
                for &d in &self.plan.refit {
                    self.dispatch(&mut pass, "refit", "chunk", 0, d, true);
                }
            }
            {
                let mut pass = begin("selvedge.traverse", encoder);
                self.dispatch(
                    &mut pass,
                    "traverse",
                    "main",
                    0,
                    Dispatch {
                        slot: 0,
                        groups: fold_groups(k, WG_TRAVERSE),
                    },
                    false,
                );
            }
            {
                let mut pass = begin("selvedge.narrow_phase", encoder);
                self.dispatch(
                    &mut pass,
                    "narrow_phase",
                    "prepare",
                    0,
                    Dispatch {
                        slot: 0,
                        groups: [1, 1],
                    },
                    false,
                );
                let (pipeline, bg) = self.bind("narrow_phase", "main", 0);
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, bg, &[]);
                pass.dispatch_workgroups_indirect(&b.args, 0);
            }
        }
        encoder.copy_buffer_to_buffer(
            &b.counters,
            0,
            &b.counters_readback,
            0,
            4 * NUM_COUNTERS as u64,
        );
    }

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

    fn check(&self, c: &Counts) -> Result<()> {
        if c.flags & FLAG_NONFINITE != 0 {
            return Err(Error::NonFiniteOnGpu);
        }
        let caps = &self.capacities;
        for (what, needed, capacity) in [
            ("triangle pairs", c.pairs, caps.pairs),
            ("vertex-face contacts", c.vertex_face, caps.vertex_face),
            ("edge-edge contacts", c.edge_edge, caps.edge_edge),
        ] {
            if needed > capacity {
                return Err(Error::Overflow {
                    what,
                    needed: needed as u64,
                    capacity: capacity as u64,
                });
            }
        }
        Ok(())
    }

    /// Grows the outputs to hold `c` (with headroom) and rebuilds the bind groups that use them.
    fn regrow(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, c: &Counts) -> Result<()> {
        let grow = |need: u32, cap: u32| {
            if need > cap {
                need.saturating_add(need / 4).max(cap)
            } else {
                cap
            }
        };
        let caps = Capacities {
            pairs: grow(c.pairs, self.capacities.pairs),
            vertex_face: grow(c.vertex_face, self.capacities.vertex_face),
            edge_edge: grow(c.edge_edge, self.capacities.edge_edge),
        };
        let sizes = BufferSizes::new(
            self.topology.num_vertices,
            self.topology.edges.len() as u32,
            &self.plan.shape,
            &caps,
            &self.plan,
        );
        check_limits(device, &sizes)?;
        self.buffers.regrow_outputs(device, sizes);
        self.capacities = caps;
        self.params.cap_pairs = caps.pairs;
        self.params.cap_vf = caps.vertex_face;
        self.params.cap_ee = caps.edge_edge;
        queue.write_buffer(&self.buffers.params, 0, bytemuck::bytes_of(&self.params));
        self.bind_groups = BindGroups::new(device, &self.pipelines, &self.buffers);
        Ok(())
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

    /// Feeds the rebuild policy one frame's traversal cost.
    /// Feeds the rebuild policy one frame's [`Counts::visits`]: the first frame after a build
    /// sets the baseline; a later frame past `rebuild_factor` times it returns true and marks the
    /// tree stale ([`Detector::detect`] then rebuilds; callers who record frames themselves
    /// record a build).
    pub fn observe_visits(&mut self, visits: u32) -> bool {
        let Some(base) = self.visits_at_build else {
            self.visits_at_build = Some(visits.max(1));
            return false;
        };
        let stale = self
            .config
            .rebuild_factor
            .is_some_and(|f| visits as f64 > f as f64 * base as f64);
        if stale {
            self.built = false;
            self.rebuilds += 1;
        }
        stale
    }

    /// How many rebuilds the policy has asked for so far.
    pub fn rebuilds_requested(&self) -> usize {
        self.rebuilds
    }
}

fn check_limits(device: &wgpu::Device, sizes: &BufferSizes) -> Result<()> {
    let limits = device.limits();
    let (what, needed) = sizes.largest();
    for (limit, available) in [
        (
            "max_storage_buffer_binding_size",
            limits.max_storage_buffer_binding_size,
        ),
        ("max_buffer_size", limits.max_buffer_size),
    ] {
        if needed > available {
            return Err(Error::DeviceLimit {
                what,
                limit,
                needed,
                available,
            });
        }
    }
    Ok(())
}
