//! CPU mirror of `wgsl/centroid_aabb.wgsl`.

use rayon::prelude::*;

use crate::types::{ordered_bits, PassParams, NONE};

fn vertex(positions: &[[f32; 3]], i: u32) -> [f32; 3] {
    positions[i as usize]
}

/// `centroids_main`: 3x centroids and the level-0 layout (triangle ids, then sentinels).
pub fn centroids(
    positions: &[[f32; 3]],
    triangles: &[[u32; 3]],
    virtual_len: u32,
) -> (Vec<[f32; 4]>, Vec<[u32; 2]>) {
    let centroids = triangles
        .par_iter()
        .map(|t| {
            let (a, b, c) = (
                vertex(positions, t[0]),
                vertex(positions, t[1]),
                vertex(positions, t[2]),
            );
            [
                (a[0] + b[0]) + c[0],
                (a[1] + b[1]) + c[1],
                (a[2] + b[2]) + c[2],
                0.0,
            ]
        })
        .collect();
    let k = triangles.len() as u32;
    let keys = (0..virtual_len)
        .map(|v| if v < k { [0, v] } else { [NONE, NONE] })
        .collect();
    (centroids, keys)
}

/// Encoded bounds of a point: complemented min, then max (zero = empty; widen = max).
pub fn encode(c: &[f32; 4]) -> [u32; 6] {
    [
        !ordered_bits(c[0]),
        !ordered_bits(c[1]),
        !ordered_bits(c[2]),
        ordered_bits(c[0]),
        ordered_bits(c[1]),
        ordered_bits(c[2]),
    ]
}

/// `bounds`: widens node_bounds[6 * node ..] for every node of the level.
pub fn bounds(
    pass: &PassParams,
    centroids: &[[f32; 4]],
    keys: &[[u32; 2]],
    node_bounds: &mut [u32],
) {
    let seg = pass.seg as usize;
    let first = pass.first_node as usize;
    keys.par_chunks(seg)
        .zip(node_bounds[6 * first..].par_chunks_mut(6))
        .for_each(|(block, out)| {
            for e in block.iter().filter(|e| e[1] != NONE) {
                let enc = encode(&centroids[e[1] as usize]);
                for i in 0..6 {
                    out[i] = out[i].max(enc[i]);
                }
            }
        });
}
