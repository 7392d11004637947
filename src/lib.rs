//! selvedge: cloth self-collision and cloth–object proximity on any GPU, through wgpu compute
//! shaders. A port of Kim 2024 (complete-tree BVH in heap layout, level-by-level build and refit,
//! per-leaf DFS traversal, min-index R-triangle ownership) to WGSL, with a CPU mirror of every
//! stage and an f64 brute-force oracle (feature `cpu`).
//!
//! The engine brings its device, queue and (optionally) vertex buffer; selvedge records its
//! passes into the engine's encoder or runs a whole frame with [`Detector::detect`] (or reads it
//! in place with [`Detector::detect_view`]). Nothing in the crate blocks, and the one clock it
//! reads (the phases of a `detect` call) reads zero on wasm32, so it runs the same natively and
//! on the web.
//!
//! # Examples
//! ```no_run
//! use std::sync::Arc;
//! use selvedge::{gpu, Config, Detector, Mesh, Pipelines};
//! # pollster::block_on(async {
//! let adapter = gpu::select_adapter(None).await?;
//! let (device, queue) = gpu::request_device(&adapter, gpu::LimitsChoice::Default).await?;
//! let pipelines = Arc::new(Pipelines::new(&device).await?);
//! // Two triangles 1 mm apart.
//! let mesh = Mesh::new(
//!     vec![[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 0.001], [1., 0., 0.001], [0., 1., 0.001]],
//!     vec![[0, 1, 2], [3, 4, 5]],
//! );
//! let mut detector = Detector::new(&device, &queue, pipelines, &mesh, Config::new(0.01))?;
//! let contacts = detector.detect(&device, &queue).await?;
//! println!("{} vertex-face contacts", contacts.vertex_face.len());
//! # Ok::<(), selvedge::Error>(())
//! # });
//! ```

mod buffers;
mod config;
mod contacts;
#[cfg(feature = "cpu")]
pub mod cpu;
mod detector;
mod error;
pub mod gpu;
mod mesh;
mod pipelines;
mod profile;
mod shaders;
mod sizes;
mod stages;
mod topology;
mod types;
#[cfg(feature = "cpu")]
pub mod validate;

pub use config::{Config, OverflowPolicy, PassMode};
pub use contacts::{
    ClothObjectContacts, Contacts, EdgeEdge, EdgeEdgeCcd, ObstacleEdgeEdge, ObstacleEdgeEdgeCcd,
    ObstacleFaceVertex, ObstacleFaceVertexCcd, ObstacleVertexFace, ObstacleVertexFaceCcd,
    RawContacts, TrianglePair, VertexFace, VertexFaceCcd,
};
pub use detector::{
    ClothObjectBuffers, ContactsView, Counts, DetectPhases, Detector, FrameId, ObstacleBuffers,
    ObstacleId, OutputBuffers, VertexBuffer, READBACK_CHUNKS,
};
pub use error::{Error, Result};
pub use mesh::Mesh;
pub use pipelines::{Pipelines, StageSet};
pub use profile::Profiler;
pub use sizes::{Capacities, Schedule};
pub use topology::{check_positions, check_thickness, Topology};

/// Plumbing for stage tests, validators and power users: buffer layouts, sizes, the Rust twins
/// of the WGSL structs, the stage binding lists and their sources. Not part of the stable API.
pub mod low_level {
    pub use crate::buffers::{Buffers, PositionBuffer};
    pub use crate::detector::ObjectBuffers;
    pub mod shaders {
        pub use crate::shaders::*;
    }
    pub mod sizes {
        pub use crate::sizes::*;
    }
    pub mod stages {
        pub use crate::stages::*;
    }
    pub mod types {
        pub use crate::types::*;
    }
}
