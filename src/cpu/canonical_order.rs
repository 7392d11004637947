//! Mirror of `wgsl/canonical_order.wgsl`: a counting sort of the records by their major key
//! (pairs by a, vertex-face by v, edge-edge by the id of edge a) over one bucket
//! array, an exclusive scan, a scatter, and each bucket's segment ordered by the rest of the
//! key. The GPU's atomics scatter a bucket's records in any order; ranking them within the
//! segment (here: sorting it) makes the result the same.

use crate::contacts::RawContacts;
use crate::types::ADJACENT_BIT;

/// `raw` in canonical order, the way the GPU computes it (`sort_pairs`: pairs too; else they
/// are returned empty, as the GPU leaves them unordered).
pub fn canonical_order(
    num_triangles: u32,
    num_vertices: u32,
    num_edges: u32,
    raw: &RawContacts,
    sort_pairs: bool,
) -> RawContacts {
    let (k, v, e) = (
        num_triangles as usize,
        num_vertices as usize,
        num_edges as usize,
    );
    let pairs: &[[u32; 2]] = if sort_pairs { &raw.pairs } else { &[] };
    // count: K pair buckets, V vertex-face buckets, max(E, V) edge-edge buckets (by edge id),
    // end to end.
    let bucket_of = |list: usize, i: usize| match list {
        0 => pairs[i][0] as usize,
        1 => k + raw.vertex_face[i].v as usize,
        _ => k + v + raw.edge_edge[i].edge as usize,
    };
    let lens = [pairs.len(), raw.vertex_face.len(), raw.edge_edge.len()];
    let mut buckets = vec![0u32; k + v + e.max(v)];
    for (list, &n) in lens.iter().enumerate() {
        for i in 0..n {
            buckets[bucket_of(list, i)] += 1;
        }
    }
    // scan_blocks + scan_sums + scan_add: an exclusive prefix sum over every bucket.
    let mut sum = 0;
    for b in buckets.iter_mut() {
        (*b, sum) = (sum, sum + *b);
    }
    // scatter: global slots over the three lists end to end.
    let mut out = RawContacts {
        pairs: vec![[0; 2]; lens[0]],
        vertex_face: vec![Default::default(); lens[1]],
        edge_edge: vec![Default::default(); lens[2]],
        ..Default::default()
    };
    for (list, &n) in lens.iter().enumerate() {
        for i in 0..n {
            let slot = buckets[bucket_of(list, i)] as usize;
            buckets[bucket_of(list, i)] += 1;
            match list {
                0 => out.pairs[slot] = pairs[i],
                1 => out.vertex_face[slot - lens[0]] = raw.vertex_face[i],
                _ => out.edge_edge[slot - lens[0] - lens[1]] = raw.edge_edge[i],
            }
        }
    }
    // rank: each bucket's records by the rest of the key (the GPU ranks each record within
    // its segment and writes it there: the same order, since keys are unique).
    let segment = |b: usize| {
        let start = if b == 0 { 0 } else { buckets[b - 1] as usize };
        start..buckets[b] as usize
    };
    let base_vf = lens[0];
    let base_ee = lens[0] + lens[1];
    for b in 0..buckets.len() {
        let r = segment(b);
        if b < k {
            out.pairs[r].sort_unstable_by_key(|p| p[1] & !ADJACENT_BIT);
        } else if b < k + v {
            out.vertex_face[r.start - base_vf..r.end - base_vf].sort_unstable_by_key(|c| c.f);
        } else {
            out.edge_edge[r.start - base_ee..r.end - base_ee]
                .sort_unstable_by_key(|c| (c.a[1], c.b));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::types::{GpuEdgeEdge, GpuVertexFace};

    #[test]
    fn equals_a_full_sort() {
        let vf = |v, f| GpuVertexFace {
            v,
            f,
            ..Default::default()
        };
        // Edge ids in (low, high) order, as Topology numbers them.
        let ee = |a: [u32; 2], b: [u32; 2]| GpuEdgeEdge {
            a,
            b,
            edge: 5 * a[0] + a[1],
            ..Default::default()
        };
        let raw = RawContacts {
            pairs: vec![[2, 3 | ADJACENT_BIT], [0, 4], [2, 1], [0, 1]],
            vertex_face: vec![vf(4, 1), vf(0, 3), vf(4, 0), vf(1, 2), vf(0, 1)],
            edge_edge: vec![
                ee([1, 3], [2, 4]),
                ee([0, 2], [3, 4]),
                ee([1, 2], [3, 4]),
                ee([0, 4], [1, 2]),
            ],
            ..Default::default()
        };
        let got = canonical_order(5, 5, 25, &raw, true);
        assert_eq!(got.clone().into_contacts(), raw.into_contacts());
        assert!(got.clone().into_contacts().is_canonical());
        let mut expect = got.clone();
        expect
            .pairs
            .sort_unstable_by_key(|p| (p[0], p[1] & !ADJACENT_BIT));
        expect.vertex_face.sort_unstable_by_key(|c| (c.v, c.f));
        expect.edge_edge.sort_unstable_by_key(|c| (c.a, c.b));
        assert_eq!(got, expect, "already in order before any host sort");
    }
}
