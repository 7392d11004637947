//! Connectivity, checked once per topology: index ranges, unique undirected edges and each
//! triangle's edge ids (edge s of a triangle runs from tri[s] to tri[(s + 1) % 3]). Edge
//! enumeration runs here, once per topology; the R-triangle ownership itself runs on the GPU.

use crate::error::{Error, Result};

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Topology {
    pub num_vertices: u32,
    pub triangles: Vec<[u32; 3]>,
    /// Unique undirected edges (low, high), numbered in ascending (low, high) order.
    pub edges: Vec<[u32; 2]>,
    /// Edge id of each triangle's edge s.
    pub tri_edges: Vec<[u32; 3]>,
}

impl Topology {
    /// # Errors
    /// [`Error::IndexOutOfRange`], [`Error::RepeatedIndex`], [`Error::TooManyTriangles`],
    /// [`Error::TooManyVertices`].
    pub fn new(num_vertices: usize, triangles: &[[u32; 3]]) -> Result<Self> {
        if triangles.len() > i32::MAX as usize {
            return Err(Error::TooManyTriangles(triangles.len()));
        }
        if num_vertices > u32::MAX as usize {
            return Err(Error::TooManyVertices(num_vertices));
        }
        for (t, tri) in triangles.iter().enumerate() {
            for &i in tri {
                if i as usize >= num_vertices {
                    return Err(Error::IndexOutOfRange {
                        triangle: t,
                        index: i,
                        num_vertices,
                    });
                }
            }
            if tri[0] == tri[1] || tri[0] == tri[2] {
                return Err(Error::RepeatedIndex {
                    triangle: t,
                    index: tri[0],
                });
            }
            if tri[1] == tri[2] {
                return Err(Error::RepeatedIndex {
                    triangle: t,
                    index: tri[1],
                });
            }
        }
        // Every triangle side as (low, high), sorted: equal sides meet, and the edges come
        // out numbered in (low, high) order, which canonical_order relies on (an edge-edge
        // record's major key is its lower edge's id, so ids must order as the edges do).
        let mut sides: Vec<(u64, u32)> = triangles
            .iter()
            .enumerate()
            .flat_map(|(t, tri)| {
                (0..3).map(move |s| {
                    let (a, b) = (tri[s], tri[(s + 1) % 3]);
                    let key = (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
                    (key, (3 * t + s) as u32)
                })
            })
            .collect();
        sides.sort_unstable();
        let mut edges: Vec<[u32; 2]> = Vec::with_capacity(triangles.len() * 3 / 2 + 1);
        let mut tri_edges = vec![[0u32; 3]; triangles.len()];
        let mut last = None;
        for (key, side) in sides {
            if last != Some(key) {
                edges.push([(key >> 32) as u32, key as u32]);
                last = Some(key);
            }
            tri_edges[side as usize / 3][side as usize % 3] = (edges.len() - 1) as u32;
        }
        Ok(Self {
            num_vertices: num_vertices as u32,
            triangles: triangles.to_vec(),
            edges,
            tri_edges,
        })
    }

    pub fn num_triangles(&self) -> u32 {
        self.triangles.len() as u32
    }
}

/// Rejects NaN and infinite positions.
///
/// # Errors
/// [`Error::NonFinitePosition`] naming the first bad vertex.
pub fn check_positions(positions: &[[f32; 3]]) -> Result<()> {
    match positions
        .iter()
        .position(|p| !p.iter().all(|x| x.is_finite()))
    {
        Some(v) => Err(Error::NonFinitePosition {
            vertex: v,
            value: positions[v],
        }),
        None => Ok(()),
    }
}

/// Rejects negative, NaN and infinite thickness.
///
/// # Errors
/// [`Error::BadThickness`].
pub fn check_thickness(h: f32) -> Result<()> {
    if h.is_finite() && h >= 0.0 {
        Ok(())
    } else {
        Err(Error::BadThickness(h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles_share_an_edge() {
        let t = Topology::new(4, &[[0, 1, 2], [2, 1, 3]]).unwrap();
        assert_eq!(t.edges.len(), 5);
        assert_eq!(t.tri_edges[0][1], t.tri_edges[1][0]); // edge (1, 2)
    }

    #[test]
    fn edges_are_numbered_in_ascending_low_high_order() {
        let tris = [[4, 1, 2], [2, 1, 3], [0, 3, 1], [5, 4, 2]];
        let t = Topology::new(6, &tris).unwrap();
        assert!(t.edges.windows(2).all(|w| w[0] < w[1]), "{:?}", t.edges);
        for (tri, ids) in tris.iter().zip(&t.tri_edges) {
            for s in 0..3 {
                let (a, b) = (tri[s], tri[(s + 1) % 3]);
                assert_eq!(t.edges[ids[s] as usize], [a.min(b), a.max(b)]);
            }
        }
    }

    #[test]
    fn bad_indices() {
        assert!(matches!(
            Topology::new(3, &[[0, 1, 3]]),
            Err(Error::IndexOutOfRange { index: 3, .. })
        ));
        assert!(matches!(
            Topology::new(3, &[[0, 1, 1]]),
            Err(Error::RepeatedIndex { .. })
        ));
    }
}
