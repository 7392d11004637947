//! [`ContactsView`]: a frame's records read in place from the mapped readback buffers, the
//! return of [`Detector::detect_view`].

use super::readback::{bytes_of, LISTS, RECORD_BYTES};
use super::Detector;
use crate::contacts::Contacts;
use crate::error::{Error, Result};
use crate::types::{
    GpuEdgeEdge, GpuEdgeEdgeCcd, GpuObstacleEdgeEdge, GpuObstacleEdgeEdgeCcd,
    GpuObstacleFaceVertex, GpuObstacleFaceVertexCcd, GpuObstacleVertexFace,
    GpuObstacleVertexFaceCcd, GpuVertexFace, GpuVertexFaceCcd,
};

/// The last frame's records as the GPU laid them out ([`crate::low_level::types`]), in
/// canonical order unless [`ContactsView::in_canonical_order`] says otherwise. Borrowing the
/// detector keeps its readback buffers mapped; dropping the view unmaps them.
pub struct ContactsView<'a> {
    det: &'a mut Detector,
    views: [Option<wgpu::BufferView>; LISTS],
    ordered: bool,
}

impl<'a> ContactsView<'a> {
    /// Checks each mapped range's alignment once, so the accessors cast without failing (a
    /// mapping is aligned far past a record's 4 bytes on every backend; if one were not, this
    /// is an error, never a panic or a silently empty list).
    pub(super) fn new(
        det: &'a mut Detector,
        views: [Option<wgpu::BufferView>; LISTS],
        ordered: bool,
    ) -> Result<Self> {
        if views
            .iter()
            .flatten()
            .any(|v| !v.as_ptr().cast::<u32>().is_aligned())
        {
            drop(views);
            det.unmap_staging();
            return Err(Error::Poll(
                "a mapped readback range is not 4-byte aligned".into(),
            ));
        }
        Ok(Self {
            det,
            views,
            ordered,
        })
    }

    fn list<T: bytemuck::Pod>(&self, i: usize) -> &[T] {
        match &self.views[i] {
            Some(v) => bytemuck::cast_slice(v),
            None => &[],
        }
    }

    /// Whether every list is in canonical order. False when the adapter cut the GPU ordering
    /// short: the lists are complete but unordered ([`ContactsView::to_contacts`] sorts).
    pub fn in_canonical_order(&self) -> bool {
        self.ordered
    }

    /// Triangle pairs `[a, b]`, `b` with [`ADJACENT_BIT`](crate::low_level::types::ADJACENT_BIT)
    /// set for pairs sharing a vertex (empty unless [`Config::read_pairs`](crate::Config::read_pairs)).
    pub fn pairs(&self) -> &[[u32; 2]] {
        self.list(0)
    }
    pub fn vertex_face(&self) -> &[GpuVertexFace] {
        self.list(1)
    }
    pub fn edge_edge(&self) -> &[GpuEdgeEdge] {
        self.list(2)
    }
    /// CCD impacts (empty without [`Config::ccd`](crate::Config::ccd)).
    pub fn vertex_face_ccd(&self) -> &[GpuVertexFaceCcd] {
        self.list(3)
    }
    pub fn edge_edge_ccd(&self) -> &[GpuEdgeEdgeCcd] {
        self.list(4)
    }
    /// Cloth–object contacts (empty without obstacles).
    pub fn cloth_object_vertex_face(&self) -> &[GpuObstacleVertexFace] {
        self.list(5)
    }
    pub fn cloth_object_face_vertex(&self) -> &[GpuObstacleFaceVertex] {
        self.list(6)
    }
    pub fn cloth_object_edge_edge(&self) -> &[GpuObstacleEdgeEdge] {
        self.list(7)
    }
    /// Cloth–object CCD impacts (empty without CCD or obstacles).
    pub fn cloth_object_vertex_face_ccd(&self) -> &[GpuObstacleVertexFaceCcd] {
        self.list(8)
    }
    pub fn cloth_object_face_vertex_ccd(&self) -> &[GpuObstacleFaceVertexCcd] {
        self.list(9)
    }
    pub fn cloth_object_edge_edge_ccd(&self) -> &[GpuObstacleEdgeEdgeCcd] {
        self.list(10)
    }

    /// The records as [`Detector::detect_into`] returns them, into `contacts` (sorted here
    /// when the GPU could not order them).
    pub fn fill(&self, contacts: &mut Contacts) {
        let bytes = self.views.each_ref().map(bytes_of);
        contacts.clear_for(std::array::from_fn(|i| {
            bytes[i].len() / RECORD_BYTES[i] as usize
        }));
        contacts.append_all_gpu_bytes(bytes);
        if !self.ordered {
            contacts.sort();
        }
    }

    /// [`ContactsView::fill`] into new lists.
    pub fn to_contacts(&self) -> Contacts {
        let mut c = Contacts::default();
        self.fill(&mut c);
        c
    }
}

impl Drop for ContactsView<'_> {
    fn drop(&mut self) {
        // The ranges first: a buffer with a live range cannot be unmapped.
        self.views = Default::default();
        self.det.unmap_staging();
    }
}
