//! CPU mirror of `wgsl/traverse.wgsl`: one task per leaf, the same DFS (a node's two children
//! or, `wide`, four grandchildren tested together) and rank pruning.

use rayon::prelude::*;

use crate::sizes::TRAVERSE_STACK_ENTRIES;
use crate::types::Node;

fn overlaps(a: &Node, b: &Node) -> bool {
    (0..3).all(|i| a.lo[i] <= b.hi[i] && b.lo[i] <= a.hi[i])
}

/// Pairs (low triangle, high triangle), in leaf order (the narrow phase marks those sharing a
/// vertex), and the number of node tests (the shader's visit counter: `main`'s, or with `wide`
/// the `wide` entry's). `triangles` gives the leaf count.
pub fn traverse(nodes: &[Node], triangles: &[[u32; 3]], wide: bool) -> (Vec<[u32; 2]>, u64) {
    let k = triangles.len();
    if k < 2 {
        return (Vec::new(), k as u64);
    }
    (0..k)
        .into_par_iter()
        .fold(
            || (Vec::new(), 0u64),
            |(mut out, mut visits), i| {
                let me = &nodes[k - 1 + i];
                let hit = |nd: &Node| nd.rank > me.rank && overlaps(nd, me);
                let mut stack = [0u32; TRAVERSE_STACK_ENTRIES];
                let mut sp = 0;
                // The root first; then each node in `n` passed and is internal, and its
                // children are tested (`wide`: in place of an internal child, its two).
                visits += 1;
                if !hit(&nodes[0]) {
                    return (out, visits);
                }
                let mut n = 0usize;
                loop {
                    // Leaves are the nodes from k - 1 on.
                    let (l, g) = (2 * n + 1, 4 * n + 3);
                    let (inner_a, inner_b) = (wide && l + 1 < k, wide && l + 2 < k);
                    let tested = match (inner_a, inner_b) {
                        (true, true) => &[g, g + 1, g + 2, g + 3][..],
                        (true, false) => &[g, g + 1, l + 1][..],
                        _ => &[l, l + 1][..],
                    };
                    visits += tested.len() as u64;
                    // The shader's `take`: the last internal node that passed is entered, the
                    // earlier ones stacked.
                    let mut next = None;
                    for &c in tested.iter().filter(|&&c| hit(&nodes[c])) {
                        if c + 1 >= k {
                            let t = nodes[c].tri;
                            out.push([me.tri.min(t), me.tri.max(t)]);
                        } else if let Some(held) = next.replace(c) {
                            stack[sp] = held as u32;
                            sp += 1;
                        }
                    }
                    if let Some(c) = next {
                        n = c;
                        continue;
                    }
                    if sp == 0 {
                        break;
                    }
                    sp -= 1;
                    n = stack[sp] as usize;
                }
                (out, visits)
            },
        )
        .reduce(
            || (Vec::new(), 0),
            |(mut a, va), (mut b, vb)| {
                a.append(&mut b);
                (a, va + vb)
            },
        )
}
