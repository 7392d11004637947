//! Counters and records from the GPU to the host, and [`Detector::detect`], the one-call frame:
//! one submission and one wait in the steady state, reading only what the caller asked for.

use super::chunks::Split;
use super::phases::{DetectPhases, Stopwatch};
use super::view::ContactsView;
use super::Detector;
use crate::config::{OverflowPolicy, PassMode};
use crate::contacts::{Contacts, RawContacts};
use crate::error::{Error, Result};
use crate::gpu::{finish_maps, request_maps, PendingMaps};
use crate::sizes::Capacities;
use crate::types::{FLAG_LOOP_CUT, FLAG_UNORDERED, FLAG_VISITS_WRAPPED, FLAG_WRAPPED};

/// Counter values after a frame, with the capacities it ran with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    pub pairs: u32,
    pub vertex_face: u32,
    pub edge_edge: u32,
    /// CCD impacts (0 without CCD).
    pub vertex_face_ccd: u32,
    pub edge_edge_ccd: u32,
    pub flags: u32,
    /// Nodes the traversal tested (its cost; grows as a refitted tree goes stale).
    pub visits: u32,
    /// Cloth–object candidates (all obstacles) and contacts.
    pub cloth_object_pairs: u32,
    pub cloth_object_vf: u32,
    pub cloth_object_fv: u32,
    pub cloth_object_ee: u32,
    /// Continuous cloth–object impacts (0 without CCD or obstacles).
    pub cloth_object_vf_ccd: u32,
    pub cloth_object_fv_ccd: u32,
    pub cloth_object_ee_ccd: u32,
    pub capacities: Capacities,
}

impl Counts {
    /// Whether any list needed more room than it had (see [`Detector::grow`]).
    pub fn overflowed(&self) -> bool {
        let c = &self.capacities;
        self.pairs > c.pairs
            || self.vertex_face > c.vertex_face
            || self.edge_edge > c.edge_edge
            || self.vertex_face_ccd > c.ccd
            || self.edge_edge_ccd > c.ccd
            || self.cloth_object_pairs > c.cloth_object_pairs
            || self.cloth_object_vf > c.cloth_object_vf
            || self.cloth_object_fv > c.cloth_object_fv
            || self.cloth_object_ee > c.cloth_object_ee
            || self.cloth_object_ccd() > c.cloth_object_ccd
    }

    /// The longest continuous cloth–object list (they share one capacity).
    pub fn cloth_object_ccd(&self) -> u32 {
        self.cloth_object_vf_ccd
            .max(self.cloth_object_fv_ccd)
            .max(self.cloth_object_ee_ccd)
    }

    /// Records of each list, in readback order: pairs, vertex-face, edge-edge, the two CCD
    /// lists, the cloth–object vertex-face, face-vertex and edge-edge lists, then their three
    /// CCD lists.
    pub fn lists(&self) -> [u32; LISTS] {
        [
            self.pairs,
            self.vertex_face,
            self.edge_edge,
            self.vertex_face_ccd,
            self.edge_edge_ccd,
            self.cloth_object_vf,
            self.cloth_object_fv,
            self.cloth_object_ee,
            self.cloth_object_vf_ccd,
            self.cloth_object_fv_ccd,
            self.cloth_object_ee_ccd,
        ]
    }

    /// Whether `vertex_face` and `edge_edge` are exact. After a pair overflow the narrow phase
    /// saw only the pairs that fit, and after a traversal cut short (`FLAG_LOOP_CUT`) only the
    /// pairs found, so they are lower bounds; after a counter wrap nothing is.
    pub fn contacts_exact(&self) -> bool {
        self.pairs <= self.capacities.pairs
            && self.cloth_object_pairs <= self.capacities.cloth_object_pairs
            && self.flags & FLAG_LOOP_CUT == 0
            && !self.wrapped()
    }

    /// A record counter passed 2^32 - 1: the counts are meaningless (and reported as an error).
    pub fn wrapped(&self) -> bool {
        self.flags & FLAG_WRAPPED != 0
    }

    /// The traversal's cost, saturated at `u32::MAX` when its counter wrapped.
    pub fn visits(&self) -> u32 {
        if self.flags & FLAG_VISITS_WRAPPED != 0 {
            u32::MAX
        } else {
            self.visits
        }
    }
}

pub(super) fn bytes_of(view: &Option<wgpu::BufferView>) -> &[u8] {
    view.as_deref().unwrap_or(&[])
}

/// Lists read back: pairs, vertex-face, edge-edge, the two CCD lists, the cloth–object
/// vertex-face, face-vertex and edge-edge lists, then their CCD lists.
pub(super) const LISTS: usize = 11;
/// Records to copy per list.
pub(super) type Lens = [u64; LISTS];
pub(super) const RECORD_BYTES: Lens = [8, 24, 32, 24, 32, 32, 32, 32, 32, 32, 32];

impl Detector {
    /// Counters of the last recorded frame (waits for them; cached once read).
    ///
    /// # Errors
    /// Mapping errors (device lost); no frame recorded yet.
    pub async fn counts(&mut self, device: &wgpu::Device) -> Result<Counts> {
        let frame = self.last_frame();
        if let Some((f, c)) = self.last_counts {
            if f == frame {
                return Ok(c);
            }
        }
        let c = self.wait_counts(device, frame).await?;
        self.last_counts = Some((frame, c));
        Ok(c)
    }

    /// The records of the last frame as read without `detect`'s conversion (in canonical order
    /// once `canonical_order` has run; for A/B checks and throughput measurements).
    ///
    /// # Errors
    /// [`Error::Overflow`] (the exact count needed), [`Error::NonFiniteOnGpu`], mapping errors.
    pub async fn read_raw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<RawContacts> {
        let c = self.counts(device).await?;
        self.check(&c)?;
        let mut lens = c.lists().map(u64::from);
        // The cloth–object lists have no unordered copy to read.
        lens[5..].fill(0);
        let mut encoder = device.create_command_encoder(&Default::default());
        let b = &self.buffers;
        let mut raw = self.sorted_outputs();
        raw[..5].clone_from_slice(
            &[
                &b.pairs,
                &b.vertex_face,
                &b.edge_edge,
                &b.vertex_face_ccd,
                &b.edge_edge_ccd,
            ]
            .map(Clone::clone),
        );
        self.copy_records(device, &mut encoder, &raw, 0, [0; LISTS], lens);
        queue.submit([encoder.finish()]);
        let pending = self.request_staging(0, lens);
        finish_maps(device, None, pending).await?;
        let views = self.staged_bytes(0, lens)?;
        let bytes = views.each_ref().map(bytes_of);
        let raw = RawContacts::from_gpu_bytes([bytes[0], bytes[1], bytes[2], bytes[3], bytes[4]]);
        drop(views);
        self.unmap_staging();
        Ok(raw)
    }

    /// Everything in one call: builds if needed, runs a frame, and reads back the contacts
    /// (and the triangle pairs with [`Config::read_pairs`](crate::Config::read_pairs)) in
    /// canonical order, as the GPU ordered them (the CCD impacts too). On overflow grows and
    /// reruns (or errors, per [`OverflowPolicy`]).
    ///
    /// # Performance
    /// One submission and one wait: the records are copied in the frame's own submission,
    /// sized from the previous frame's counts with a quarter of headroom; only when that
    /// guess was short does a second trip fetch the rest. Past
    /// [`Config::chunked_readback`](crate::Config::chunked_readback) bytes the copy is split
    /// over [`READBACK_CHUNKS`](crate::READBACK_CHUNKS) submissions (one wait each). Each record
    /// is copied once on the host, straight from the mapped buffer.
    ///
    /// # Errors
    /// As [`Detector::read_raw`], plus [`Error::CountOverflow`] past 2^32 - 1 records.
    pub async fn detect(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Contacts> {
        let mut contacts = Contacts::default();
        self.detect_into(device, queue, &mut contacts).await?;
        Ok(contacts)
    }

    /// [`Detector::detect`] into `contacts`, every list replaced and its allocation kept: the
    /// per-frame call. A list refilled in place touches no fresh memory, where `detect`'s new
    /// lists page-fault on every page they fill (most of the host's share of a frame with
    /// millions of contacts). Past [`Config::chunked_readback`](crate::Config::chunked_readback)
    /// bytes the records come back in chunks, each converted while the GPU copies the next.
    /// On error `contacts` is left as it was, except when reading the mapped records fails (a
    /// lost device): then its lists are emptied, never left half filled.
    ///
    /// # Errors
    /// As [`Detector::detect`].
    pub async fn detect_into(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        contacts: &mut Contacts,
    ) -> Result<()> {
        let mut clock = Stopwatch::start();
        let (c, need, mut rest) = self.detect_mapped(device, queue, &mut clock, true).await?;
        self.observe_visits(c.visits());
        let filled = self
            .fill_chunks(device, &mut clock, &need, &mut rest, contacts)
            .await;
        self.unmap_staging();
        if let Err(e) = filled {
            contacts.clear_for([0; LISTS]);
            return Err(e);
        }
        // Sorted here if the adapter cut the GPU ordering short (see canonical_order and
        // cloth_object_order).
        if c.flags & FLAG_UNORDERED != 0 {
            contacts.sort();
            self.host_sorts += 1;
        }
        self.last_phases.convert += clock.lap();
        Ok(())
    }

    /// Converts every chunk of `rest` into `contacts` in order, waiting for each in turn (the
    /// first is mapped already).
    async fn fill_chunks(
        &mut self,
        device: &wgpu::Device,
        clock: &mut Stopwatch,
        need: &Lens,
        rest: &mut Readback,
        contacts: &mut Contacts,
    ) -> Result<()> {
        // Room for every chunk at once: a fresh list grown chunk by chunk would reallocate and
        // copy itself several times.
        contacts.clear_for(need.map(|n| n as usize));
        for k in 0..rest.split.chunks {
            if k > 0 {
                if rest.split.past(k, need) {
                    break;
                }
                let pending = std::mem::take(&mut rest.pending[k]);
                finish_maps(device, Some(rest.submissions[k].clone()), pending).await?;
                self.last_phases.wait += clock.lap();
            }
            let lens = rest.split.wanted(k, need);
            let views = self.staged_bytes(k, lens)?;
            contacts.append_all_gpu_bytes(views.each_ref().map(bytes_of));
            drop(views);
            self.unmap_chunk(k);
            self.last_phases.convert += clock.lap();
        }
        Ok(())
    }

    /// [`Detector::detect`] without the copy into host lists: the records as the GPU wrote
    /// them, read in place from the mapped readback buffers until the view is dropped (which
    /// unmaps them; the next call needs it dropped). What an engine that walks the contacts
    /// once per frame pays least for: no conversion, no allocation.
    ///
    /// [`ContactsView::in_canonical_order`] is false when the adapter cut the GPU ordering
    /// short (a segment past 8,192 records, or a loop an adapter ended early): the lists are
    /// then complete but unordered, and [`ContactsView::to_contacts`] sorts them.
    ///
    /// # Errors
    /// As [`Detector::detect`].
    pub async fn detect_view(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<ContactsView<'_>> {
        let mut clock = Stopwatch::start();
        let (c, need, _) = self.detect_mapped(device, queue, &mut clock, false).await?;
        let views = match self.staged_bytes(0, need) {
            Ok(v) => v,
            Err(e) => {
                self.unmap_staging();
                return Err(e);
            }
        };
        self.observe_visits(c.visits());
        self.last_phases.convert += clock.lap();
        ContactsView::new(self, views, c.flags & FLAG_UNORDERED == 0)
    }

    /// One frame with its records copied (in chunks with `split`, else in one) and the first
    /// chunk mapped (one submission per chunk and one wait for the first unless the guess was
    /// short; regrown and rerun on overflow per the policy): the counts, the records wanted,
    /// and the chunks still on their way.
    async fn detect_mapped(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        clock: &mut Stopwatch,
        split: bool,
    ) -> Result<(Counts, Lens, Readback)> {
        self.last_phases = DetectPhases::default();
        loop {
            // wgpu errors of this call (a lost device, say) come back as errors, not panics.
            let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("selvedge.detect"),
            });
            if !self.built {
                self.record_build(&mut encoder, PassMode::Fused, None);
            }
            let frame = self.record_frame(&mut encoder, None);
            let guess = self.guess();
            let split = match split {
                true => Split::new(guess, self.config.chunked_readback),
                false => Split::one(guess),
            };
            let sorted = self.sorted_outputs();
            // The first chunk rides in the frame's submission, each other in its own.
            let mut submissions = Vec::with_capacity(split.chunks);
            let (start, len) = split.chunk(0);
            self.copy_records(device, &mut encoder, &sorted, 0, start, len);
            submissions.push(queue.submit([encoder.finish()]));
            for k in 1..split.chunks {
                let mut encoder = device.create_command_encoder(&Default::default());
                let (start, len) = split.chunk(k);
                self.copy_records(device, &mut encoder, &sorted, k, start, len);
                submissions.push(queue.submit([encoder.finish()]));
            }
            if let Some(e) = scope.pop().await {
                return Err(Error::Wgpu {
                    context: "recording a frame".into(),
                    message: e.to_string(),
                });
            }
            self.map_counts(frame);
            self.last_phases.record += clock.lap();
            let mut pending: Vec<_> = (0..split.chunks)
                .map(|k| self.request_staging(k, split.chunk(k).1))
                .collect();
            let first = Some(submissions[0].clone());
            finish_maps(device, first.clone(), std::mem::take(&mut pending[0])).await?;
            let c = self.wait_counts_until(device, frame, first).await?;
            self.last_phases.wait += clock.lap();
            self.last_counts = Some((frame, c));
            match self.check(&c) {
                Err(Error::Overflow { .. }) if self.config.overflow == OverflowPolicy::Regrow => {
                    self.unmap_staging();
                    self.grow(device, queue, &c)?;
                    continue;
                }
                Err(e) => {
                    self.unmap_staging();
                    return Err(e);
                }
                Ok(()) => {}
            }
            let need = self.wanted(&c);
            if need.iter().zip(&guess).any(|(n, g)| n > g) {
                // The guess was short: a second trip for the whole lists, in one chunk.
                self.unmap_staging();
                let mut encoder = device.create_command_encoder(&Default::default());
                let sorted = self.sorted_outputs();
                self.copy_records(device, &mut encoder, &sorted, 0, [0; LISTS], need);
                let submission = queue.submit([encoder.finish()]);
                self.last_phases.record += clock.lap();
                let pending = self.request_staging(0, need);
                finish_maps(device, Some(submission.clone()), pending).await?;
                self.last_phases.wait += clock.lap();
                self.second_trips += 1;
                self.last_phases.readback_chunks = 1;
                let rest = Readback {
                    split: Split::one(need),
                    submissions: vec![submission],
                    pending: vec![Vec::new()],
                };
                return Ok((c, need, rest));
            }
            self.last_phases.readback_chunks = split.chunks as u32;
            let rest = Readback {
                split,
                submissions,
                pending,
            };
            return Ok((c, need, rest));
        }
    }

    /// How many `detect` calls had to order their results on the host: an owner with more
    /// than 8,192 records (`canonical_order` copies it unordered), or a cloth–object segment
    /// the adapter cut short (lavapipe ends loops after 65,535 iterations in all).
    pub fn host_sorts(&self) -> usize {
        self.host_sorts
    }

    /// Host time of the last [`Detector::detect`] (or `detect_into`) call by phase: recording,
    /// waiting for the GPU and the mapping, converting the records.
    pub fn last_detect_phases(&self) -> DetectPhases {
        self.last_phases
    }

    /// How many `detect` calls needed a second round trip (their first guess was short).
    pub fn second_trips(&self) -> usize {
        self.second_trips
    }

    /// What `detect` reads: the lists in canonical order, the CCD lists as written, then the
    /// cloth–object lists in canonical order.
    fn sorted_outputs(&self) -> [wgpu::Buffer; LISTS] {
        let (b, o) = (&self.buffers, &self.object);
        [
            &b.pairs,
            &b.vertex_face,
            &b.edge_edge,
            &b.vertex_face_ccd,
            &b.edge_edge_ccd,
            &o.vertex_face,
            &o.face_vertex,
            &o.edge_edge,
            &o.vertex_face_ccd,
            &o.face_vertex_ccd,
            &o.edge_edge_ccd,
        ]
        .map(Clone::clone)
    }

    /// Records of each list the caller gets from `c` (pairs only on request).
    fn wanted(&self, c: &Counts) -> Lens {
        let mut lens = c.lists().map(u64::from);
        if !self.config.read_pairs {
            lens[0] = 0;
        }
        lens
    }

    /// This frame's guess: the last frame's counts plus a quarter, within the capacities (a
    /// first frame reads one record per triangle of each list).
    fn guess(&self) -> Lens {
        let caps = self.capacities;
        // Without obstacles the cloth–object lists read nothing.
        let object = |cap: u32| if self.obstacles.is_empty() { 0 } else { cap };
        let caps = [
            caps.pairs,
            caps.vertex_face,
            caps.edge_edge,
            caps.ccd,
            caps.ccd,
            object(caps.cloth_object_vf),
            object(caps.cloth_object_fv),
            object(caps.cloth_object_ee),
            object(caps.cloth_object_ccd),
            object(caps.cloth_object_ccd),
            object(caps.cloth_object_ccd),
        ]
        .map(u64::from);
        let last = match self.last_counts {
            Some((_, c)) => self.wanted(&c),
            None => {
                let k = u64::from(self.plan.shape.triangles);
                let pairs = if self.config.read_pairs { k } else { 0 };
                let mut first = [k; LISTS];
                first[0] = pairs;
                first
            }
        };
        std::array::from_fn(|i| {
            let want = if i == 0 && !self.config.read_pairs {
                0
            } else {
                last[i] + last[i] / 4 + 64
            };
            want.min(caps[i])
        })
    }

    /// Copies `len` records of each source from record `start` into chunk `chunk`'s grow-only
    /// staging buffers.
    fn copy_records(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        sources: &[wgpu::Buffer; LISTS],
        chunk: usize,
        start: Lens,
        len: Lens,
    ) {
        if self.staging.len() <= chunk {
            self.staging.resize_with(chunk + 1, Default::default);
            self.mapped.resize(chunk + 1, [false; LISTS]);
        }
        for i in 0..LISTS {
            let bytes = len[i] * RECORD_BYTES[i];
            if bytes == 0 {
                continue;
            }
            let staging = &mut self.staging[chunk][i];
            if staging.as_ref().is_none_or(|s| s.size() < bytes) {
                // Never past the source, which the device limits already bound.
                let size = bytes.next_power_of_two().min(sources[i].size());
                *staging = Some(crate::gpu::staging(device, "selvedge.readback", size));
            }
            let staging = staging.as_ref().expect("staging");
            let offset = start[i] * RECORD_BYTES[i];
            encoder.copy_buffer_to_buffer(&sources[i], offset, staging, 0, bytes);
        }
    }

    /// Requests the mapping of the first `lens` records of each list of chunk `chunk`.
    fn request_staging(&mut self, chunk: usize, lens: Lens) -> PendingMaps {
        let staging = &self.staging[chunk];
        let parts: Vec<_> = (0..LISTS)
            .filter(|&i| lens[i] > 0)
            .map(|i| {
                (
                    staging[i].as_ref().expect("staging"),
                    lens[i] * RECORD_BYTES[i],
                )
            })
            .collect();
        // Marked before the wait: a failed or pending mapping is still unmapped afterwards.
        self.mapped[chunk] = lens.map(|n| n > 0);
        request_maps(&parts)
    }

    /// The mapped bytes of the first `lens` records of each list of chunk `chunk`.
    fn staged_bytes(&self, chunk: usize, lens: Lens) -> Result<[Option<wgpu::BufferView>; LISTS]> {
        let view = |i: usize| -> Result<Option<wgpu::BufferView>> {
            let bytes = lens[i] * RECORD_BYTES[i];
            let Some(s) = self.staging[chunk][i].as_ref().filter(|_| bytes > 0) else {
                return Ok(None);
            };
            let v = s
                .slice(..bytes)
                .get_mapped_range()
                .map_err(|e| Error::Poll(e.to_string()))?;
            Ok(Some(v))
        };
        let mut views: [Option<wgpu::BufferView>; LISTS] = Default::default();
        for (i, v) in views.iter_mut().enumerate() {
            *v = view(i)?;
        }
        Ok(views)
    }

    /// Unmaps chunk `chunk`'s staging (a mapping still pending is cancelled).
    fn unmap_chunk(&mut self, chunk: usize) {
        let Some(mapped) = self.mapped.get_mut(chunk) else {
            return;
        };
        for (s, mapped) in self.staging[chunk].iter().zip(mapped) {
            if std::mem::take(mapped) {
                if let Some(s) = s {
                    s.unmap();
                }
            }
        }
    }

    pub(super) fn unmap_staging(&mut self) {
        for k in 0..self.mapped.len() {
            self.unmap_chunk(k);
        }
    }
}

/// The chunks of a readback ([`Split`]) with their submissions, the first mapped already and
/// the others' mappings pending.
struct Readback {
    split: Split,
    submissions: Vec<wgpu::SubmissionIndex>,
    pending: Vec<PendingMaps>,
}
