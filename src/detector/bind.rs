//! Every entry point with this detector's bind groups (one per ping-pong parity), and how it is
//! dispatched: a stage is called as `kernels.subdivide.dispatch(pass, parity, d)`.

use crate::buffers::Buffers;
use crate::pipelines::{Compiled, Pipelines};
use crate::sizes::Dispatch;
use crate::stages::{CcdKernels, Entry, Kernels, ObjectCcdKernels, ObjectKernels, Res};

use super::obstacle::ObjectBuffers;

pub(super) struct Bound {
    pipeline: wgpu::ComputePipeline,
    /// Bound for level parity 0 and 1 (the sort layouts swap between levels).
    groups: [wgpu::BindGroup; 2],
    /// Takes a pass-table slot as a dynamic offset.
    dynamic: bool,
}

impl Bound {
    fn bind(&self, pass: &mut wgpu::ComputePass<'_>, parity: usize, offset: u32) {
        pass.set_pipeline(&self.pipeline);
        let offsets = [offset];
        let offsets = if self.dynamic { &offsets[..] } else { &[] };
        pass.set_bind_group(0, &self.groups[parity], offsets);
    }

    pub fn dispatch(&self, pass: &mut wgpu::ComputePass<'_>, parity: usize, d: Dispatch) {
        self.bind(pass, parity, d.offset());
        pass.dispatch_workgroups(d.groups[0], d.groups[1], 1);
    }

    /// A dispatch whose grid the GPU wrote into `args` at byte `offset`.
    pub fn dispatch_indirect(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        args: &wgpu::Buffer,
        offset: u64,
    ) {
        self.bind(pass, 0, 0);
        pass.dispatch_workgroups_indirect(args, offset);
    }
}

fn whole(buffer: &wgpu::Buffer) -> wgpu::BufferBinding<'_> {
    wgpu::BufferBinding {
        buffer,
        offset: 0,
        size: None,
    }
}

/// The cloth's buffers, one obstacle's and its `ObjectParams` uniform.
pub(super) type Meshes<'a> = (&'a Buffers, &'a Buffers, &'a wgpu::Buffer);

/// Which cloth–object lists a bind group names as `ObjectVertexFace`, `ObjectFaceVertex` and
/// `ObjectEdgeEdge`.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Lists {
    Contacts,
    /// `cloth_object_order`'s pass over the impact lists (their records keep the keys in the
    /// contacts' words, see the shader).
    Impacts,
}

/// `cloth_object`'s bind groups for one obstacle: cloth resources from the cloth's buffers,
/// `Obstacle*` from the obstacle's, the shared lists from `object` (again after any of them is
/// replaced), the three record lists `lists`.
pub(super) fn bind_object(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    meshes: Meshes<'_>,
    object: &ObjectBuffers,
    lists: Lists,
) -> ObjectKernels<Bound> {
    let compiled = pipelines
        .object
        .as_ref()
        .expect("add_obstacle checks the stages");
    compiled.map(|k| bind_object_entry(device, k, meshes, object, lists))
}

/// `cloth_object_ccd`'s bind groups for one obstacle, as [`bind_object`].
pub(super) fn bind_object_ccd(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    meshes: Meshes<'_>,
    object: &ObjectBuffers,
) -> ObjectCcdKernels<Bound> {
    let compiled = pipelines
        .object_ccd
        .as_ref()
        .expect("a CCD detector with obstacles has both stage groups");
    compiled.map(|k| bind_object_entry(device, k, meshes, object, Lists::Contacts))
}

fn bind_object_entry(
    device: &wgpu::Device,
    k: &Compiled,
    (cloth, obstacle, uniform): Meshes<'_>,
    object: &ObjectBuffers,
    lists: Lists,
) -> Bound {
    let impacts = lists == Lists::Impacts;
    let resolve = |res: Res| match res {
        Res::ObjectVertexFace if impacts => whole(&object.vertex_face_ccd),
        Res::ObjectFaceVertex if impacts => whole(&object.face_vertex_ccd),
        Res::ObjectEdgeEdge if impacts => whole(&object.edge_edge_ccd),
        Res::ObjectParams => whole(uniform),
        Res::ObstacleNodes => obstacle.resolve(Res::Nodes, 0),
        Res::ObstacleTriangles => obstacle.resolve(Res::Triangles, 0),
        Res::ObstacleOwned => obstacle.resolve(Res::Owned, 0),
        Res::ObstaclePositions => obstacle.resolve(Res::Positions, 0),
        Res::ObstacleEndPositions => obstacle.resolve(Res::EndPositions, 0),
        Res::ObjectPairs => whole(&object.pairs),
        Res::ObjectArgs => whole(&object.args),
        Res::ObjectRanges => whole(&object.ranges),
        Res::ObjectVertexFace => whole(&object.vertex_face),
        Res::ObjectFaceVertex => whole(&object.face_vertex),
        Res::ObjectEdgeEdge => whole(&object.edge_edge),
        Res::ObjectVertexFaceSorted => whole(&object.vertex_face_sorted),
        Res::ObjectFaceVertexSorted => whole(&object.face_vertex_sorted),
        Res::ObjectEdgeEdgeSorted => whole(&object.edge_edge_sorted),
        Res::ObjectVertexFaceCcd => whole(&object.vertex_face_ccd),
        Res::ObjectFaceVertexCcd => whole(&object.face_vertex_ccd),
        Res::ObjectEdgeEdgeCcd => whole(&object.edge_edge_ccd),
        other => cloth.resolve(other, 0),
    };
    let group = make_group(device, k.entry, &k.layout, 0, resolve);
    Bound {
        pipeline: k.pipeline.clone(),
        groups: [group.clone(), group],
        dynamic: k.entry.dynamic(),
    }
}

fn make_group<'a>(
    device: &wgpu::Device,
    entry: &Entry,
    layout: &wgpu::BindGroupLayout,
    parity: usize,
    resolve: impl Fn(Res) -> wgpu::BufferBinding<'a>,
) -> wgpu::BindGroup {
    let entries: Vec<_> = entry
        .bindings
        .iter()
        .map(|b| wgpu::BindGroupEntry {
            binding: b.binding,
            resource: wgpu::BindingResource::Buffer(resolve(b.res)),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(&format!("{}.{parity}", entry.label())),
        layout,
        entries: &entries,
    })
}

/// Bind groups for every entry point over `buffers` (again after outputs are regrown).
pub(super) fn bind_all(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    buffers: &Buffers,
) -> Kernels<Bound> {
    bind_all_counting_into(device, pipelines, buffers, &buffers.counters)
}

/// As [`bind_all`], with `counters` for the counters: an obstacle's refit flags non-finite
/// positions in the cloth's counters, where the frame's check reads them.
pub(super) fn bind_all_counting_into(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    buffers: &Buffers,
    counters: &wgpu::Buffer,
) -> Kernels<Bound> {
    pipelines
        .kernels
        .map(|k| bind_entry(device, k, buffers, counters))
}

/// The CCD entry points' bind groups over `buffers` (again after outputs are regrown).
pub(super) fn bind_ccd(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    buffers: &Buffers,
) -> CcdKernels<Bound> {
    let compiled = pipelines
        .ccd
        .as_ref()
        .expect("Detector::new checks the stages");
    compiled.map(|k| bind_entry(device, k, buffers, &buffers.counters))
}

/// The swept refit alone over an obstacle's buffers (its counters: the cloth's).
pub(super) fn bind_refit_swept(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    buffers: &Buffers,
    counters: &wgpu::Buffer,
) -> Bound {
    let compiled = pipelines
        .ccd
        .as_ref()
        .expect("Detector::new checks the stages");
    bind_entry(device, &compiled.refit_swept, buffers, counters)
}

fn bind_entry(
    device: &wgpu::Device,
    k: &Compiled,
    buffers: &Buffers,
    counters: &wgpu::Buffer,
) -> Bound {
    let groups = std::array::from_fn(|parity| {
        make_group(device, k.entry, &k.layout, parity, |res| match res {
            Res::Counters => whole(counters),
            other => buffers.resolve(other, parity),
        })
    });
    Bound {
        pipeline: k.pipeline.clone(),
        groups,
        dynamic: k.entry.dynamic(),
    }
}
