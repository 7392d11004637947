//! CPU mirror of `wgsl/axis_split.wgsl` (after radix_sort's one sort per axis) and of
//! `subtree.from_axes` below it: every level from one sort per axis and a stable partition of
//! every node's segment per level.

use crate::types::{ordered_bits, PassParams};

use super::longest_axis::axis_of;
use super::subdivide::left_count;

/// The outputs `flags` writes per node.
pub struct NodeArrays<'a> {
    pub node_bounds: &'a mut [u32],
    pub node_axis: &'a mut [u32],
    pub node_range: &'a mut [[u32; 2]],
    pub leaf_tri: &'a mut [u32],
}

/// `flags` + `scatter` for one level: per node its bounds from the first and last key
/// of each array, its axis, the children's ranges, and each array's segment partitioned stably
/// (left child: the first left_count triangles of the axis array) into `next`.
pub fn split_level(
    num_tris: u32,
    levels: u32,
    pass: &PassParams,
    centroids: &[[f32; 4]],
    axis_keys: &[[u32; 2]],
    next: &mut [[u32; 2]],
    out: &mut NodeArrays<'_>,
) {
    let n = axis_keys.len() / 3;
    for node in pass.first_node..pass.first_node + pass.node_count {
        let [x, count] = out.node_range[node as usize];
        let (x, count) = (x as usize, count as usize);
        // Leaves (below axis_split's levels, in subtree.from_axes') split no further.
        if count < 2 {
            continue;
        }
        let last = x + count - 1;
        let enc: [u32; 6] = std::array::from_fn(|c| match c < 3 {
            true => !axis_keys[c * n + x][0],
            false => axis_keys[(c - 3) * n + last][0],
        });
        let axis = axis_of(&enc) as usize;
        let lc = left_count(count as u32, levels - pass.level) as usize;
        let o = 6 * node as usize;
        out.node_bounds[o..o + 6].copy_from_slice(&enc);
        out.node_axis[node as usize] = axis as u32;
        let (l, r) = (2 * node as usize + 1, 2 * node as usize + 2);
        out.node_range[l] = [x as u32, lc as u32];
        out.node_range[r] = [(x + lc) as u32, (count - lc) as u32];
        let pivot = axis_keys[axis * n + x + lc];
        let k = num_tris as usize;
        if lc == 1 {
            out.leaf_tri[l + 1 - k] = axis_keys[axis * n + x][1];
        }
        if count - lc == 1 {
            out.leaf_tri[r + 1 - k] = pivot[1];
        }
        for a in 0..3 {
            let seg = &axis_keys[a * n + x..a * n + x + count];
            let goes_left =
                |e: &[u32; 2]| [ordered_bits(centroids[e[1] as usize][axis]), e[1]] < pivot;
            let (left, right): (Vec<_>, Vec<_>) = seg.iter().partition(|e| goes_left(e));
            next[a * n + x..a * n + x + lc].copy_from_slice(&left);
            next[a * n + x + lc..a * n + x + count].copy_from_slice(&right);
        }
    }
}
