//! selvedge in the browser: a generated cloth scene, its contacts found on the GPU through the
//! browser's WebGPU and on the CPU path compiled to wasm, drawn on a `<canvas>`.
//!
//! Everything here is `cfg(target_arch = "wasm32")`; natively this is an empty library, so the
//! workspace still builds and lints with a plain `cargo clippy --workspace`. The page
//! (`index.html`, `main.js`) calls `Demo`; the browser tests (`tests/`) call `open_gpu` and
//! `run_scene` directly (wasm32 only, hence not links).

#[cfg(target_arch = "wasm32")]
mod draw;
#[cfg(target_arch = "wasm32")]
mod web;

#[cfg(target_arch = "wasm32")]
pub use web::*;
