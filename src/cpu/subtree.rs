//! CPU mirror of `wgsl/subtree.wgsl`: the bottom levels, each block of
//! [`SUBTREE_SLOTS`](crate::sizes::SUBTREE_SLOTS) slots on its own. The shader keeps a block's
//! keys in workgroup memory and runs the per-level steps one after another; blocks never
//! share a node, so running each step over all blocks at once gives the same tree.

use super::{build_level, Tree};
use crate::sizes::LevelPlan;

/// Builds `levels` (the plan's bottom levels, shallowest first) from the layout in `keys`.
pub fn subtree(
    k: u32,
    depth: u32,
    levels: &[LevelPlan],
    centroids: &[[f32; 4]],
    keys: &mut Vec<[u32; 2]>,
    next: &mut Vec<[u32; 2]>,
    tree: &mut Tree,
) {
    for level in levels {
        build_level(k, depth, &level.params, centroids, keys, next, tree);
    }
}
