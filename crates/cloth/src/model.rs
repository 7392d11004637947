//! The cloth on the GPU: its buffers, bind groups and the per-step recording
//! integrate -> stretch -> shapes -> (build) -> refit + detect -> respond, all into the
//! caller's encoder. The detector reads the cloth's own position buffer (a [`VertexBuffer`] of
//! vec4 xyz + inverse mass), so positions never leave the GPU.

use std::sync::Arc;

use selvedge::{
    Config, Detector, FrameId, ObstacleId, PassMode, Pipelines, Profiler, VertexBuffer,
};
use wgpu::util::DeviceExt;

use crate::constraints::{self, Coloured};
mod bind;
pub mod guard;
mod readback;

use crate::kernels::{bind, groups, Kernels};
use crate::params::{Colour, StepParams, COLOUR_SLOT};
use crate::scene::Scene;
use crate::Error;
use bind::{object_groups, ContactGroups, ObjectGroups};

/// Iterations of the stretch solve and of the contact response per step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Iterations {
    pub stretch: u32,
    pub respond: u32,
}

impl Default for Iterations {
    fn default() -> Self {
        Self {
            stretch: 6,
            respond: 4,
        }
    }
}

pub struct Cloth {
    pub detector: Detector,
    pub num_verts: u32,
    pub num_tris: u32,
    pub iterations: Iterations,
    /// xyz + inverse mass per vertex (VERTEX | STORAGE): the state, and what the renderer draws.
    pub positions: wgpu::Buffer,
    pub prev: wgpu::Buffer,
    /// Triangles, u32 x3 (STORAGE | INDEX).
    pub triangles: wgpu::Buffer,
    /// 1 per vertex a contact moved this step (STORAGE | VERTEX).
    pub touched: wgpu::Buffer,
    pub anchor: wgpu::Buffer,
    params: wgpu::Buffer,
    accum: wgpu::Buffer,
    pub coloured: Coloured,
    kernels: Kernels,
    integrate: wgpu::BindGroup,
    stretch: Vec<wgpu::BindGroup>,
    shapes: wgpu::BindGroup,
    apply: wgpu::BindGroup,
    contacts: ContactGroups,
    objects: Option<ObjectGroups>,
    /// The scene's obstacles as one mesh in the detector (cloth-object contacts), if any.
    pub obstacle: Option<ObstacleId>,
    /// With `Scene::ccd`: each step stopped short of its earliest self impact.
    pub guard: Option<guard::Guard>,
    device: wgpu::Device,
}

fn storage(
    device: &wgpu::Device,
    label: &str,
    contents: &[u8],
    extra: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC
            | extra,
    })
}

/// xyz + inverse mass (0 for pinned vertices).
pub fn initial_state(scene: &Scene) -> Vec<[f32; 4]> {
    scene
        .mesh
        .positions
        .iter()
        .zip(&scene.pin_group)
        .map(|(p, &g)| [p[0], p[1], p[2], if g == 0 { 1.0 } else { 0.0 }])
        .collect()
}

/// xyz + pin group (integrate's kinematic targets).
pub fn anchor_state(scene: &Scene) -> Vec<[f32; 4]> {
    scene
        .mesh
        .positions
        .iter()
        .zip(&scene.pin_group)
        .map(|(p, &g)| [p[0], p[1], p[2], g as f32])
        .collect()
}

impl Cloth {
    /// Uploads the scene's cloth, colours its constraints and makes a detector on its
    /// position buffer.
    ///
    /// # Errors
    /// Shader compilation, or the detector's errors (mesh over the device's limits).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        scene: &Scene,
        iterations: Iterations,
    ) -> Result<Self, Error> {
        let kernels = Kernels::new(device)?;
        let mesh = &scene.mesh;
        let state = initial_state(scene);
        let v = wgpu::BufferUsages::VERTEX;
        let positions = storage(device, "cloth.positions", bytemuck::cast_slice(&state), v);
        let prev = storage(device, "cloth.prev", bytemuck::cast_slice(&state), v);
        let anchor_data = anchor_state(scene);
        let anchor = storage(
            device,
            "cloth.anchor",
            bytemuck::cast_slice(&anchor_data),
            v,
        );
        let triangles = storage(
            device,
            "cloth.triangles",
            bytemuck::cast_slice(&mesh.triangles),
            wgpu::BufferUsages::INDEX,
        );
        let n = mesh.num_vertices() as u32;
        let touched = storage(
            device,
            "cloth.touched",
            &vec![0u8; 4 * n.max(1) as usize],
            v,
        );
        let accum = storage(device, "cloth.accum", &vec![0u8; 16 * n.max(1) as usize], v);
        let coloured = constraints::build(&scene.rest, &mesh.triangles, 1.0, scene.bend);
        let cons = storage(
            device,
            "cloth.constraints",
            bytemuck::cast_slice(&coloured.constraints),
            wgpu::BufferUsages::empty(),
        );
        let mut slots = vec![0u8; COLOUR_SLOT as usize * coloured.colours.len().max(1)];
        for (k, &(first, count)) in coloured.colours.iter().enumerate() {
            let c = Colour {
                first,
                count,
                _pad: [0; 2],
            };
            let at = k * COLOUR_SLOT as usize;
            slots[at..at + 16].copy_from_slice(bytemuck::bytes_of(&c));
        }
        let colours = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cloth.colours"),
            contents: &slots,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cloth.params"),
            contents: bytemuck::bytes_of(&scene.params_at(0)),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let obstacle_mesh = scene.obstacle_mesh(0);
        let with_obstacle = !(scene.analytic || obstacle_mesh.triangles.is_empty());
        let guard = if scene.ccd {
            let buffers = (&prev, &positions);
            let cloth = (n, &mesh.triangles[..]);
            let o = with_obstacle.then_some(&obstacle_mesh);
            let p = pipelines.clone();
            Some(guard::Guard::new(
                device, queue, p, buffers, cloth, o, &kernels,
            )?)
        } else {
            None
        };
        let mut detector = Detector::with_vertex_buffer(
            device,
            queue,
            pipelines,
            VertexBuffer {
                buffer: &positions,
                offset_bytes: 0,
                stride_bytes: 16,
                num_vertices: n as usize,
            },
            &mesh.triangles,
            Config::new(scene.h),
        )?;
        let obstacle = if !with_obstacle {
            None
        } else {
            let id = detector.add_obstacle(queue, &obstacle_mesh)?;
            detector.set_obstacle_moving(id, scene.walls.is_some());
            Some(id)
        };
        let k = &kernels;
        let integrate = bind(
            device,
            &k.integrate,
            "cloth.integrate",
            &[(0, &params), (1, &positions), (2, &prev), (3, &anchor)],
        );
        let stretch = (0..coloured.colours.len())
            .map(|c| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("cloth.stretch"),
                    layout: &k.stretch.get_bind_group_layout(0),
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                buffer: &colours,
                                offset: c as u64 * COLOUR_SLOT,
                                size: wgpu::BufferSize::new(16),
                            }),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: positions.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 3,
                            resource: cons.as_entire_binding(),
                        },
                    ],
                })
            })
            .collect();
        let shapes = bind(
            device,
            &k.shapes,
            "cloth.shapes",
            &[(0, &params), (1, &positions), (2, &prev)],
        );
        let apply = bind(
            device,
            &k.apply,
            "cloth.apply",
            &[
                (0, &params),
                (1, &positions),
                (2, &prev),
                (3, &accum),
                (4, &touched),
            ],
        );
        let contacts = Self::contact_groups(
            device, &kernels, &detector, &params, &positions, &prev, &accum, &triangles,
        );
        let objects = Self::detector_lists(&detector, obstacle).map(|lists| {
            let own = [&params, &positions, &prev, &accum, &triangles];
            object_groups(device, &kernels, own, lists)
        });
        Ok(Self {
            detector,
            num_verts: n,
            num_tris: mesh.num_triangles() as u32,
            iterations,
            positions,
            prev,
            triangles,
            touched,
            anchor,
            params,
            accum,
            coloured,
            kernels,
            integrate,
            stretch,
            shapes,
            apply,
            contacts,
            objects,
            obstacle,
            guard,
            device: device.clone(),
        })
    }

    /// Writes the step parameters with this cloth's list capacities and obstacle layout.
    pub fn write_params(&self, queue: &wgpu::Queue, params: &StepParams) {
        let mut p = StepParams {
            cap_vf: self.contacts.cap_vf,
            cap_ee: self.contacts.cap_ee,
            ..*params
        };
        if let Some(o) = &self.objects {
            [p.cap_ovf, p.cap_ofv, p.cap_oee] = o.capacities;
            p.obj_offset = o.offset_words;
            p.obj_stride = o.stride_words;
        }
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&p));
    }

    /// Writes a state (xyz + inverse mass) to positions and prev (tests start mid-scene).
    pub fn write_state(&self, queue: &wgpu::Queue, positions: &[[f32; 4]], prev: &[[f32; 4]]) {
        queue.write_buffer(&self.positions, 0, bytemuck::cast_slice(positions));
        queue.write_buffer(&self.prev, 0, bytemuck::cast_slice(prev));
    }

    /// Records one step for `params` (written now, so it applies to this step's submission):
    /// one compute pass per stage, the detector's build when it asks for one, its frame on the
    /// predicted positions, then `iterations.respond` rounds of respond + apply; with the guard
    /// (`Scene::ccd`), its CCD frame and the step stopped short of its earliest impact.
    pub fn record_step(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        params: &StepParams,
        mut profiler: Option<&mut Profiler>,
    ) -> FrameId {
        if self.detector.generation() != self.contacts.generation {
            self.rebind();
        }
        self.write_params(queue, params);
        let k = &self.kernels;
        let vg = groups(self.num_verts);
        encoder.clear_buffer(&self.touched, 0, None);
        {
            let mut pass = Profiler::begin_pass(encoder, "cloth.integrate", &mut profiler);
            pass.set_pipeline(&k.integrate);
            pass.set_bind_group(0, &self.integrate, &[]);
            pass.dispatch_workgroups(vg, 1, 1);
        }
        {
            let mut pass = Profiler::begin_pass(encoder, "cloth.stretch", &mut profiler);
            pass.set_pipeline(&k.stretch);
            for _ in 0..self.iterations.stretch {
                for (bg, &(_, count)) in self.stretch.iter().zip(&self.coloured.colours) {
                    pass.set_bind_group(0, bg, &[]);
                    pass.dispatch_workgroups(groups(count), 1, 1);
                }
            }
        }
        {
            let mut pass = Profiler::begin_pass(encoder, "cloth.shapes", &mut profiler);
            pass.set_pipeline(&k.shapes);
            pass.set_bind_group(0, &self.shapes, &[]);
            pass.dispatch_workgroups(vg, 1, 1);
        }
        if self.detector.needs_build() {
            self.detector
                .record_build(encoder, PassMode::Fused, profiler.as_deref_mut());
        }
        let frame = self.detector.record_frame(encoder, profiler.as_deref_mut());
        self.record_respond(encoder, profiler.as_deref_mut());
        if let Some(g) = &mut self.guard {
            let buffers = (&self.prev, &self.positions);
            g.record(
                &self.device,
                queue,
                &self.kernels,
                buffers,
                encoder,
                profiler,
            );
        }
        frame
    }

    /// Records the response alone: `iterations.respond` rounds of respond (self lists, then
    /// the cloth-object lists when set) + apply, with the parameters last written.
    pub fn record_respond(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        mut profiler: Option<&mut Profiler>,
    ) {
        // Rounds of every contact, then one of the obstacles' alone: obstacles do not give way,
        // so a cloth vertex that self contacts pushed towards one is put back h outside it.
        let rounds = self.iterations.respond + u32::from(self.objects.is_some());
        for round in 0..rounds {
            let with_self = round < self.iterations.respond;
            encoder.clear_buffer(&self.accum, 0, None);
            {
                let mut pass = Profiler::begin_pass(encoder, "cloth.respond", &mut profiler);
                self.dispatch_respond(&mut pass, with_self);
            }
            let mut pass = Profiler::begin_pass(encoder, "cloth.apply", &mut profiler);
            pass.set_pipeline(&self.kernels.apply);
            pass.set_bind_group(0, &self.apply, &[]);
            pass.dispatch_workgroups(groups(self.num_verts), 1, 1);
        }
    }

    /// The respond passes of one round: self lists (when `with_self`), then cloth-object lists.
    fn dispatch_respond(&self, pass: &mut wgpu::ComputePass<'_>, with_self: bool) {
        let (k, c) = (&self.kernels, &self.contacts);
        if with_self {
            pass.set_pipeline(&k.respond_vf);
            pass.set_bind_group(0, &c.vf, &[]);
            pass.dispatch_workgroups(groups(c.cap_vf), 1, 1);
            pass.set_pipeline(&k.respond_ee);
            pass.set_bind_group(0, &c.ee, &[]);
            pass.dispatch_workgroups(groups(c.cap_ee), 1, 1);
        }
        if let Some(o) = &self.objects {
            let passes = [
                (&k.respond_ovf, &o.vf),
                (&k.respond_ofv, &o.fv),
                (&k.respond_oee, &o.ee),
            ];
            for ((pipeline, group), cap) in passes.into_iter().zip(o.capacities) {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, group, &[]);
                pass.dispatch_workgroups(groups(cap), 1, 1);
            }
        }
    }
}
