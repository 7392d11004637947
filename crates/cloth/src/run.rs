//! Running a scene: steps (one encoder, one submission each; the counters read back after it),
//! and frames of `steps_per_frame` steps with their statistics, penetrations included.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use selvedge::cpu::cloth_object::CpuObstacle;
use selvedge::cpu::CpuPipeline;
use selvedge::{Counts, Pipelines, Profiler, RawContacts, Topology};

use crate::model::{Cloth, Iterations};
use crate::scene::Scene;
use crate::Error;

/// One frame's numbers (a CSV row).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    pub frame: u32,
    /// Steps run so far.
    pub step: u32,
    /// Self contacts after the frame's last step's detection.
    pub vertex_face: u32,
    pub edge_edge: u32,
    /// Cloth-object contacts: cloth vertex-obstacle face, cloth face-obstacle vertex, edge-edge.
    pub object_vf: u32,
    pub object_fv: u32,
    pub object_ee: u32,
    /// Intersecting cloth triangle pairs after the frame (exact f64 test).
    pub penetrations: usize,
    /// Intersecting cloth-obstacle triangle pairs after the frame.
    pub obstacle_penetrations: usize,
    /// Mean wall time of the frame's steps (record, submit, wait for the counters).
    pub step_ms: f64,
    /// A contact list overflowed in some step of the frame (it was grown for the next).
    pub overflowed: bool,
    /// Tree rebuilds requested so far.
    pub rebuilds: usize,
}

impl FrameStats {
    /// Self and cloth-object contacts together.
    pub fn contacts(&self) -> u32 {
        self.vertex_face + self.edge_edge + self.object_vf + self.object_fv + self.object_ee
    }

    pub const CSV_HEADER: &'static str = "frame,step,vertex_face,edge_edge,object_vf,object_fv,object_ee,contacts,penetrations,obstacle_penetrations,step_ms,overflowed,rebuilds";

    pub fn csv_row(&self) -> String {
        format!(
            "{},{},{},{},{},{},{},{},{},{},{:.3},{},{}",
            self.frame,
            self.step,
            self.vertex_face,
            self.edge_edge,
            self.object_vf,
            self.object_fv,
            self.object_ee,
            self.contacts(),
            self.penetrations,
            self.obstacle_penetrations,
            self.step_ms,
            u8::from(self.overflowed),
            self.rebuilds
        )
    }
}

pub struct Run {
    pub scene: Scene,
    pub cloth: Cloth,
    /// Steps recorded so far.
    pub step: u32,
    pub frame: u32,
    /// GPU timestamps per stage, when asked for and the adapter has them.
    pub profiler: Option<Profiler>,
    /// Summed GPU time per pass label (ms) over the profiled steps.
    pub stage_ms: BTreeMap<&'static str, f64>,
    pub profiled_steps: u32,
    pub last_counts: Counts,
    /// Steps the guard (`Scene::ccd`) stopped short of an impact.
    pub guard_stops: u32,
}

impl Run {
    /// # Errors
    /// As [`Cloth::new`].
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pipelines: Arc<Pipelines>,
        scene: Scene,
        iterations: Iterations,
        profile: bool,
    ) -> Result<Self, Error> {
        let cloth = Cloth::new(device, queue, pipelines, &scene, iterations)?;
        let profiler = if profile {
            Profiler::new(device, queue, 128)
        } else {
            None
        };
        Ok(Self {
            scene,
            cloth,
            step: 0,
            frame: 0,
            profiler,
            stage_ms: BTreeMap::new(),
            profiled_steps: 0,
            last_counts: Counts::default(),
            guard_stops: 0,
        })
    }

    /// One step: recorded, submitted, its counters waited for. Grows the contact lists after an
    /// overflow and lets the detector's rebuild policy see the traversal cost.
    ///
    /// # Errors
    /// Non-finite positions, mapping errors.
    pub async fn step(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Counts, Error> {
        let params = self.scene.params_at(self.step);
        if let (Some(id), Some(_)) = (self.cloth.obstacle, self.scene.walls) {
            let moved = self.scene.obstacle_mesh(self.step);
            self.cloth
                .detector
                .write_obstacle_positions(queue, id, &moved.positions)?;
            if let Some(g) = &mut self.cloth.guard {
                // Where the walls end the step: the guard cannot hold kinematic walls back,
                // so it checks the cloth's motion against their end pose (see guard.wgsl).
                g.place_obstacle(queue, &moved)?;
            }
        }
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cloth.step"),
        });
        let frame = self
            .cloth
            .record_step(queue, &mut encoder, &params, self.profiler.as_mut());
        if let Some(p) = &self.profiler {
            p.resolve(&mut encoder);
        }
        queue.submit([encoder.finish()]);
        let det = &mut self.cloth.detector;
        det.map_counts(frame);
        if let Some(g) = &mut self.cloth.guard {
            // Both detectors' counters in the same wait.
            let d = &mut g.detector;
            d.map_counts(d.last_frame());
        }
        let c = det.wait_counts(device, frame).await?;
        if let Some(p) = &mut self.profiler {
            for (label, d) in p.read(device).await? {
                *self.stage_ms.entry(label).or_default() += d.as_secs_f64() * 1e3;
            }
            self.profiled_steps += 1;
        }
        if c.overflowed() {
            det.grow(device, queue, &c)?;
        } else {
            det.check(&c)?;
            det.observe_visits(c.visits());
        }
        if let Some(g) = &mut self.cloth.guard {
            // The guard's lists: an overflowed step was undone on the GPU (see guard.wgsl);
            // they grow for the next one.
            let det = &mut g.detector;
            let gc = det.counts(device).await?;
            if gc.overflowed() {
                det.grow(device, queue, &gc)?;
            } else {
                det.check(&gc)?;
                det.observe_visits(gc.visits());
            }
            // Stopped short of an impact, or undone (lists past capacity, a traversal cut short).
            let stopped = gc.vertex_face_ccd > 0
                || gc.edge_edge_ccd > 0
                || gc.cloth_object_ccd() > 0
                || !gc.contacts_exact()
                || gc.overflowed();
            self.guard_stops += u32::from(stopped);
        }
        self.step += 1;
        self.last_counts = c;
        Ok(c)
    }

    /// `steps_per_frame` steps, then the penetration count on the positions read back.
    ///
    /// # Errors
    /// As [`Run::step`].
    pub async fn frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<FrameStats, Error> {
        let mut overflowed = false;
        let t = Instant::now();
        let n = self.scene.steps_per_frame;
        for _ in 0..n {
            overflowed |= self.step(device, queue).await?.overflowed();
        }
        let step_ms = t.elapsed().as_secs_f64() * 1e3 / f64::from(n);
        let c = self.last_counts;
        let (penetrations, obstacle_penetrations) = self.penetrations(device, queue).await?;
        self.frame += 1;
        Ok(FrameStats {
            frame: self.frame,
            step: self.step,
            vertex_face: c.vertex_face,
            edge_edge: c.edge_edge,
            object_vf: c.cloth_object_vf,
            object_fv: c.cloth_object_fv,
            object_ee: c.cloth_object_ee,
            penetrations,
            obstacle_penetrations,
            step_ms,
            overflowed,
            rebuilds: self.cloth.detector.rebuilds_requested(),
        })
    }

    /// The self contacts of the last step as its response read them (the detector's ordered
    /// lists, up to their capacities).
    ///
    /// # Errors
    /// Mapping errors.
    pub async fn contacts(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RawContacts, Error> {
        let out = self.cloth.detector.outputs();
        let c = self.last_counts;
        let vf = c.vertex_face.min(out.capacities.vertex_face) as u64;
        let ee = c.edge_edge.min(out.capacities.edge_edge) as u64;
        let vf = selvedge::gpu::copy_and_read(device, queue, out.vertex_face, 24 * vf).await?;
        let ee = selvedge::gpu::copy_and_read(device, queue, out.edge_edge, 32 * ee).await?;
        Ok(RawContacts::from_gpu_bytes([&[], &vf, &ee, &[], &[]]))
    }

    /// Cloth positions (xyz) now.
    ///
    /// # Errors
    /// Mapping errors.
    pub async fn positions(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<[f32; 3]>, Error> {
        let p = self.cloth.read_positions(device, queue).await?;
        Ok(p.iter().map(|p| [p[0], p[1], p[2]]).collect())
    }

    /// The CPU path's contacts at `positions` (self, and cloth-object against the scene's
    /// obstacle mesh at the current step), to check the GPU's against.
    ///
    /// # Errors
    /// A bad mesh (never for the generated scenes).
    pub fn cpu_contacts(&self, positions: &[[f32; 3]]) -> Result<selvedge::Contacts, Error> {
        let topo = Topology::new(positions.len(), &self.scene.mesh.triangles)?;
        let mut cpu = CpuPipeline::new(&topo, positions, true);
        let mut contacts = cpu.frame(&topo, positions, self.scene.h)?.into_contacts();
        if self.cloth.obstacle.is_some() {
            let obstacle = self.scene.obstacle_mesh(self.step);
            let otopo = Topology::new(obstacle.positions.len(), &obstacle.triangles)?;
            let o = CpuObstacle::new(otopo, &obstacle.positions, true);
            contacts.cloth_object = cpu.cloth_object(
                &topo,
                positions,
                &[(&o, &obstacle.positions[..])],
                self.scene.h,
            )?;
        }
        Ok(contacts)
    }

    /// (self, cloth-obstacle) penetrating triangle pairs now.
    ///
    /// # Errors
    /// Mapping errors.
    pub async fn penetrations(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<(usize, usize), Error> {
        let p = self.positions(device, queue).await?;
        let obstacle = self.scene.obstacle_mesh(self.step);
        Ok(crate::penetration::count(
            &p,
            &self.scene.mesh.triangles,
            &obstacle,
        ))
    }
}
