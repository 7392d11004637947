//! Contact records as the caller reads them, in a canonical order.

use crate::types::{GpuEdgeEdge, GpuVertexFace, ADJACENT_BIT};

/// Two distinct triangles (a < b) whose boxes, each inflated by h/2, overlap.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TrianglePair {
    pub a: u32,
    pub b: u32,
    /// The triangles share a vertex (they may still hold contacts between other features).
    pub adjacent: bool,
}

/// A vertex within h of a triangle it is not part of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexFace {
    pub vertex: u32,
    pub face: u32,
    pub distance: f32,
    /// Weights of the face's vertices (in the face's own order) at the closest point.
    pub barycentric: [f32; 3],
}

/// Two edges sharing no vertex within h of each other. Each edge is (low, high); `a < b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeEdge {
    pub a: [u32; 2],
    pub b: [u32; 2],
    pub distance: f32,
    /// Closest point on `a` is a[0] + s (a[1] - a[0]); on `b`, b[0] + t (b[1] - b[0]).
    pub s: f32,
    pub t: f32,
}

/// Contacts of one frame, sorted ascending by indices, without duplicates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Contacts {
    pub triangle_pairs: Vec<TrianglePair>,
    pub vertex_face: Vec<VertexFace>,
    pub edge_edge: Vec<EdgeEdge>,
}

/// Records as the pipeline wrote them (any order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawContacts {
    pub pairs: Vec<[u32; 2]>,
    pub vertex_face: Vec<GpuVertexFace>,
    pub edge_edge: Vec<GpuEdgeEdge>,
}

impl RawContacts {
    /// How many records repeat an earlier one's indices (zero with R-triangle ownership).
    pub fn duplicates(&self) -> usize {
        let c = self.clone().into_contacts();
        self.pairs.len() + self.vertex_face.len() + self.edge_edge.len()
            - (c.triangle_pairs.len() + c.vertex_face.len() + c.edge_edge.len())
    }

    /// Sorted, duplicates (same indices) removed.
    pub fn into_contacts(self) -> Contacts {
        let mut triangle_pairs: Vec<TrianglePair> = self
            .pairs
            .iter()
            .map(|p| TrianglePair {
                a: p[0],
                b: p[1] & !ADJACENT_BIT,
                adjacent: p[1] & ADJACENT_BIT != 0,
            })
            .collect();
        triangle_pairs.sort_unstable();
        triangle_pairs.dedup_by_key(|p| (p.a, p.b));
        let mut vertex_face: Vec<VertexFace> = self
            .vertex_face
            .iter()
            .map(|c| VertexFace {
                vertex: c.v,
                face: c.f,
                distance: c.dist,
                barycentric: c.bary,
            })
            .collect();
        vertex_face.sort_unstable_by_key(|c| (c.vertex, c.face));
        vertex_face.dedup_by_key(|c| (c.vertex, c.face));
        let mut edge_edge: Vec<EdgeEdge> = self
            .edge_edge
            .iter()
            .map(|c| EdgeEdge {
                a: c.a,
                b: c.b,
                distance: c.dist,
                s: c.s,
                t: c.t,
            })
            .collect();
        edge_edge.sort_unstable_by_key(|c| (c.a, c.b));
        edge_edge.dedup_by_key(|c| (c.a, c.b));
        Contacts {
            triangle_pairs,
            vertex_face,
            edge_edge,
        }
    }
}

impl Contacts {
    pub fn pair_keys(&self) -> Vec<(u32, u32)> {
        self.triangle_pairs.iter().map(|p| (p.a, p.b)).collect()
    }
    pub fn vf_keys(&self) -> Vec<(u32, u32)> {
        self.vertex_face
            .iter()
            .map(|c| (c.vertex, c.face))
            .collect()
    }
    pub fn ee_keys(&self) -> Vec<[u32; 4]> {
        self.edge_edge
            .iter()
            .map(|c| [c.a[0], c.a[1], c.b[0], c.b[1]])
            .collect()
    }
    /// A hash of the index sets (pairs with their adjacency, VF, EE), for comparing runs and
    /// adapters: equal sets give equal fingerprints.
    pub fn fingerprint(&self) -> String {
        use std::hash::{Hash, Hasher};
        let mut h = std::hash::DefaultHasher::new();
        self.triangle_pairs.hash(&mut h);
        self.vf_keys().hash(&mut h);
        self.ee_keys().hash(&mut h);
        format!("{:016x}", h.finish())
    }

    /// Same index sets (distances may differ in the last bits between GPU and CPU).
    pub fn same_sets(&self, other: &Contacts) -> bool {
        self.triangle_pairs == other.triangle_pairs
            && self.vf_keys() == other.vf_keys()
            && self.ee_keys() == other.ee_keys()
    }
}
