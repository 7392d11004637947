//! WGSL sources: `wgsl/shared/types.wgsl` prepended to each stage's file. Errors name the file.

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
