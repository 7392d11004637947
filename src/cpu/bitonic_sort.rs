//! CPU mirror of `wgsl/bitonic_sort.wgsl`. Keys are a strict total order (coordinate bits, then
//! triangle id; sentinels last), so sorting each block with the standard library gives exactly
//! the bitonic network's output, at O(n log n).

use rayon::prelude::*;

use crate::types::{ordered_bits, PassParams, NONE};

/// Sorts every node block of one level: fresh keys from the node's axis, then ascending.
pub fn sort_level(
    num_tris: u32,
    pass: &PassParams,
    centroids: &[[f32; 4]],
    node_axis: &[u32],
    keys: &mut [[u32; 2]],
) {
    let seg = pass.seg as usize;
    keys.par_chunks_mut(seg).enumerate().for_each(|(s, block)| {
        let node = pass.first_node + s as u32;
        let axis = if node + 1 < num_tris {
            node_axis[node as usize]
        } else {
            0
        };
        for e in block.iter_mut() {
            e[0] = if e[1] == NONE {
                NONE
            } else {
                ordered_bits(centroids[e[1] as usize][axis as usize])
            };
        }
        block.sort_unstable();
    });
}
