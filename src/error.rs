//! Typed errors. Nothing is half-built when one is returned: the detector that returned it keeps
//! its earlier buffers and results.

/// Everything selvedge can fail with.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(
        "triangle {triangle} refers to vertex {index}, but the mesh has {num_vertices} vertices"
    )]
    IndexOutOfRange {
        triangle: usize,
        index: u32,
        num_vertices: usize,
    },
    #[error(
        "triangle {triangle} repeats vertex {index} (a triangle needs three distinct vertices)"
    )]
    RepeatedIndex { triangle: usize, index: u32 },
    #[error("position of vertex {vertex} is not finite: {value:?}")]
    NonFinitePosition { vertex: usize, value: [f32; 3] },
    #[error("the GPU found a non-finite (NaN or infinite) position in the vertex buffer; contacts of this frame are not valid")]
    NonFiniteOnGpu,
    #[error("thickness must be finite and >= 0, got {0}")]
    BadThickness(f32),
    #[error("expected {expected} positions, got {got}")]
    PositionCount { expected: usize, got: usize },
    #[error("position layout: {0}")]
    BadPositionLayout(String),
    #[error("mesh too large for this device: {what} needs {needed} bytes but the device limit `{limit}` is {available}")]
    DeviceLimit {
        what: &'static str,
        limit: &'static str,
        needed: u64,
        available: u64,
    },
    #[error("mesh has {0} triangles; selvedge supports at most 2^31 - 1")]
    TooManyTriangles(usize),
    #[error("mesh has {0} vertices; selvedge indexes them with u32, at most 2^32 - 1")]
    TooManyVertices(usize),
    #[error("{what} overflowed: {needed} needed, capacity {capacity} (raise the capacity or enable OverflowPolicy::Regrow)")]
    Overflow {
        what: &'static str,
        needed: u64,
        capacity: u64,
    },
    #[error("the adapter ended a traversal loop early (lavapipe stops an invocation after 65,535 loop iterations; here a triangle's box overlaps tens of thousands of others: about 65,000 in the self traversal, 32,000 in the cloth–object one): this frame's pairs and contacts are incomplete (use a hardware adapter or the CPU path, or lower the thickness)")]
    LoopCut,
    #[error("a record counter passed 2^32 - 1 in one frame: the scene is past what one detector counts (lower the thickness or split the mesh)")]
    CountOverflow,
    #[error("no GPU adapter found{0}. On Debian/Ubuntu install the software Vulkan driver: apt-get install mesa-vulkan-drivers")]
    NoAdapter(String),
    #[error("requesting a device failed: {0}")]
    RequestDevice(#[from] wgpu::RequestDeviceError),
    #[error("wgpu error in {context}: {message}")]
    Wgpu { context: String, message: String },
    #[error("shader {path}: {message}")]
    Shader { path: &'static str, message: String },
    #[error("the {0} stages were not compiled: make the pipelines with Pipelines::new, or Pipelines::with naming them in the StageSet")]
    NotCompiled(&'static str),
    #[error("waiting for the GPU failed: {0}")]
    Poll(String),
    #[error("reading back a GPU buffer failed: {0}")]
    Map(#[from] wgpu::BufferAsyncError),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
