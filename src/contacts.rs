//! Contact records as the caller reads them, in a canonical order.

use crate::types::{
    GpuEdgeEdge, GpuEdgeEdgeCcd, GpuObstacleEdgeEdge, GpuObstacleEdgeEdgeCcd,
    GpuObstacleFaceVertex, GpuObstacleFaceVertexCcd, GpuObstacleVertexFace,
    GpuObstacleVertexFaceCcd, GpuVertexFace, GpuVertexFaceCcd, ADJACENT_BIT,
};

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
    /// Closest point on `a` is `a[0] + s (a[1] - a[0])`; on `b`, `b[0] + t (b[1] - b[0])`.
    pub s: f32,
    pub t: f32,
}

/// Cloth vertex `vertex` within h of face `face` of obstacle `obstacle`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleVertexFace {
    pub vertex: u32,
    pub obstacle: u32,
    pub face: u32,
    pub distance: f32,
    /// Weights of the obstacle face's vertices at the closest point.
    pub barycentric: [f32; 3],
}

/// Obstacle vertex `vertex` (of obstacle `obstacle`) within h of cloth face `face`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleFaceVertex {
    pub face: u32,
    pub obstacle: u32,
    pub vertex: u32,
    pub distance: f32,
    /// Weights of the cloth face's vertices at the closest point.
    pub barycentric: [f32; 3],
}

/// Cloth edge `a` and edge `b` of obstacle `obstacle` within h, each (low, high).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleEdgeEdge {
    pub a: [u32; 2],
    pub obstacle: u32,
    pub b: [u32; 2],
    pub distance: f32,
    /// Closest point on `a` is `a[0] + s (a[1] - a[0])`; on `b`, `b[0] + t (b[1] - b[0])`.
    pub s: f32,
    pub t: f32,
}

/// Cloth vertex `vertex` that may come within h of face `face` of obstacle `obstacle` during
/// the step (CCD): `t` in [0, 1] is never after the earliest such time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleVertexFaceCcd {
    pub vertex: u32,
    pub obstacle: u32,
    pub face: u32,
    pub t: f32,
    /// Weights of the obstacle face's vertices at the closest point at time t.
    pub barycentric: [f32; 3],
}

/// Obstacle vertex `vertex` that may come within h of cloth face `face` during the step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleFaceVertexCcd {
    pub face: u32,
    pub obstacle: u32,
    pub vertex: u32,
    pub t: f32,
    /// Weights of the cloth face's vertices at the closest point at time t.
    pub barycentric: [f32; 3],
}

/// Cloth edge `a` and edge `b` of obstacle `obstacle`, each (low, high), that may come within
/// h during the step; closest points at parameters `s` (on a) and `u` (on b) at time t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleEdgeEdgeCcd {
    pub a: [u32; 2],
    pub obstacle: u32,
    pub b: [u32; 2],
    pub t: f32,
    pub s: f32,
    pub u: f32,
}

/// Cloth–object contacts, each list sorted by its indices ((vertex, obstacle, face),
/// (face, obstacle, vertex), (a, obstacle, b)), without duplicates; with
/// [`Config::ccd`](crate::Config::ccd) the continuous impacts too, keyed and sorted the same way.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClothObjectContacts {
    pub vertex_face: Vec<ObstacleVertexFace>,
    pub face_vertex: Vec<ObstacleFaceVertex>,
    pub edge_edge: Vec<ObstacleEdgeEdge>,
    pub vertex_face_ccd: Vec<ObstacleVertexFaceCcd>,
    pub face_vertex_ccd: Vec<ObstacleFaceVertexCcd>,
    pub edge_edge_ccd: Vec<ObstacleEdgeEdgeCcd>,
}

impl ClothObjectContacts {
    /// Records as the GPU lays them out, converted as they are (no sort, no dedup).
    pub fn from_gpu_bytes(bytes: [&[u8]; 3]) -> Self {
        let mut c = Self::default();
        c.fill_from_gpu_bytes(bytes);
        c
    }

    /// [`Self::from_gpu_bytes`] into these lists, reusing their allocations (the CCD lists
    /// are left as they are).
    pub fn fill_from_gpu_bytes(&mut self, bytes: [&[u8]; 3]) {
        self.vertex_face.clear();
        self.face_vertex.clear();
        self.edge_edge.clear();
        self.append_gpu_bytes(bytes);
    }

    pub(crate) fn append_gpu_bytes(&mut self, bytes: [&[u8]; 3]) {
        records_into(
            bytes[0],
            &mut self.vertex_face,
            |c: GpuObstacleVertexFace| ObstacleVertexFace {
                vertex: c.v,
                obstacle: c.obstacle,
                face: c.f,
                distance: c.dist,
                barycentric: c.bary,
            },
        );
        records_into(
            bytes[1],
            &mut self.face_vertex,
            |c: GpuObstacleFaceVertex| ObstacleFaceVertex {
                face: c.f,
                obstacle: c.obstacle,
                vertex: c.v,
                distance: c.dist,
                barycentric: c.bary,
            },
        );
        records_into(bytes[2], &mut self.edge_edge, |c: GpuObstacleEdgeEdge| {
            ObstacleEdgeEdge {
                a: c.a,
                obstacle: c.obstacle,
                b: c.b,
                distance: c.dist,
                s: c.s,
                t: c.t,
            }
        });
    }

    /// The continuous impacts from the GPU's records (vertex–face, face–vertex, edge–edge),
    /// converted as they are (no sort, no dedup; `cloth_object_order` ordered them), reusing
    /// the lists' allocations.
    pub fn fill_ccd_from_gpu_bytes(&mut self, bytes: [&[u8]; 3]) {
        self.vertex_face_ccd.clear();
        self.face_vertex_ccd.clear();
        self.edge_edge_ccd.clear();
        self.append_ccd_gpu_bytes(bytes);
    }

    pub(crate) fn append_ccd_gpu_bytes(&mut self, bytes: [&[u8]; 3]) {
        records_into(
            bytes[0],
            &mut self.vertex_face_ccd,
            |c: GpuObstacleVertexFaceCcd| ObstacleVertexFaceCcd {
                vertex: c.v,
                obstacle: c.obstacle,
                face: c.f,
                t: c.t,
                barycentric: c.bary,
            },
        );
        records_into(
            bytes[1],
            &mut self.face_vertex_ccd,
            |c: GpuObstacleFaceVertexCcd| ObstacleFaceVertexCcd {
                face: c.f,
                obstacle: c.obstacle,
                vertex: c.v,
                t: c.t,
                barycentric: c.bary,
            },
        );
        records_into(
            bytes[2],
            &mut self.edge_edge_ccd,
            |c: GpuObstacleEdgeEdgeCcd| ObstacleEdgeEdgeCcd {
                a: c.a,
                obstacle: c.obstacle,
                b: c.b,
                t: c.t,
                s: c.s,
                u: c.u,
            },
        );
    }

    /// Sorts every list into canonical order (duplicates kept).
    pub fn sort(&mut self) {
        self.vertex_face
            .sort_unstable_by_key(|c| (c.vertex, c.obstacle, c.face));
        self.face_vertex
            .sort_unstable_by_key(|c| (c.face, c.obstacle, c.vertex));
        self.edge_edge
            .sort_unstable_by_key(|c| (c.a, c.obstacle, c.b));
        self.sort_ccd();
    }

    fn sort_ccd(&mut self) {
        self.vertex_face_ccd
            .sort_unstable_by_key(|c| (c.vertex, c.obstacle, c.face));
        self.face_vertex_ccd
            .sort_unstable_by_key(|c| (c.face, c.obstacle, c.vertex));
        self.edge_edge_ccd
            .sort_unstable_by_key(|c| (c.a, c.obstacle, c.b));
    }

    /// No contacts and no impacts.
    pub fn is_empty(&self) -> bool {
        self.len() == 0 && self.ccd_len() == 0
    }

    /// Contacts within h (the three proximity lists).
    pub fn len(&self) -> usize {
        self.vertex_face.len() + self.face_vertex.len() + self.edge_edge.len()
    }

    /// Continuous impacts (the three CCD lists).
    pub fn ccd_len(&self) -> usize {
        self.vertex_face_ccd.len() + self.face_vertex_ccd.len() + self.edge_edge_ccd.len()
    }

    /// `[cloth vertex, obstacle, obstacle face]` per vertex–face impact.
    pub fn vf_ccd_keys(&self) -> Vec<[u32; 3]> {
        self.vertex_face_ccd
            .iter()
            .map(|c| [c.vertex, c.obstacle, c.face])
            .collect()
    }
    /// `[cloth face, obstacle, obstacle vertex]` per face–vertex impact.
    pub fn fv_ccd_keys(&self) -> Vec<[u32; 3]> {
        self.face_vertex_ccd
            .iter()
            .map(|c| [c.face, c.obstacle, c.vertex])
            .collect()
    }
    /// `[a0, a1, obstacle, b0, b1]` per edge–edge impact.
    pub fn ee_ccd_keys(&self) -> Vec<[u32; 5]> {
        self.edge_edge_ccd
            .iter()
            .map(|c| [c.a[0], c.a[1], c.obstacle, c.b[0], c.b[1]])
            .collect()
    }

    /// `[cloth vertex, obstacle, obstacle face]` per vertex–face contact.
    pub fn vf_keys(&self) -> Vec<[u32; 3]> {
        self.vertex_face
            .iter()
            .map(|c| [c.vertex, c.obstacle, c.face])
            .collect()
    }
    /// `[cloth face, obstacle, obstacle vertex]` per face–vertex contact.
    pub fn fv_keys(&self) -> Vec<[u32; 3]> {
        self.face_vertex
            .iter()
            .map(|c| [c.face, c.obstacle, c.vertex])
            .collect()
    }
    /// `[a0, a1, obstacle, b0, b1]` per edge–edge contact.
    pub fn ee_keys(&self) -> Vec<[u32; 5]> {
        self.edge_edge
            .iter()
            .map(|c| [c.a[0], c.a[1], c.obstacle, c.b[0], c.b[1]])
            .collect()
    }

    /// Every list strictly ascending: sorted, and no record twice.
    pub fn is_canonical(&self) -> bool {
        fn ascending<K: Ord>(keys: &[K]) -> bool {
            keys.windows(2).all(|w| w[0] < w[1])
        }
        ascending(&self.vf_keys())
            && ascending(&self.fv_keys())
            && ascending(&self.ee_keys())
            && ascending(&self.vf_ccd_keys())
            && ascending(&self.fv_ccd_keys())
            && ascending(&self.ee_ccd_keys())
    }

    /// Same index sets (distances may differ in the last bits between GPU and CPU).
    pub fn same_sets(&self, other: &Self) -> bool {
        self.vf_keys() == other.vf_keys()
            && self.fv_keys() == other.fv_keys()
            && self.ee_keys() == other.ee_keys()
            && self.vf_ccd_keys() == other.vf_ccd_keys()
            && self.fv_ccd_keys() == other.fv_ccd_keys()
            && self.ee_ccd_keys() == other.ee_ccd_keys()
    }
}

/// A vertex that may come within h of a face it is not part of during the step (CCD): `t` in
/// [0, 1] is never after the earliest such time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexFaceCcd {
    pub vertex: u32,
    pub face: u32,
    pub t: f32,
    /// Weights of the face's vertices at the closest point at time t.
    pub barycentric: [f32; 3],
}

/// Two edges sharing no vertex that may come within h of each other during the step (CCD);
/// edges as in [`EdgeEdge`], `s`/`u` the closest-point parameters at time t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeEdgeCcd {
    pub a: [u32; 2],
    pub b: [u32; 2],
    pub t: f32,
    pub s: f32,
    pub u: f32,
}

/// Contacts of one frame, sorted ascending by indices, without duplicates. With CCD the
/// proximity lists are those at the start of the step and the `_ccd` lists the impacts over it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Contacts {
    pub triangle_pairs: Vec<TrianglePair>,
    pub vertex_face: Vec<VertexFace>,
    pub edge_edge: Vec<EdgeEdge>,
    pub vertex_face_ccd: Vec<VertexFaceCcd>,
    pub edge_edge_ccd: Vec<EdgeEdgeCcd>,
    /// Contacts between the cloth and the detector's obstacles (empty without obstacles).
    pub cloth_object: ClothObjectContacts,
}

/// Records as the pipeline wrote them (any order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawContacts {
    pub pairs: Vec<[u32; 2]>,
    pub vertex_face: Vec<GpuVertexFace>,
    pub edge_edge: Vec<GpuEdgeEdge>,
    pub vertex_face_ccd: Vec<GpuVertexFaceCcd>,
    pub edge_edge_ccd: Vec<GpuEdgeEdgeCcd>,
}

/// Bytes of each list as the GPU lays it out: pairs, vertex-face, edge-edge and the two CCD
/// lists.
pub type ListBytes<'a> = [&'a [u8]; 5];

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

fn vertex_face_ccd(c: GpuVertexFaceCcd) -> VertexFaceCcd {
    VertexFaceCcd {
        vertex: c.v,
        face: c.f,
        t: c.t,
        barycentric: c.bary,
    }
}

fn edge_edge_ccd(c: GpuEdgeEdgeCcd) -> EdgeEdgeCcd {
    EdgeEdgeCcd {
        a: c.a,
        b: c.b,
        t: c.t,
        s: c.s,
        u: c.u,
    }
}

/// Records of type `T` packed in `bytes` (any alignment: a mapped GPU range), each read once.
fn records<T: bytemuck::Pod, U: Copy + Send>(bytes: &[u8], f: impl Fn(T) -> U + Sync) -> Vec<U> {
    let mut out = Vec::new();
    records_into(bytes, &mut out, f);
    out
}

/// Lists at least twice this long are converted in chunks of at least this on rayon's threads (with the
/// `parallel` feature, natively): one thread converts ~7 GB/s, far below what the host's
/// memory and the PCIe copy deliver, and millions of records cost tens of ms on one core.
#[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
const PARALLEL_CHUNK: usize = 8192;

/// [`records`] appended to `out`, in its spare room: a list cleared and refilled every frame
/// touches no fresh pages (at millions of records, the page faults of a new allocation cost
/// more than the copy), and a readback in chunks appends each chunk in order.
fn records_into<T: bytemuck::Pod, U: Copy + Send>(
    bytes: &[u8],
    out: &mut Vec<U>,
    f: impl Fn(T) -> U + Sync,
) {
    let size = std::mem::size_of::<T>();
    let convert = |c: &[u8]| f(bytemuck::pod_read_unaligned(c));
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    if bytes.len() >= 2 * PARALLEL_CHUNK * size {
        use rayon::prelude::*;
        // Written in place past the list's end, in parallel (a fresh list's page faults too).
        out.par_extend(
            bytes
                .par_chunks_exact(size)
                .with_min_len(PARALLEL_CHUNK)
                .map(convert),
        );
        return;
    }
    out.extend(bytes.chunks_exact(size).map(convert));
}

impl RawContacts {
    /// Every list's records as the GPU lays them out.
    pub fn from_gpu_bytes(bytes: ListBytes<'_>) -> Self {
        Self {
            pairs: records(bytes[0], |p: [u32; 2]| p),
            vertex_face: records(bytes[1], |c: GpuVertexFace| c),
            edge_edge: records(bytes[2], |c: GpuEdgeEdge| c),
            vertex_face_ccd: records(bytes[3], |c: GpuVertexFaceCcd| c),
            edge_edge_ccd: records(bytes[4], |c: GpuEdgeEdgeCcd| c),
        }
    }

    /// How many records repeat an earlier one's indices (zero with R-triangle ownership: a
    /// duplicate is a bug, and the tests count them rather than hide them).
    pub fn duplicates(&self) -> usize {
        let c = self.clone().into_contacts();
        fn repeats<K: PartialEq>(keys: &[K]) -> usize {
            keys.windows(2).filter(|w| w[0] == w[1]).count()
        }
        repeats(&c.pair_keys())
            + repeats(&c.vf_keys())
            + repeats(&c.ee_keys())
            + repeats(&c.vf_ccd_keys())
            + repeats(&c.ee_ccd_keys())
    }

    /// Sorted into canonical order on the host (the CPU path's output; the GPU orders its own).
    /// Duplicates are kept: [`Contacts::is_canonical`] tells.
    pub fn into_contacts(self) -> Contacts {
        let mut c = Contacts {
            triangle_pairs: self.pairs.into_iter().map(pair).collect(),
            vertex_face: self.vertex_face.iter().map(vertex_face).collect(),
            edge_edge: self.edge_edge.iter().map(edge_edge).collect(),
            vertex_face_ccd: self
                .vertex_face_ccd
                .into_iter()
                .map(vertex_face_ccd)
                .collect(),
            edge_edge_ccd: self.edge_edge_ccd.into_iter().map(edge_edge_ccd).collect(),
            ..Default::default()
        };
        c.sort();
        c
    }
}

impl Contacts {
    /// Every list's records in readback order (the five self lists, the cloth–object lists,
    /// then their CCD lists), converted as they are, appended to the lists.
    pub(crate) fn append_all_gpu_bytes(&mut self, b: [&[u8]; 11]) {
        self.append_gpu_bytes([b[0], b[1], b[2], b[3], b[4]]);
        self.cloth_object.append_gpu_bytes([b[5], b[6], b[7]]);
        self.cloth_object.append_ccd_gpu_bytes([b[8], b[9], b[10]]);
    }

    /// Empties every list and makes room for `lens` records each (readback order, as
    /// [`Contacts::append_all_gpu_bytes`]): chunks appended after it never reallocate a list.
    pub(crate) fn clear_for(&mut self, lens: [usize; 11]) {
        fn room<T>(v: &mut Vec<T>, n: usize) {
            v.clear();
            v.reserve(n);
        }
        let o = &mut self.cloth_object;
        room(&mut self.triangle_pairs, lens[0]);
        room(&mut self.vertex_face, lens[1]);
        room(&mut self.edge_edge, lens[2]);
        room(&mut self.vertex_face_ccd, lens[3]);
        room(&mut self.edge_edge_ccd, lens[4]);
        room(&mut o.vertex_face, lens[5]);
        room(&mut o.face_vertex, lens[6]);
        room(&mut o.edge_edge, lens[7]);
        room(&mut o.vertex_face_ccd, lens[8]);
        room(&mut o.face_vertex_ccd, lens[9]);
        room(&mut o.edge_edge_ccd, lens[10]);
    }
}

impl Contacts {
    /// Lists already in canonical order on the GPU, converted as they are (no sort, no dedup).
    pub fn from_gpu_bytes(bytes: ListBytes<'_>) -> Self {
        let mut c = Self::default();
        c.fill_from_gpu_bytes(bytes);
        c
    }

    /// [`Self::from_gpu_bytes`] into these lists, reusing their allocations (`cloth_object` is
    /// left as it is).
    pub fn fill_from_gpu_bytes(&mut self, bytes: ListBytes<'_>) {
        self.triangle_pairs.clear();
        self.vertex_face.clear();
        self.edge_edge.clear();
        self.vertex_face_ccd.clear();
        self.edge_edge_ccd.clear();
        self.append_gpu_bytes(bytes);
    }

    pub(crate) fn append_gpu_bytes(&mut self, bytes: ListBytes<'_>) {
        records_into(bytes[0], &mut self.triangle_pairs, pair);
        records_into(bytes[1], &mut self.vertex_face, |c: GpuVertexFace| {
            vertex_face(&c)
        });
        records_into(bytes[2], &mut self.edge_edge, |c: GpuEdgeEdge| {
            edge_edge(&c)
        });
        records_into(bytes[3], &mut self.vertex_face_ccd, vertex_face_ccd);
        records_into(bytes[4], &mut self.edge_edge_ccd, edge_edge_ccd);
    }

    /// Sorts every list into canonical order on the host (duplicates kept).
    pub fn sort(&mut self) {
        self.triangle_pairs.sort_unstable_by_key(|p| (p.a, p.b));
        self.vertex_face
            .sort_unstable_by_key(|c| (c.vertex, c.face));
        self.edge_edge.sort_unstable_by_key(|c| (c.a, c.b));
        self.vertex_face_ccd
            .sort_unstable_by_key(|c| (c.vertex, c.face));
        self.edge_edge_ccd.sort_unstable_by_key(|c| (c.a, c.b));
        self.cloth_object.sort();
    }

    /// Every list strictly ascending by its indices: sorted, and no record twice.
    pub fn is_canonical(&self) -> bool {
        fn ascending<K: Ord>(keys: &[K]) -> bool {
            keys.windows(2).all(|w| w[0] < w[1])
        }
        ascending(&self.pair_keys())
            && ascending(&self.vf_keys())
            && ascending(&self.ee_keys())
            && ascending(&self.vf_ccd_keys())
            && ascending(&self.ee_ccd_keys())
            && self.cloth_object.is_canonical()
    }

    pub fn vf_ccd_keys(&self) -> Vec<(u32, u32)> {
        self.vertex_face_ccd
            .iter()
            .map(|c| (c.vertex, c.face))
            .collect()
    }
    pub fn ee_ccd_keys(&self) -> Vec<[u32; 4]> {
        self.edge_edge_ccd
            .iter()
            .map(|c| [c.a[0], c.a[1], c.b[0], c.b[1]])
            .collect()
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
        // Without CCD lists, the fingerprint of the proximity lists alone (as before CCD).
        if !(self.vertex_face_ccd.is_empty() && self.edge_edge_ccd.is_empty()) {
            self.vf_ccd_keys().hash(&mut h);
            self.ee_ccd_keys().hash(&mut h);
        }
        // Only when present, so fingerprints without obstacles are what they were.
        if !self.cloth_object.is_empty() {
            let o = &self.cloth_object;
            (o.vf_keys(), o.fv_keys(), o.ee_keys()).hash(&mut h);
            if o.ccd_len() > 0 {
                (o.vf_ccd_keys(), o.fv_ccd_keys(), o.ee_ccd_keys()).hash(&mut h);
            }
        }
        format!("{:016x}", h.finish())
    }

    /// Same index sets (distances may differ in the last bits between GPU and CPU).
    pub fn same_sets(&self, other: &Contacts) -> bool {
        self.triangle_pairs == other.triangle_pairs
            && self.vf_keys() == other.vf_keys()
            && self.ee_keys() == other.ee_keys()
            && self.vf_ccd_keys() == other.vf_ccd_keys()
            && self.ee_ccd_keys() == other.ee_ccd_keys()
            && self.cloth_object.same_sets(&other.cloth_object)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records with distinct fields, packed one byte past an aligned start (a mapped range
    /// promises no alignment).
    fn packed<T: bytemuck::Pod>(records: &[T]) -> Vec<u8> {
        let mut bytes = vec![0u8];
        bytes.extend_from_slice(bytemuck::cast_slice(records));
        bytes
    }

    #[test]
    fn long_lists_convert_record_for_record_whatever_the_list_held() {
        // Past the parallel threshold, not a multiple of a chunk.
        let n = 9 * 8192 + 7;
        let vf: Vec<GpuVertexFace> = (0..n as u32)
            .map(|i| GpuVertexFace {
                v: i,
                f: i ^ 0x5555,
                dist: i as f32 * 0.5,
                bary: [i as f32, 1.0, 2.0],
            })
            .collect();
        let ee: Vec<GpuEdgeEdge> = (0..n as u32)
            .map(|i| GpuEdgeEdge {
                a: [i, i + 1],
                b: [i + 7, i + 9],
                dist: i as f32,
                s: 0.25,
                t: i as f32 * 2.0,
                edge: i,
            })
            .collect();
        let (vb, eb) = (packed(&vf), packed(&ee));
        let empty: &[u8] = &[];
        let want_vf: Vec<VertexFace> = vf.iter().map(vertex_face).collect();
        let want_ee: Vec<EdgeEdge> = ee.iter().map(edge_edge).collect();
        // Held nothing, more than n (stale tail) and fewer than n.
        for held in [0, n + 1000, n / 3] {
            let mut c = Contacts {
                vertex_face: vec![want_vf[n - 1]; held],
                edge_edge: vec![want_ee[0]; held],
                ..Default::default()
            };
            c.fill_from_gpu_bytes([empty, &vb[1..], &eb[1..], empty, empty]);
            assert_eq!(c.vertex_face, want_vf, "held {held}");
            assert_eq!(c.edge_edge, want_ee, "held {held}");
        }
    }
}
