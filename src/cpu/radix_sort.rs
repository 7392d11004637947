//! Mirror of `wgsl/radix_sort.wgsl`: `axis_split`'s three per-axis arrays sorted by an LSD radix
//! sort of 4-bit digits, tile by tile as the GPU does it (a tile's digit histogram, then each
//! slot to its digit's start in the array + that digit's slots in earlier tiles + those before
//! it in its tile).

use crate::sizes::{RADIX_PASSES, RADIX_TILE};
use crate::types::{ordered_bits, NONE};

const DIGITS: usize = 16;

/// Three arrays of `n` slots, array a holding triangles 0..k by (centroid on axis a,
/// triangle); the slots past k hold sentinels (the GPU writes none there, and nothing reads
/// them).
pub fn sort_axes(num_tris: u32, n: u32, centroids: &[[f32; 4]]) -> Vec<[u32; 2]> {
    let (k, n) = (num_tris as usize, n as usize);
    let mut out = vec![[NONE, NONE]; 3 * n];
    for a in 0..3 {
        let mut keys: Vec<[u32; 2]> = (0..k)
            .map(|t| [ordered_bits(centroids[t][a]), t as u32])
            .collect();
        for pass in 0..RADIX_PASSES {
            keys = radix_pass(&keys, 4 * pass);
        }
        out[a * n..a * n + k].copy_from_slice(&keys);
    }
    out
}

/// One pass (`count` + `scatter`) over one array: stable by digit `(key >> shift) & 15`.
fn radix_pass(keys: &[[u32; 2]], shift: u32) -> Vec<[u32; 2]> {
    let digit = |key: &[u32; 2]| ((key[0] >> shift) as usize) & (DIGITS - 1);
    let tiles: Vec<&[[u32; 2]]> = keys.chunks(RADIX_TILE as usize).collect();
    // count: counts[d][tile].
    let mut counts = vec![vec![0usize; tiles.len()]; DIGITS];
    for (t, tile) in tiles.iter().enumerate() {
        tile.iter().for_each(|key| counts[digit(key)][t] += 1);
    }
    // scatter: digit d of tile t starts after every smaller digit and digit d's earlier tiles.
    let mut start = vec![vec![0usize; tiles.len()]; DIGITS];
    let mut sum = 0;
    for d in 0..DIGITS {
        for t in 0..tiles.len() {
            start[d][t] = sum;
            sum += counts[d][t];
        }
    }
    let mut out = vec![[0, 0]; keys.len()];
    for (t, tile) in tiles.iter().enumerate() {
        for key in tile.iter() {
            let slot = &mut start[digit(key)][t];
            out[*slot] = *key;
            *slot += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equals_a_sort_by_key_then_triangle() {
        // Past one tile, with ties (a few distinct values), signed zeros and both signs.
        let k = 5_000u32;
        let centroids: Vec<[f32; 4]> = (0..k)
            .map(|t| {
                let x = ((t * 7919) % 13) as f32 - 6.0;
                let z = if t % 3 == 0 { -0.0 } else { 0.0 };
                [x * 0.37, (t as f32).sin() * 1e3, z, 0.0]
            })
            .collect();
        let n = k.next_power_of_two();
        let got = sort_axes(k, n, &centroids);
        for a in 0..3 {
            let mut want: Vec<[u32; 2]> = (0..k)
                .map(|t| [ordered_bits(centroids[t as usize][a]), t])
                .collect();
            want.sort_unstable();
            let n = n as usize;
            assert_eq!(got[a * n..a * n + k as usize], want[..], "axis {a}");
            assert!(got[a * n + k as usize..(a + 1) * n]
                .iter()
                .all(|s| *s == [NONE, NONE]));
        }
    }
}
