//! CPU mirror of `wgsl/traverse.wgsl`: one task per leaf, the same DFS (both children of a
//! node tested together) and rank pruning.

use rayon::prelude::*;

use crate::types::{Node, ADJACENT_BIT};

fn overlaps(a: &Node, b: &Node) -> bool {
    (0..3).all(|i| a.lo[i] <= b.hi[i] && b.lo[i] <= a.hi[i])
}

fn shares_vertex(a: &[u32; 3], b: &[u32; 3]) -> bool {
    a.iter().any(|v| b.contains(v))
}

/// Pairs (low triangle, high triangle | ADJACENT_BIT), in leaf order, and the number of node
/// tests (the shader's visit counter).
pub fn traverse(nodes: &[Node], triangles: &[[u32; 3]]) -> (Vec<[u32; 2]>, u64) {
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
                let my_tri = &triangles[me.tri as usize];
                let hit = |nd: &Node| nd.rank > me.rank && overlaps(nd, me);
                let mut stack = [0u32; crate::sizes::TRAVERSE_STACK as usize];
                let mut sp = 0;
                // The root first; then each node in `n` passed, and its two children are tested.
                visits += 1;
                if !hit(&nodes[0]) {
                    return (out, visits);
                }
                let mut n = 0usize;
                loop {
                    let l = 2 * n + 1;
                    visits += 2;
                    let (hit_a, hit_b) = (hit(&nodes[l]), hit(&nodes[l + 1]));
                    // Leaves are the nodes from k - 1 on.
                    let (inner_a, inner_b) = (l + 1 < k, l + 2 < k);
                    for (c, leaf) in [(l, hit_a && !inner_a), (l + 1, hit_b && !inner_b)] {
                        if leaf {
                            let t = nodes[c].tri;
                            let adjacent = if shares_vertex(my_tri, &triangles[t as usize]) {
                                ADJACENT_BIT
                            } else {
                                0
                            };
                            out.push([me.tri.min(t), me.tri.max(t) | adjacent]);
                        }
                    }
                    match (hit_a && inner_a, hit_b && inner_b) {
                        (true, go_b) => {
                            if go_b {
                                stack[sp] = l as u32 + 1;
                                sp += 1;
                            }
                            n = l;
                            continue;
                        }
                        (false, true) => {
                            n = l + 1;
                            continue;
                        }
                        (false, false) => {}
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
