//! The per-mesh sequence every section shares: a contacts-only detector, its contacts,
//! end-to-end `detect` wall time, per-pass GPU time, the CPU path's time, and accuracy.

use std::time::Duration;

use pollster::block_on;

use crate::error::Result;
use crate::rows::{Accuracy, FrameFigures};
use crate::timing::{self, CpuRuns, CpuSampling, DetectTimes, GpuTimes, Sampling};
use crate::Ctx;
use selvedge::cpu::brute_force;
use selvedge::{validate, Config, Contacts, Detector, Mesh, PassMode, RawContacts, Topology};

/// What [`Ctx::measure`] compares the GPU's contacts with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// The f64 brute force up to `Options::max_oracle` triangles, the CPU path above.
    Auto,
    /// The CPU path, differences measured in f64.
    CpuPath,
}

/// One mesh, measured.
pub struct Measured {
    /// The contacts-only detector (`Config::new(h)`), built, for further timings.
    pub det: Detector,
    /// `detect`'s contacts, with the traversal's triangle pairs read alongside (sorted).
    pub found: Contacts,
    pub gpu: GpuTimes,
    pub detect: DetectTimes,
    pub cpu: CpuRuns,
    pub accuracy: Accuracy,
}

/// [`Ctx::measure_gpu`]'s part of a [`Measured`].
pub struct GpuMeasured {
    pub det: Detector,
    pub found: Contacts,
    pub gpu: GpuTimes,
    pub detect: DetectTimes,
}

impl Measured {
    pub fn frame(&self) -> FrameFigures {
        FrameFigures::new(&self.gpu, &self.detect, &self.cpu)
    }
    pub fn contacts(&self) -> usize {
        total_contacts(&self.found)
    }
}

pub fn total_contacts(c: &Contacts) -> usize {
    c.vertex_face.len() + c.edge_edge.len()
}

/// `detect`'s contacts `c` with the last frame's triangle pairs (a contacts-only detector
/// reads none), sorted, so that they compare with the CPU path's in full. Call right after
/// the `detect` that returned `c`.
///
/// # Errors
/// As [`Detector::read_raw`].
pub async fn with_pairs(
    det: &mut Detector,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mut c: Contacts,
) -> selvedge::Result<Contacts> {
    let raw = det.read_raw(device, queue).await?;
    c.triangle_pairs = RawContacts {
        pairs: raw.pairs,
        ..Default::default()
    }
    .into_contacts()
    .triangle_pairs;
    Ok(c)
}

/// Same vertex-face and edge-edge sets (pairs aside: a contacts-only detector reads none).
pub fn same_contacts(a: &Contacts, b: &Contacts) -> bool {
    a.vf_keys() == b.vf_keys() && a.ee_keys() == b.ee_keys()
}

const CPU_PATH: &str = "cpu path (differences measured in f64)";

/// Frames the CPU path is timed for stop after this long (after at least one).
const CPU_FRAMES_MAX: Duration = Duration::from_secs(10);

impl Ctx {
    pub fn detector_with(&self, mesh: &Mesh, config: Config) -> Result<Detector> {
        Detector::new(
            &self.device,
            &self.queue,
            self.pipelines.clone(),
            mesh,
            config,
        )
        .map_err(Into::into)
    }

    /// The sampling for a mesh: fewer runs above 1M triangles (each is milliseconds of GPU
    /// work already, and the CPU path's frames seconds).
    pub fn sampling_for(&self, triangles: usize) -> Sampling {
        if triangles > 1_000_000 {
            self.sampling.with_runs(self.opts.runs.min(7))
        } else {
            self.sampling
        }
    }

    /// Times builds and frames of `det` (see [`timing::time_gpu`]).
    pub fn time(&self, det: &mut Detector, mode: PassMode) -> Result<GpuTimes> {
        let s = self.sampling_for(det.plan().shape.triangles as usize);
        block_on(timing::time_gpu(det, &self.device, &self.queue, mode, s)).map_err(Into::into)
    }

    /// The CPU path over as many frames as the GPU's runs (stopping after ~10 s of them).
    pub fn time_cpu(&self, mesh: &Mesh, h: f32) -> CpuRuns {
        let k = mesh.num_triangles();
        let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).expect("valid scene");
        let s = CpuSampling {
            builds: if k > 1_000_000 || self.opts.quick {
                1
            } else {
                3
            },
            frames: self.sampling_for(k).runs,
            max: CPU_FRAMES_MAX,
        };
        timing::time_cpu(&topo, &mesh.positions, h, s)
    }

    /// The whole sequence on one mesh at thickness `h`.
    ///
    /// # Errors
    /// Detector errors (a mesh over the device's limits, say) and GPU errors.
    pub fn measure(&self, mesh: &Mesh, h: f32, reference: Reference) -> Result<Measured> {
        let g = self.measure_gpu(mesh, h)?;
        Ok(self.finish(mesh, h, g, reference))
    }

    /// `measure`'s GPU half: `detect` end to end, then the GPU frame. Before the CPU path and
    /// the accuracy check: seconds of host work idle the GPU, its clock drops, and timings
    /// right after them can settle at the low clock (`benches/results/nvidia-h200/report.md`'s
    /// clock log): more GPU timings of the mesh go between the two halves.
    ///
    /// # Errors
    /// As [`Ctx::measure`].
    pub fn measure_gpu(&self, mesh: &Mesh, h: f32) -> Result<GpuMeasured> {
        let (device, queue) = (&self.device, &self.queue);
        let mut det = self.detector_with(mesh, Config::new(h))?;
        let s = self.sampling_for(mesh.num_triangles());
        let mut detect = block_on(timing::time_detect(&mut det, device, queue, s))?;
        // The traversal's pairs of the last `detect` (for pair counts and the peer check).
        let found = block_on(with_pairs(
            &mut det,
            device,
            queue,
            std::mem::take(&mut detect.contacts),
        ))?;
        let gpu = self.time(&mut det, PassMode::Fused)?;
        Ok(GpuMeasured {
            det,
            found,
            gpu,
            detect,
        })
    }

    /// `measure`'s host half: the CPU path and the accuracy of `g`'s contacts.
    pub fn finish(&self, mesh: &Mesh, h: f32, g: GpuMeasured, reference: Reference) -> Measured {
        let cpu = self.time_cpu(mesh, h);
        let accuracy = self.accuracy(mesh, h, &g.found, &cpu.contacts, reference);
        Measured {
            det: g.det,
            found: g.found,
            gpu: g.gpu,
            detect: g.detect,
            cpu,
            accuracy,
        }
    }

    /// `found` against the f64 brute force (small meshes, [`Reference::Auto`]) or against the
    /// CPU path's `cpu`, every difference measured in f64.
    pub fn accuracy(
        &self,
        mesh: &Mesh,
        h: f32,
        found: &Contacts,
        cpu: &Contacts,
        reference: Reference,
    ) -> Accuracy {
        let band = validate::band(&[mesh], h);
        if reference == Reference::Auto && mesh.num_triangles() <= self.opts.max_oracle {
            let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).expect("valid scene");
            let oracle = brute_force::contacts(mesh, &topo, h as f64, band);
            let c = validate::compare_with_oracle(found, &oracle, band);
            Accuracy {
                against: "brute force (f64)".into(),
                missing: c.missing.len(),
                extra: c.extra.len(),
                borderline: c.borderline,
                band,
            }
        } else if found.same_sets(cpu) {
            // Identical sets: nothing to measure (saves hashing tens of millions of keys).
            Accuracy {
                against: CPU_PATH.into(),
                band,
                ..Default::default()
            }
        } else {
            // Too big for the oracle: the CPU path is the reference, and every difference is
            // measured in f64 to tell a real miss from a band case.
            let c = validate::compare_with_reference(found, cpu, mesh, h as f64, band);
            Accuracy {
                against: CPU_PATH.into(),
                missing: c.missing.len(),
                extra: c.extra.len(),
                borderline: c.borderline,
                band,
            }
        }
    }
}
