//! `Scene::ccd`'s guard (wgsl/guard.wgsl): a second detector, CCD at thickness 0 from the step's
//! start (`prev`) to its end (`positions`), with the scene's obstacle mesh where the step leaves
//! it, and the step stopped short of its earliest impact.

use std::sync::Arc;

use selvedge::{Config, Detector, Mesh, ObstacleId, PassMode, Pipelines, Profiler, VertexBuffer};
use wgpu::util::DeviceExt;

use crate::kernels::{bind, groups, Kernels};
use crate::Error;

/// `GuardParams` in wgsl/guard.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GuardParams {
    pub num_verts: u32,
    pub cap_pairs: u32,
    pub cap_ccd: u32,
    pub cap_object_pairs: u32,
    pub cap_object_ccd: u32,
    pub _pad: [u32; 3],
}

pub struct Guard {
    /// CCD over the step, thickness 0: impacts are the step's first touches.
    pub detector: Detector,
    params: wgpu::Buffer,
    /// The earliest impact's complemented bits (0: none).
    first: wgpu::Buffer,
    earliest: wgpu::BindGroup,
    /// With an obstacle: its id in the guard's detector, and `earliest_object`'s group.
    obstacle: Option<(ObstacleId, wgpu::BindGroup)>,
    stop_short: wgpu::BindGroup,
    generation: u64,
    num_verts: u32,
}

/// The guard's bind groups: `earliest`, `earliest_object` (with an obstacle), `stop_short`.
type Groups = (wgpu::BindGroup, Option<wgpu::BindGroup>, wgpu::BindGroup);

fn vec4s(buffer: &wgpu::Buffer, n: u32) -> VertexBuffer<'_> {
    VertexBuffer {
        buffer,
        offset_bytes: 0,
        stride_bytes: 16,
        num_vertices: n as usize,
    }
}

impl Guard {
    /// # Errors
    /// The detector's (a mesh over the device's limits).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        (prev, positions): (&wgpu::Buffer, &wgpu::Buffer),
        (n, triangles): (u32, &[[u32; 3]]),
        obstacle: Option<&Mesh>,
        kernels: &Kernels,
    ) -> Result<Self, Error> {
        let mut detector = Detector::with_vertex_buffers(
            device,
            queue,
            pipelines,
            vec4s(prev, n),
            vec4s(positions, n),
            triangles,
            Config::new(0.0),
        )?;
        let id = obstacle
            .map(|o| detector.add_obstacle(queue, o))
            .transpose()?;
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cloth.guard.params"),
            contents: &[0; std::mem::size_of::<GuardParams>()],
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let first = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cloth.guard.first"),
            contents: &[0; 16],
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let (earliest, object, stop_short) = Self::groups(
            device,
            kernels,
            &detector,
            &params,
            &first,
            (prev, positions),
        );
        Ok(Self {
            generation: detector.generation(),
            detector,
            params,
            first,
            earliest,
            obstacle: id.zip(object),
            stop_short,
            num_verts: n,
        })
    }

    /// The obstacle where this step ends (the scene's moving walls), static over the step:
    /// the guard stops the cloth, not the walls, so the cloth's motion is checked against the
    /// pose the walls keep.
    ///
    /// # Errors
    /// Positions the detector refuses (a count other than the walls', non-finite values).
    pub fn place_obstacle(&mut self, queue: &wgpu::Queue, at: &Mesh) -> Result<(), Error> {
        if let Some((id, _)) = self.obstacle {
            self.detector
                .write_obstacle_positions(queue, id, &at.positions)?;
        }
        Ok(())
    }

    fn groups(
        device: &wgpu::Device,
        k: &Kernels,
        det: &Detector,
        params: &wgpu::Buffer,
        first: &wgpu::Buffer,
        (prev, positions): (&wgpu::Buffer, &wgpu::Buffer),
    ) -> Groups {
        let out = det.outputs();
        let earliest = bind(
            device,
            &k.guard_earliest,
            "cloth.guard.earliest",
            &[
                (0, params),
                (1, out.counters),
                (2, out.vertex_face_ccd),
                (3, out.edge_edge_ccd),
                (4, first),
            ],
        );
        let o = &out.cloth_object;
        let object = (det.num_obstacles() > 0).then(|| {
            bind(
                device,
                &k.guard_earliest_object,
                "cloth.guard.earliest_object",
                &[
                    (0, params),
                    (1, out.counters),
                    (4, first),
                    (7, o.vertex_face_ccd),
                    (8, o.face_vertex_ccd),
                    (9, o.edge_edge_ccd),
                ],
            )
        });
        let stop_short = bind(
            device,
            &k.guard_stop_short,
            "cloth.guard.stop_short",
            &[(0, params), (4, first), (5, positions), (6, prev)],
        );
        (earliest, object, stop_short)
    }

    /// Records the guard after the step's response: the CCD frame (its build when it asks for
    /// one), the earliest impact, the step stopped short of it.
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        kernels: &Kernels,
        buffers: (&wgpu::Buffer, &wgpu::Buffer),
        encoder: &mut wgpu::CommandEncoder,
        mut profiler: Option<&mut Profiler>,
    ) -> selvedge::FrameId {
        if self.detector.generation() != self.generation {
            let (earliest, object, stop_short) = Self::groups(
                device,
                kernels,
                &self.detector,
                &self.params,
                &self.first,
                buffers,
            );
            (self.earliest, self.stop_short) = (earliest, stop_short);
            self.obstacle = self.obstacle.take().map(|(id, _)| id).zip(object);
            self.generation = self.detector.generation();
        }
        let caps = self.detector.capacities();
        let p = GuardParams {
            num_verts: self.num_verts,
            cap_pairs: caps.pairs,
            cap_ccd: caps.ccd,
            cap_object_pairs: caps.cloth_object_pairs,
            cap_object_ccd: caps.cloth_object_ccd,
            _pad: [0; 3],
        };
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&p));
        // Its detector's passes go unprofiled: they carry the main detector's labels, whose
        // times `Run::stage_ms` would take for the main detector's (`cloth.guard` below is the
        // guard's own pass).
        if self.detector.needs_build() {
            self.detector.record_build(encoder, PassMode::Fused, None);
        }
        let frame = self.detector.record_frame(encoder, None);
        encoder.clear_buffer(&self.first, 0, None);
        let mut pass = Profiler::begin_pass(encoder, "cloth.guard", &mut profiler);
        pass.set_pipeline(&kernels.guard_earliest);
        pass.set_bind_group(0, &self.earliest, &[]);
        pass.dispatch_workgroups(groups(caps.ccd), 1, 1);
        if let Some((_, group)) = &self.obstacle {
            pass.set_pipeline(&kernels.guard_earliest_object);
            pass.set_bind_group(0, group, &[]);
            pass.dispatch_workgroups(groups(caps.cloth_object_ccd), 1, 1);
        }
        pass.set_pipeline(&kernels.guard_stop_short);
        pass.set_bind_group(0, &self.stop_short, &[]);
        pass.dispatch_workgroups(groups(self.num_verts), 1, 1);
        frame
    }
}
