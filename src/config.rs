//! What a detector is asked to do: thickness, capacities, overflow and rebuild policies.

use crate::sizes::{Capacities, Schedule};

/// What to do when a frame finds more records than the output buffers hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OverflowPolicy {
    /// Return [`Error::Overflow`](crate::Error::Overflow) with the exact count needed.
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
    /// Rebuild policy: [`Detector::detect`](crate::Detector::detect) rebuilds the tree once a refitted tree's traversal
    /// tests more than this factor times the nodes it tested right after the last build (a tree
    /// gone stale after large motion stays exact, only slower). None: never rebuild.
    pub rebuild_factor: Option<f32>,
    /// Levels per dispatch (same results; [`Schedule::PER_LEVEL`] can be faster on software
    /// adapters, where a workgroup barrier costs more than a dispatch).
    pub schedule: Schedule,
    /// Also order the triangle pairs on the GPU and read them back in [`Detector::detect`](crate::Detector::detect)
    /// (`Contacts::triangle_pairs`); off by default, since most callers want contacts only.
    pub read_pairs: bool,
    /// Continuous collision detection over a step: boxes swept from the start positions to
    /// the end positions ([`Detector::write_end_positions`](crate::Detector::write_end_positions)
    /// or [`Detector::with_vertex_buffers`](crate::Detector::with_vertex_buffers)) and the `ccd`
    /// stage's earliest impacts within h (`Contacts::vertex_face_ccd`/`edge_edge_ccd`).
    pub ccd: bool,
    /// Order the records on the GPU (`canonical_order`, and `cloth_object_order` with
    /// obstacles; on by default). Off, the frame skips the ordering, most of a dense frame
    /// (Newton's two sheets on the H100: 3.73 of 6.31 ms), and flags itself `FLAG_UNORDERED`:
    /// the records stay in the narrow phase's order, each still once;
    /// [`ContactsView::in_canonical_order`](crate::ContactsView::in_canonical_order) is false
    /// and [`Detector::detect`](crate::Detector::detect) sorts on the host. For engines that
    /// read the contacts on the GPU and need no fixed order.
    pub order_on_gpu: bool,
    /// In [`Detector::detect_into`](crate::Detector::detect_into), records past this many
    /// bytes (as many as the frame reads: the last frame's and a quarter) come back in [`READBACK_CHUNKS`](crate::READBACK_CHUNKS) chunks, each copied in
    /// a submission of its own, and the host converts one while the GPU copies the next.
    /// None: one submission. The default, 256 MiB, is where the split paid on the H200
    /// (README, "What detect returns and costs"): below it the host's conversion, slowed by
    /// the copies still arriving, lost what the overlap saved.
    pub chunked_readback: Option<u64>,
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
            read_pairs: false,
            ccd: false,
            order_on_gpu: true,
            chunked_readback: Some(256 << 20),
        }
    }
}
