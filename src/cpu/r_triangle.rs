//! CPU mirror of `wgsl/r_triangle.wgsl`: min-index ownership of vertices and edges.

/// `owned[t]`: bits 0..2 vertices `tri[s]`, bits 3..5 edges `s` that `t` owns (all six when `ownership`
/// is off).
pub fn owned(
    num_vertices: u32,
    num_edges: usize,
    triangles: &[[u32; 3]],
    tri_edges: &[[u32; 3]],
    ownership: bool,
) -> Vec<u32> {
    let mut vertex_owner = vec![0u32; num_vertices as usize];
    let mut edge_owner = vec![0u32; num_edges];
    // claim: max of ~t is ~(min t), as the shader's atomicMax.
    for (t, (tri, edges)) in triangles.iter().zip(tri_edges).enumerate() {
        let c = !(t as u32);
        for s in 0..3 {
            let v = &mut vertex_owner[tri[s] as usize];
            *v = (*v).max(c);
            let e = &mut edge_owner[edges[s] as usize];
            *e = (*e).max(c);
        }
    }
    // mark
    triangles
        .iter()
        .zip(tri_edges)
        .enumerate()
        .map(|(t, (tri, edges))| {
            if !ownership {
                return 0x3f;
            }
            let c = !(t as u32);
            (0..3).fold(0, |m, s| {
                m | if vertex_owner[tri[s] as usize] == c {
                    1 << s
                } else {
                    0
                } | if edge_owner[edges[s] as usize] == c {
                    8 << s
                } else {
                    0
                }
            })
        })
        .collect()
}
