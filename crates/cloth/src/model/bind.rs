//! The cloth's bind groups over the detector's outputs (self and cloth-object lists), remade
//! when the detector replaces them.

use selvedge::{Detector, ObstacleId};

use super::Cloth;
use crate::kernels::{bind, Kernels};
use crate::objects::ObjectLists;

/// Bind groups over the detector's outputs (remade when their generation changes).
pub(super) struct ContactGroups {
    pub generation: u64,
    pub vf: wgpu::BindGroup,
    pub ee: wgpu::BindGroup,
    pub cap_vf: u32,
    pub cap_ee: u32,
}

/// Bind groups of the cloth-object passes, and what their parameters need.
pub(super) struct ObjectGroups {
    pub vf: wgpu::BindGroup,
    pub fv: wgpu::BindGroup,
    pub ee: wgpu::BindGroup,
    pub capacities: [u32; 3],
    pub offset_words: u32,
    pub stride_words: u32,
}

impl Cloth {
    /// Makes the response read cloth-object contacts from `lists` (see [`ObjectLists`]) instead
    /// of the detector's; call again whenever those buffers are replaced.
    pub fn set_object_lists(&mut self, lists: ObjectLists<'_>) {
        let own = [
            &self.params,
            &self.positions,
            &self.prev,
            &self.accum,
            &self.triangles,
        ];
        self.objects = Some(object_groups(&self.device, &self.kernels, own, lists));
    }

    /// The detector's cloth-object lists and obstacle buffers, when it has an obstacle.
    pub(super) fn detector_lists(
        det: &Detector,
        id: Option<ObstacleId>,
    ) -> Option<ObjectLists<'_>> {
        let id = id?;
        let (out, ob) = (det.outputs(), det.obstacle_buffers(id));
        let c = out.capacities;
        Some(ObjectLists {
            counters: out.counters,
            vertex_face: out.cloth_object.vertex_face,
            face_vertex: out.cloth_object.face_vertex,
            edge_edge: out.cloth_object.edge_edge,
            capacities: [c.cloth_object_vf, c.cloth_object_fv, c.cloth_object_ee],
            positions: ob.positions,
            offset_words: ob.offset_words,
            stride_words: ob.stride_words,
            triangles: ob.triangles,
        })
    }

    /// Remakes the bind groups over the detector's outputs (after they were replaced).
    pub(super) fn rebind(&mut self) {
        self.contacts = Self::contact_groups(
            &self.device,
            &self.kernels,
            &self.detector,
            &self.params,
            &self.positions,
            &self.prev,
            &self.accum,
            &self.triangles,
        );
        if let Some(lists) = Self::detector_lists(&self.detector, self.obstacle) {
            let own = [
                &self.params,
                &self.positions,
                &self.prev,
                &self.accum,
                &self.triangles,
            ];
            self.objects = Some(object_groups(&self.device, &self.kernels, own, lists));
        }
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn contact_groups<'a>(
        device: &wgpu::Device,
        k: &Kernels,
        det: &'a Detector,
        params: &'a wgpu::Buffer,
        positions: &'a wgpu::Buffer,
        prev: &'a wgpu::Buffer,
        accum: &'a wgpu::Buffer,
        triangles: &'a wgpu::Buffer,
    ) -> ContactGroups {
        let out = det.outputs();
        let common = [
            (0, params),
            (1, positions),
            (2, prev),
            (3, out.counters),
            (4, accum),
        ];
        let with = |extra| entries(&common, extra);
        ContactGroups {
            generation: out.generation,
            vf: bind(
                device,
                &k.respond_vf,
                "cloth.respond_vf",
                &with(&[(5, out.vertex_face), (7, triangles)]),
            ),
            ee: bind(
                device,
                &k.respond_ee,
                "cloth.respond_ee",
                &with(&[(6, out.edge_edge)]),
            ),
            cap_vf: out.capacities.vertex_face,
            cap_ee: out.capacities.edge_edge,
        }
    }
}

/// The cloth-object passes' bind groups; `own`: params, positions, prev, accum, triangles.
pub(super) fn object_groups(
    device: &wgpu::Device,
    k: &Kernels,
    own: [&wgpu::Buffer; 5],
    lists: ObjectLists<'_>,
) -> ObjectGroups {
    let [params, positions, prev, accum, triangles] = own;
    let common = [
        (0, params),
        (1, positions),
        (2, prev),
        (3, lists.counters),
        (4, accum),
        (11, lists.positions),
    ];
    let with = |extra| entries(&common, extra);
    ObjectGroups {
        vf: bind(
            device,
            &k.respond_ovf,
            "cloth.respond_ovf",
            &with(&[(8, lists.vertex_face), (12, lists.triangles)]),
        ),
        fv: bind(
            device,
            &k.respond_ofv,
            "cloth.respond_ofv",
            &with(&[(9, lists.face_vertex), (7, triangles)]),
        ),
        ee: bind(
            device,
            &k.respond_oee,
            "cloth.respond_oee",
            &with(&[(10, lists.edge_edge)]),
        ),
        capacities: lists.capacities,
        offset_words: lists.offset_words,
        stride_words: lists.stride_words,
    }
}

/// `common` then `extra` bind group entries.
fn entries<'a>(
    common: &[(u32, &'a wgpu::Buffer)],
    extra: &[(u32, &'a wgpu::Buffer)],
) -> Vec<(u32, &'a wgpu::Buffer)> {
    common.iter().chain(extra).copied().collect()
}
