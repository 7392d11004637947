//! WGSL sources: `wgsl/shared/types.wgsl` prepended to each stage's file. Errors name the file.

use crate::error::{Error, Result};

pub const SHARED_PATH: &str = "wgsl/shared/types.wgsl";
const SHARED: &str = include_str!("../wgsl/shared/types.wgsl");

/// (stage, path, source) of every stage, in pipeline order.
pub const STAGES: [(&str, &str, &str); 9] = [
    (
        "centroid_aabb",
        "wgsl/centroid_aabb.wgsl",
        include_str!("../wgsl/centroid_aabb.wgsl"),
    ),
    (
        "longest_axis",
        "wgsl/longest_axis.wgsl",
        include_str!("../wgsl/longest_axis.wgsl"),
    ),
    (
        "bitonic_sort",
        "wgsl/bitonic_sort.wgsl",
        include_str!("../wgsl/bitonic_sort.wgsl"),
    ),
    (
        "subdivide",
        "wgsl/subdivide.wgsl",
        include_str!("../wgsl/subdivide.wgsl"),
    ),
    (
        "subtree",
        "wgsl/subtree.wgsl",
        include_str!("../wgsl/subtree.wgsl"),
    ),
    (
        "r_triangle",
        "wgsl/r_triangle.wgsl",
        include_str!("../wgsl/r_triangle.wgsl"),
    ),
    (
        "refit",
        "wgsl/refit.wgsl",
        include_str!("../wgsl/refit.wgsl"),
    ),
    (
        "traverse",
        "wgsl/traverse.wgsl",
        include_str!("../wgsl/traverse.wgsl"),
    ),
    (
        "narrow_phase",
        "wgsl/narrow_phase.wgsl",
        include_str!("../wgsl/narrow_phase.wgsl"),
    ),
];

/// Path and full source of a stage.
pub fn source(stage: &str) -> (&'static str, String) {
    let (_, path, body) = STAGES
        .iter()
        .find(|s| s.0 == stage)
        .unwrap_or_else(|| panic!("unknown stage {stage}"));
    (path, format!("{SHARED}\n{body}"))
}

/// Parses and validates a stage with naga, as wgpu will.
///
/// # Errors
/// [`Error::Shader`] with naga's message and the stage's path.
pub fn validate(stage: &str) -> Result<(naga::Module, naga::valid::ModuleInfo)> {
    let (path, src) = source(stage);
    let module = naga::front::wgsl::parse_str(&src).map_err(|e| Error::Shader {
        path,
        message: e.emit_to_string_with_path(&src, path),
    })?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| Error::Shader {
        path,
        message: e.emit_to_string_with_path(&src, path),
    })?;
    Ok((module, info))
}
