//! A minimal position-based cloth model in WGSL over selvedge's collision detection — the
//! smallest model that makes the scenes real, not a cloth simulator. Per step, in one encoder
//! and one submission: integrate (gravity, damping, a step-length clamp) -> stretch and bending
//! distance constraints (graph-coloured Gauss-Seidel) -> the scene's analytic shapes -> refit +
//! detect on the cloth's own position buffer -> push every self contact apart to h straight from
//! the detector's GPU lists (fixed-point integer accumulation, so runs repeat bit for bit).
//!
//! Also here: the scenes ([`scene`]), the f64 triangle-triangle penetration count
//! ([`penetration`]), a shader-shaped CPU mirror of the step ([`cpu`]), an offscreen renderer
//! ([`render`]) and PNG output ([`png`]).

pub mod constraints;
pub mod cpu;
pub mod kernels;
pub mod model;
pub mod objects;
pub mod params;
pub mod penetration;
pub mod png;
pub mod render;
pub mod run;
pub mod scene;

pub use model::{Cloth, Iterations};
pub use run::{FrameStats, Run};
pub use scene::{Scene, SCENES};

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Selvedge(#[from] selvedge::Error),
    #[error("shader: {0}")]
    Shader(String),
    #[error("{0}")]
    Scene(String),
    #[error(transparent)]
    Io(#[from] std::io::Error),
}
