//! Overflow (typed error or regrow) and the rebuild policy.

use super::Counts;
use super::{bind, Detector};
use crate::error::{Error, Result};
use crate::sizes::{records_in, BufferSizes, Capacities, ObjectSizes, RECORD_BYTES};
use crate::types::{FLAG_LOOP_CUT, FLAG_NONFINITE};

impl Detector {
    /// The error a frame's counts amount to, if any: non-finite positions, a counter wrap,
    /// or the first list that overflowed (pairs first: after a pair overflow the contact
    /// counts are only lower bounds, [`Counts::contacts_exact`]).
    ///
    /// # Errors
    /// [`Error::NonFiniteOnGpu`], [`Error::LoopCut`], [`Error::CountOverflow`],
    /// [`Error::Overflow`].
    pub fn check(&self, c: &Counts) -> Result<()> {
        if c.flags & FLAG_NONFINITE != 0 {
            return Err(Error::NonFiniteOnGpu);
        }
        if c.flags & FLAG_LOOP_CUT != 0 {
            return Err(Error::LoopCut);
        }
        if c.wrapped() {
            return Err(Error::CountOverflow);
        }
        let caps = &c.capacities;
        for (what, needed, capacity) in [
            ("triangle pairs", c.pairs, caps.pairs),
            ("vertex-face contacts", c.vertex_face, caps.vertex_face),
            ("edge-edge contacts", c.edge_edge, caps.edge_edge),
            ("vertex-face impacts (CCD)", c.vertex_face_ccd, caps.ccd),
            ("edge-edge impacts (CCD)", c.edge_edge_ccd, caps.ccd),
            (
                "cloth-object triangle pairs",
                c.cloth_object_pairs,
                caps.cloth_object_pairs,
            ),
            (
                "cloth-object vertex-face contacts",
                c.cloth_object_vf,
                caps.cloth_object_vf,
            ),
            (
                "cloth-object face-vertex contacts",
                c.cloth_object_fv,
                caps.cloth_object_fv,
            ),
            (
                "cloth-object edge-edge contacts",
                c.cloth_object_ee,
                caps.cloth_object_ee,
            ),
            (
                "cloth-object impacts (CCD)",
                c.cloth_object_ccd(),
                caps.cloth_object_ccd,
            ),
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

    /// Grows the outputs to hold `c` (with a quarter of headroom) and rebuilds this detector's
    /// bind groups over them. Returns whether anything grew; when it did, [`Detector::generation`]
    /// is bumped: bind groups an engine made over [`Detector::outputs`] point at dropped
    /// buffers and must be made again. After a pair overflow the contact counts are lower
    /// bounds, so the next frame may still overflow them (grow again).
    ///
    /// # Errors
    /// [`Error::DeviceLimit`] when the grown outputs would pass the device's limits.
    pub fn grow(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, c: &Counts) -> Result<bool> {
        // The headroom only as far as a binding allows: what a frame needs may fit though a
        // quarter more would not (past the limit, `check_limits` reports what it needs).
        let max_binding = device.limits().max_storage_buffer_binding_size;
        let grow = |need: u32, cap: u32, bytes: u64| {
            if need > cap {
                let room = records_in(max_binding, bytes);
                need.saturating_add(need / 4).min(room).max(need).max(cap)
            } else {
                cap
            }
        };
        let (old, r) = (self.capacities, RECORD_BYTES);
        let ccd_need = c.vertex_face_ccd.max(c.edge_edge_ccd);
        let caps = Capacities {
            pairs: grow(c.pairs, old.pairs, r.pair),
            vertex_face: grow(c.vertex_face, old.vertex_face, r.vertex_face),
            edge_edge: grow(c.edge_edge, old.edge_edge, r.edge_edge),
            ccd: grow(ccd_need, old.ccd, r.edge_edge),
            cloth_object_pairs: grow(c.cloth_object_pairs, old.cloth_object_pairs, r.object_pair),
            cloth_object_vf: grow(c.cloth_object_vf, old.cloth_object_vf, r.object_contact),
            cloth_object_fv: grow(c.cloth_object_fv, old.cloth_object_fv, r.object_contact),
            cloth_object_ee: grow(c.cloth_object_ee, old.cloth_object_ee, r.object_contact),
            cloth_object_ccd: grow(c.cloth_object_ccd(), old.cloth_object_ccd, r.object_contact),
        };
        if caps == self.capacities {
            return Ok(false);
        }
        let object_grew = (
            caps.cloth_object_pairs,
            caps.cloth_object_vf,
            caps.cloth_object_fv,
            caps.cloth_object_ee,
            caps.cloth_object_ccd,
        ) != (
            old.cloth_object_pairs,
            old.cloth_object_vf,
            old.cloth_object_fv,
            old.cloth_object_ee,
            old.cloth_object_ccd,
        );
        if object_grew && !self.obstacles.is_empty() {
            let n = self.obstacles.len() as u32;
            check_limits(device, ObjectSizes::new(&caps, n).largest())?;
        }
        let sizes = BufferSizes::new(
            self.topology.num_vertices,
            self.topology.edges.len() as u32,
            &self.plan.shape,
            &caps,
            &self.plan,
            self.config.read_pairs,
        );
        check_limits(device, sizes.largest())?;
        self.buffers.regrow_outputs(device, sizes);
        self.capacities = caps;
        self.params.cap_pairs = caps.pairs;
        self.params.cap_vf = caps.vertex_face;
        self.params.cap_ee = caps.edge_edge;
        self.params.cap_ccd = caps.ccd;
        queue.write_buffer(&self.buffers.params, 0, bytemuck::bytes_of(&self.params));
        self.kernels = bind::bind_all(device, &self.pipelines, &self.buffers);
        if self.config.ccd {
            self.ccd_kernels = Some(bind::bind_ccd(device, &self.pipelines, &self.buffers));
        }
        self.generation += 1;
        if object_grew && !self.obstacles.is_empty() {
            self.regrow_object(queue);
        }
        Ok(true)
    }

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

    /// Marks the tree stale: [`Detector::detect`] rebuilds it first (callers who record frames
    /// themselves record a build).
    pub fn request_rebuild(&mut self) {
        self.built = false;
    }

    /// Whether the tree must be (re)built before the next frame.
    pub fn needs_build(&self) -> bool {
        !self.built
    }

    /// How many rebuilds the policy has asked for so far.
    pub fn rebuilds_requested(&self) -> usize {
        self.rebuilds
    }
}

/// Whether the largest binding, `(what, needed)` bytes, fits the device.
pub(super) fn check_limits(
    device: &wgpu::Device,
    (what, needed): (&'static str, u64),
) -> Result<()> {
    let limits = device.limits();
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
