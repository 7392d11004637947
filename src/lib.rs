//! selvedge: cloth self-collision and cloth–object proximity on any GPU, through wgpu compute
//! shaders. A port of Kim 2024 (complete-tree BVH in heap layout, level-by-level build and refit,
//! per-leaf DFS traversal, min-index R-triangle ownership) to WGSL, with a CPU mirror of every
//! stage and an f64 brute-force oracle.
//!
//! # Examples
//! ```no_run
//! use std::sync::Arc;
//! use selvedge::{gpu, Config, Detector, Mesh, Pipelines};
//! # pollster::block_on(async {
//! let adapter = gpu::select_adapter(None).await?;
//! let (device, queue) = gpu::request_device(&adapter, gpu::LimitsChoice::Default).await?;
//! let pipelines = Arc::new(Pipelines::new(&device).await?);
//! let mesh = selvedge::scene::folded_cloth(2_000, 7);
//! let mut detector = Detector::new(&device, &queue, pipelines, &mesh, Config::new(0.01))?;
//! let contacts = detector.detect(&device, &queue).await?;
//! println!("{} vertex-face contacts", contacts.vertex_face.len());
//! # Ok::<(), selvedge::Error>(())
//! # });
//! ```

pub mod bench;
pub mod buffers;
pub mod contacts;
pub mod cpu;
pub mod error;
pub mod gpu;
pub mod mesh;
pub mod mesh_io;
pub mod pipeline;
pub mod profile;
pub mod scene;
pub mod shaders;
pub mod sizes;
pub mod soak;
pub mod stages;
pub mod timing;
pub mod topology;
pub mod types;
pub mod validate;

pub use contacts::{Contacts, EdgeEdge, RawContacts, TrianglePair, VertexFace};
pub use error::{Error, Result};
pub use mesh::Mesh;
pub use pipeline::{Config, Counts, Detector, OverflowPolicy, PassMode, Pipelines, VertexBuffer};
pub use sizes::{Capacities, Schedule};
pub use topology::Topology;
