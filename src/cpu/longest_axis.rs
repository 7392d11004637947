//! CPU mirror of `wgsl/longest_axis.wgsl`.

use crate::types::{from_ordered_bits, PassParams};

/// Split axis from encoded centroid bounds: largest extent, lowest axis on ties.
pub fn axis_of(b: &[u32]) -> u32 {
    let lo = [0, 1, 2].map(|i| from_ordered_bits(!b[i]));
    let hi = [3, 4, 5].map(|i| from_ordered_bits(b[i]));
    let ext = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let mut axis = 0;
    if ext[1] > ext[0] {
        axis = 1;
    }
    if ext[2] > ext[0].max(ext[1]) {
        axis = 2;
    }
    axis
}

/// `main`: node_axis for the internal nodes of one level.
pub fn longest_axis(num_tris: u32, pass: &PassParams, node_bounds: &[u32], node_axis: &mut [u32]) {
    for i in 0..pass.node_count {
        let node = pass.first_node + i;
        if node + 1 >= num_tris {
            continue;
        }
        let o = 6 * node as usize;
        node_axis[node as usize] = axis_of(&node_bounds[o..o + 6]);
    }
}
