//! CPU mirror of `wgsl/subdivide.wgsl`.

use rayon::prelude::*;

use crate::types::{PassParams, NONE};

/// Eq. 1: triangles going left out of `count` at a node whose subtree has depth `lp`.
pub fn left_count(count: u32, lp: u32) -> u32 {
    if 4 * count < 3 * (1 << lp) {
        count - (1 << (lp - 2))
    } else {
        1 << (lp - 1)
    }
}

/// `main`: gathers the next level's layout and writes the children's ranges and leaves.
pub fn subdivide(
    num_tris: u32,
    levels: u32,
    pass: &PassParams,
    keys: &[[u32; 2]],
    next_keys: &mut [[u32; 2]],
    node_range: &mut [[u32; 2]],
    leaf_tri: &mut [u32],
) {
    let seg = pass.seg as usize;
    let half = seg / 2;
    let lp = levels - pass.level;
    next_keys
        .par_chunks_mut(seg)
        .enumerate()
        .for_each(|(s, out)| {
            let node = pass.first_node + s as u32;
            out.fill([NONE, NONE]);
            if node + 1 >= num_tris {
                return;
            }
            let range = node_range[node as usize];
            let lc = left_count(range[1], lp) as usize;
            let src = &keys[s * seg..s * seg + range[1] as usize];
            for (q, e) in src.iter().enumerate() {
                let dst = if q < lc { q } else { half + q - lc };
                out[dst] = [0, e[1]];
            }
        });
    for s in 0..pass.node_count {
        let node = pass.first_node + s;
        if node + 1 >= num_tris {
            continue;
        }
        let range = node_range[node as usize];
        let lc = left_count(range[1], lp);
        for (child, start, count, first) in [
            (2 * node + 1, range[0], lc, s as usize * seg),
            (
                2 * node + 2,
                range[0] + lc,
                range[1] - lc,
                s as usize * seg + half,
            ),
        ] {
            node_range[child as usize] = [start, count];
            if count == 1 {
                leaf_tri[(child + 1 - num_tris) as usize] = next_keys[first][1];
            }
        }
    }
}
