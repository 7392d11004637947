//! Every entry point with this detector's bind groups (one per ping-pong parity), and how it is
//! dispatched: a stage is called as `kernels.subdivide.dispatch(pass, parity, d)`.

use crate::buffers::Buffers;
use crate::pipelines::Pipelines;
use crate::sizes::Dispatch;
use crate::stages::Kernels;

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

/// Bind groups for every entry point over `buffers` (again after outputs are regrown).
pub(super) fn bind_all(
    device: &wgpu::Device,
    pipelines: &Pipelines,
    buffers: &Buffers,
) -> Kernels<Bound> {
    pipelines.kernels.map(|k| {
        let label = k.entry.label();
        let groups = std::array::from_fn(|parity| {
            let entries: Vec<_> = k
                .entry
                .bindings
                .iter()
                .map(|b| wgpu::BindGroupEntry {
                    binding: b.binding,
                    resource: wgpu::BindingResource::Buffer(buffers.resolve(b.res, parity)),
                })
                .collect();
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(&format!("{label}.{parity}")),
                layout: &k.layout,
                entries: &entries,
            })
        });
        Bound {
            pipeline: k.pipeline.clone(),
            groups,
            dynamic: k.entry.dynamic(),
        }
    })
}
