//! Penetrations: pairs of triangles that intersect, by an exact-sign f64 test (not proximity).
//! Broad phase: the core's CPU tree over the triangles at h = 0 (boxes padded by a few ulps, so
//! no intersecting pair is missed). Narrow phase in f64 on the f32 positions:
//!
//! - no shared vertex: they intersect iff an edge of one crosses the other (segment-triangle by
//!   orientation signs; a touch counts);
//! - one shared vertex s: only the edge of each opposite s can reach the other triangle (any
//!   other point of an edge from s lies off the other's plane unless the two are coplanar), so
//!   they penetrate iff one of those two edges crosses the other triangle;
//! - a shared edge: two non-coplanar triangles meet only along it: never a penetration.
//!
//! Exactly coplanar overlaps (measure zero in a simulation) are not counted.

use glam::DVec3;
use rayon::prelude::*;
use selvedge::cpu::CpuPipeline;
use selvedge::low_level::types::ADJACENT_BIT;
use selvedge::Topology;

fn orient(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    (b - a).dot((c - a).cross(d - a))
}

/// Whether segment pq meets triangle abc (not counting coplanar contact).
pub fn segment_crosses(p: DVec3, q: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
    let (dp, dq) = (orient(a, b, c, p), orient(a, b, c, q));
    if (dp == 0.0 && dq == 0.0) || (dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0) {
        return false;
    }
    let s = [orient(p, q, a, b), orient(p, q, b, c), orient(p, q, c, a)];
    s.iter().all(|&x| x >= 0.0) || s.iter().all(|&x| x <= 0.0)
}

/// Whether triangles ta and tb (vertex indices into `p`) penetrate, per the module's rules.
pub fn triangles_penetrate(p: &[DVec3], ta: [u32; 3], tb: [u32; 3]) -> bool {
    let shared: Vec<u32> = ta.iter().copied().filter(|v| tb.contains(v)).collect();
    let at = |t: [u32; 3]| t.map(|i| p[i as usize]);
    let (a, b) = (at(ta), at(tb));
    let edges = |x: [DVec3; 3]| [(x[0], x[1]), (x[1], x[2]), (x[2], x[0])];
    match shared.len() {
        0 => {
            edges(a)
                .iter()
                .any(|&(u, v)| segment_crosses(u, v, b[0], b[1], b[2]))
                || edges(b)
                    .iter()
                    .any(|&(u, v)| segment_crosses(u, v, a[0], a[1], a[2]))
        }
        1 => {
            let opposite = |t: [u32; 3], x: [DVec3; 3]| {
                let k = t.iter().position(|&v| v == shared[0]).expect("shared");
                (x[(k + 1) % 3], x[(k + 2) % 3])
            };
            let (u, v) = opposite(ta, a);
            let (s, t) = opposite(tb, b);
            segment_crosses(u, v, b[0], b[1], b[2]) || segment_crosses(s, t, a[0], a[1], a[2])
        }
        _ => false,
    }
}

/// Intersecting triangle pairs (a < b) of one mesh, sorted.
pub fn penetrating_pairs(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    if triangles.len() < 2 {
        return Vec::new();
    }
    let topo = Topology::new(positions.len(), triangles).expect("valid mesh");
    let cpu = CpuPipeline::new(&topo, positions, false);
    let (nodes, _) = selvedge::cpu::refit(positions, triangles, &cpu.tree, &cpu.plan, 0.0);
    let (pairs, _) = selvedge::cpu::traverse::traverse(&nodes, triangles, true);
    let p: Vec<DVec3> = positions
        .iter()
        .map(|&x| glam::Vec3::from(x).as_dvec3())
        .collect();
    let mut hits: Vec<[u32; 2]> = pairs
        .par_iter()
        .map(|&[a, b]| [a, b & !ADJACENT_BIT])
        .filter(|&[a, b]| triangles_penetrate(&p, triangles[a as usize], triangles[b as usize]))
        .collect();
    hits.sort_unstable();
    hits.dedup();
    hits
}

/// Penetrations of a cloth: with itself, and with an obstacle mesh (cloth triangle vs obstacle
/// triangle; the obstacle's own pairs are not counted).
pub fn count(cloth: &[[f32; 3]], tris: &[[u32; 3]], obstacle: &selvedge::Mesh) -> (usize, usize) {
    let n = cloth.len() as u32;
    let k = tris.len() as u32;
    let mut positions = cloth.to_vec();
    positions.extend_from_slice(&obstacle.positions);
    let mut all = tris.to_vec();
    all.extend(obstacle.triangles.iter().map(|t| t.map(|i| i + n)));
    let pairs = penetrating_pairs(&positions, &all);
    let self_pairs = pairs.iter().filter(|p| p[1] < k).count();
    let object_pairs = pairs.iter().filter(|p| p[0] < k && p[1] >= k).count();
    (self_pairs, object_pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn crossing_and_separate_triangles() {
        let p = vec![
            v(0., 0., 0.),
            v(1., 0., 0.),
            v(0., 1., 0.),
            // Pierces the first through its interior.
            v(0.2, 0.2, -1.),
            v(0.2, 0.2, 1.),
            v(0.3, 0.25, 1.),
            // Above it, apart.
            v(0., 0., 0.1),
            v(1., 0., 0.1),
            v(0., 1., 0.1),
        ];
        assert!(triangles_penetrate(&p, [0, 1, 2], [3, 4, 5]));
        assert!(!triangles_penetrate(&p, [0, 1, 2], [6, 7, 8]));
    }

    #[test]
    fn shared_vertex_folding_through_counts_shared_edge_never() {
        let p = vec![
            v(0., 0., 0.),
            v(1., 0., 0.),
            v(0., 1., 0.),
            // Shares vertex 0; its opposite edge passes through triangle 0.
            v(0.3, 0.3, -1.),
            v(0.3, 0.3, 1.),
            // Shares vertex 0 and bends up: touches only at 0.
            v(-1., 0., 1.),
            v(0., -1., 1.),
        ];
        assert!(triangles_penetrate(&p, [0, 1, 2], [0, 3, 4]));
        assert!(!triangles_penetrate(&p, [0, 1, 2], [0, 5, 6]));
        assert!(!triangles_penetrate(&p, [0, 1, 2], [0, 1, 4]));
    }

    #[test]
    fn a_flat_sheet_has_none_and_a_pierced_one_has_some() {
        let mut m = selvedge_scenes::grid_sheet(8, 8, 0.1);
        assert!(penetrating_pairs(&m.positions, &m.triangles).is_empty());
        let base = m.positions.len() as u32;
        m.positions
            .extend_from_slice(&[[0.33, 0.37, -0.5], [0.33, 0.37, 0.5], [0.45, 0.39, 0.5]]);
        m.triangles.push([base, base + 1, base + 2]);
        assert!(!penetrating_pairs(&m.positions, &m.triangles).is_empty());
    }
}
