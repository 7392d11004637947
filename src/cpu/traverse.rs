//! CPU mirror of `wgsl/traverse.wgsl`: one task per leaf, the same DFS and rank pruning.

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
                let mut stack = [0u32; crate::sizes::TRAVERSE_STACK as usize];
                let mut sp = 0;
                let mut n = 0usize;
                loop {
                    let nd = &nodes[n];
                    visits += 1;
                    if nd.rank > me.rank && overlaps(nd, me) {
                        if n + 1 < k {
                            stack[sp] = 2 * n as u32 + 2;
                            sp += 1;
                            n = 2 * n + 1;
                            continue;
                        }
                        let adjacent = if shares_vertex(my_tri, &triangles[nd.tri as usize]) {
                            ADJACENT_BIT
                        } else {
                            0
                        };
                        out.push([me.tri.min(nd.tri), me.tri.max(nd.tri) | adjacent]);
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
