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

fn pair(p: [u32; 2]) -> TrianglePair {
    TrianglePair {
        a: p[0],
        b: p[1] & !ADJACENT_BIT,
        adjacent: p[1] & ADJACENT_BIT != 0,
    }
}

fn vertex_face(c: &GpuVertexFace) -> VertexFace {
    VertexFace {
        vertex: c.v,
        face: c.f,
        distance: c.dist,
        barycentric: c.bary,
    }
}

fn edge_edge(c: &GpuEdgeEdge) -> EdgeEdge {
    EdgeEdge {
        a: c.a,
        b: c.b,
        distance: c.dist,
        s: c.s,
        t: c.t,
    }
}

/// Records of type `T` packed in `bytes` (any alignment: a mapped GPU range), each read once.
fn records<T: bytemuck::Pod, U>(bytes: &[u8], f: impl Fn(T) -> U) -> Vec<U> {
    bytes
        .chunks_exact(std::mem::size_of::<T>())
        .map(|c| f(bytemuck::pod_read_unaligned(c)))
        .collect()
}

impl RawContacts {
    /// Pairs, vertex-face and edge-edge records as the GPU lays them out.
    pub fn from_gpu_bytes(bytes: [&[u8]; 3]) -> Self {
        Self {
            pairs: records(bytes[0], |p: [u32; 2]| p),
            vertex_face: records(bytes[1], |c: GpuVertexFace| c),
            edge_edge: records(bytes[2], |c: GpuEdgeEdge| c),
        }
    }

    /// How many records repeat an earlier one's indices (zero with R-triangle ownership: a
    /// duplicate is a bug, and the tests count them rather than hide them).
    pub fn duplicates(&self) -> usize {
        let c = self.clone().into_contacts();
        fn repeats<K: PartialEq>(keys: &[K]) -> usize {
            keys.windows(2).filter(|w| w[0] == w[1]).count()
        }
        repeats(&c.pair_keys()) + repeats(&c.vf_keys()) + repeats(&c.ee_keys())
    }

    /// Sorted into canonical order on the host (the CPU path's output; the GPU orders its own).
    /// Duplicates are kept: [`Contacts::is_canonical`] tells.
    pub fn into_contacts(self) -> Contacts {
        let mut c = Contacts {
            triangle_pairs: self.pairs.into_iter().map(pair).collect(),
            vertex_face: self.vertex_face.iter().map(vertex_face).collect(),
            edge_edge: self.edge_edge.iter().map(edge_edge).collect(),
        };
        c.sort();
        c
    }
}

impl Contacts {
    /// Lists already in canonical order on the GPU, converted as they are (no sort, no dedup).
    pub fn from_gpu_bytes(bytes: [&[u8]; 3]) -> Self {
        Self {
            triangle_pairs: records(bytes[0], pair),
            vertex_face: records(bytes[1], |c: GpuVertexFace| vertex_face(&c)),
            edge_edge: records(bytes[2], |c: GpuEdgeEdge| edge_edge(&c)),
        }
    }

    /// Sorts every list into canonical order on the host (duplicates kept).
    pub fn sort(&mut self) {
        self.triangle_pairs.sort_unstable_by_key(|p| (p.a, p.b));
        self.vertex_face
            .sort_unstable_by_key(|c| (c.vertex, c.face));
        self.edge_edge.sort_unstable_by_key(|c| (c.a, c.b));
    }

    /// Every list strictly ascending by its indices: sorted, and no record twice.
    pub fn is_canonical(&self) -> bool {
        fn ascending<K: Ord>(keys: &[K]) -> bool {
            keys.windows(2).all(|w| w[0] < w[1])
        }
        ascending(&self.pair_keys()) && ascending(&self.vf_keys()) && ascending(&self.ee_keys())
    }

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
