//! GPU buffers sized from the mesh (`sizes::BufferSizes`), allocated once and reused every frame.
//! Contact outputs grow (never shrink) when a frame overflows them.

use wgpu::util::DeviceExt;
use wgpu::{Buffer, BufferUsages as U};

use crate::sizes::BufferSizes;
use crate::stages::Res;

/// Where positions come from: our own buffer, or the engine's vertex buffer.
#[derive(Clone, Debug)]
pub struct PositionBuffer {
    pub buffer: Buffer,
    /// The bound range of `buffer` (an engine's buffer may be larger than a binding can be).
    pub binding_offset: u64,
    pub binding_size: u64,
    /// First position, in f32 words from the start of the bound range.
    pub offset_words: u32,
    /// Words between consecutive positions (3 for packed `[f32; 3]`, 4 for `vec4`, ...).
    pub stride_words: u32,
    /// True when selvedge allocated it (then `set_positions` may write it).
    pub owned: bool,
}

impl PositionBuffer {
    fn binding(&self) -> wgpu::BufferBinding<'_> {
        wgpu::BufferBinding {
            buffer: &self.buffer,
            offset: self.binding_offset,
            size: wgpu::BufferSize::new(self.binding_size),
        }
    }
}

pub struct Buffers {
    pub sizes: BufferSizes,
    pub params: Buffer,
    pub pass_table: Buffer,
    pub positions: PositionBuffer,
    /// End-of-step positions (CCD; a 16-byte stand-in without it).
    pub end_positions: PositionBuffer,
    pub triangles: Buffer,
    pub tri_edges: Buffer,
    pub vertex_owner: Buffer,
    pub edge_owner: Buffer,
    pub owned: Buffer,
    pub centroids: Buffer,
    /// Ping-pong sort layouts: level l reads keys[l % 2] and writes keys[(l + 1) % 2].
    pub keys: [Buffer; 2],
    /// `axis_split`'s three per-axis arrays, ping-pong like `keys`; its scan and block sums.
    pub axis_keys: [Buffer; 2],
    pub split_scan: Buffer,
    pub split_sums: Buffer,
    pub node_bounds: Buffer,
    pub node_axis: Buffer,
    pub node_range: Buffer,
    pub leaf_tri: Buffer,
    pub nodes: Buffer,
    /// The narrow phase's records, in canonical order once `canonical_order` has run.
    pub pairs: Buffer,
    pub vertex_face: Buffer,
    pub edge_edge: Buffer,
    /// `canonical_order`'s scratch: the records grouped by major key (each group unordered),
    /// which `rank` writes back over the three lists above in canonical order; pairs only
    /// when read back.
    pub pairs_sorted: Buffer,
    pub vertex_face_sorted: Buffer,
    pub edge_edge_sorted: Buffer,
    /// CCD impacts: `ccd` writes them, `canonical_order`'s `*_ccd` pass puts them in order.
    pub vertex_face_ccd: Buffer,
    pub edge_edge_ccd: Buffer,
    pub buckets: Buffer,
    pub block_sums: Buffer,
    pub counters: Buffer,
    pub args: Buffer,
}

fn storage(device: &wgpu::Device, label: &str, size: u64) -> Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: U::STORAGE | U::COPY_SRC | U::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Bytes of `data`, padded to `size`.
fn init(device: &wgpu::Device, label: &str, data: &[u8], size: u64, usage: U) -> Buffer {
    let mut bytes = data.to_vec();
    bytes.resize(size as usize, 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &bytes,
        usage,
    })
}

impl Buffers {
    pub fn new(
        device: &wgpu::Device,
        sizes: BufferSizes,
        positions: Option<PositionBuffer>,
        end_positions: Option<PositionBuffer>,
        triangles: &[u8],
        tri_edges: &[u8],
        pass_table: &[u8],
    ) -> Self {
        let s = sizes;
        let st = U::STORAGE | U::COPY_SRC | U::COPY_DST;
        let own = |label: &str, size: u64| PositionBuffer {
            buffer: storage(device, label, size),
            binding_offset: 0,
            binding_size: size,
            offset_words: 0,
            stride_words: 3,
            owned: true,
        };
        let positions = positions.unwrap_or_else(|| own("selvedge.positions", s.positions));
        let end_positions =
            end_positions.unwrap_or_else(|| own("selvedge.end_positions", s.end_positions));
        let [pairs, vertex_face, edge_edge, pairs_sorted, vertex_face_sorted, edge_edge_sorted, vertex_face_ccd, edge_edge_ccd] =
            Self::outputs(device, &s);
        Self {
            params: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("selvedge.params"),
                size: std::mem::size_of::<crate::types::Params>() as u64,
                usage: U::UNIFORM | U::COPY_DST,
                mapped_at_creation: false,
            }),
            pass_table: init(
                device,
                "selvedge.pass_table",
                pass_table,
                s.pass_table,
                U::UNIFORM | U::COPY_DST,
            ),
            positions,
            end_positions,
            triangles: init(device, "selvedge.triangles", triangles, s.triangles, st),
            tri_edges: init(device, "selvedge.tri_edges", tri_edges, s.tri_edges, st),
            vertex_owner: storage(device, "selvedge.vertex_owner", s.vertex_owner),
            edge_owner: storage(device, "selvedge.edge_owner", s.edge_owner),
            owned: storage(device, "selvedge.owned", s.owned),
            centroids: storage(device, "selvedge.centroids", s.centroids),
            keys: [
                storage(device, "selvedge.keys_a", s.keys),
                storage(device, "selvedge.keys_b", s.keys),
            ],
            axis_keys: [
                storage(device, "selvedge.axis_keys_a", s.axis_keys),
                storage(device, "selvedge.axis_keys_b", s.axis_keys),
            ],
            split_scan: storage(device, "selvedge.split_scan", s.split_scan),
            split_sums: storage(device, "selvedge.split_sums", s.split_sums),
            node_bounds: storage(device, "selvedge.node_bounds", s.node_bounds),
            node_axis: storage(device, "selvedge.node_axis", s.node_axis),
            node_range: storage(device, "selvedge.node_range", s.node_range),
            leaf_tri: storage(device, "selvedge.leaf_tri", s.leaf_tri),
            nodes: storage(device, "selvedge.nodes", s.nodes),
            pairs,
            vertex_face,
            edge_edge,
            pairs_sorted,
            vertex_face_sorted,
            edge_edge_sorted,
            vertex_face_ccd,
            edge_edge_ccd,
            buckets: storage(device, "selvedge.buckets", s.buckets),
            block_sums: storage(device, "selvedge.block_sums", s.block_sums),
            counters: storage(device, "selvedge.counters", s.counters),
            args: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("selvedge.args"),
                size: s.args,
                usage: U::STORAGE | U::INDIRECT,
                mapped_at_creation: false,
            }),
            sizes,
        }
    }

    fn outputs(device: &wgpu::Device, s: &BufferSizes) -> [Buffer; 8] {
        [
            storage(device, "selvedge.pairs", s.pairs),
            storage(device, "selvedge.vertex_face", s.vf),
            storage(device, "selvedge.edge_edge", s.ee),
            storage(device, "selvedge.pairs_sorted", s.pairs_sorted),
            storage(device, "selvedge.vertex_face_sorted", s.vf_sorted),
            storage(device, "selvedge.edge_edge_sorted", s.ee_sorted),
            storage(device, "selvedge.vertex_face_ccd", s.vf_ccd),
            storage(device, "selvedge.edge_edge_ccd", s.ee_ccd),
        ]
    }

    /// Replaces the contact outputs with larger ones (after an overflow).
    pub fn regrow_outputs(&mut self, device: &wgpu::Device, sizes: BufferSizes) {
        self.sizes = sizes;
        [
            self.pairs,
            self.vertex_face,
            self.edge_edge,
            self.pairs_sorted,
            self.vertex_face_sorted,
            self.edge_edge_sorted,
            self.vertex_face_ccd,
            self.edge_edge_ccd,
        ] = Self::outputs(device, &sizes);
    }

    /// The buffer a binding names; `parity` picks the ping-pong side for `Keys`/`NextKeys`.
    pub fn resolve(&self, res: Res, parity: usize) -> wgpu::BufferBinding<'_> {
        fn whole(buffer: &Buffer) -> wgpu::BufferBinding<'_> {
            wgpu::BufferBinding {
                buffer,
                offset: 0,
                size: None,
            }
        }
        match res {
            Res::Params => whole(&self.params),
            Res::PassTable => wgpu::BufferBinding {
                buffer: &self.pass_table,
                offset: 0,
                size: wgpu::BufferSize::new(std::mem::size_of::<crate::types::PassParams>() as u64),
            },
            Res::Positions => self.positions.binding(),
            Res::EndPositions => self.end_positions.binding(),
            Res::Triangles => whole(&self.triangles),
            Res::TriEdges => whole(&self.tri_edges),
            Res::VertexOwner => whole(&self.vertex_owner),
            Res::EdgeOwner => whole(&self.edge_owner),
            Res::Owned => whole(&self.owned),
            Res::Centroids => whole(&self.centroids),
            Res::Keys => whole(&self.keys[parity]),
            Res::NextKeys => whole(&self.keys[1 - parity]),
            Res::AxisKeys => whole(&self.axis_keys[parity]),
            Res::NextAxisKeys => whole(&self.axis_keys[1 - parity]),
            Res::SplitScan => whole(&self.split_scan),
            Res::SplitSums => whole(&self.split_sums),
            Res::NodeBounds => whole(&self.node_bounds),
            Res::NodeAxis => whole(&self.node_axis),
            Res::NodeRange => whole(&self.node_range),
            Res::LeafTri => whole(&self.leaf_tri),
            Res::Nodes => whole(&self.nodes),
            Res::Pairs => whole(&self.pairs),
            Res::VertexFace => whole(&self.vertex_face),
            Res::EdgeEdge => whole(&self.edge_edge),
            Res::PairsSorted => whole(&self.pairs_sorted),
            Res::VertexFaceSorted => whole(&self.vertex_face_sorted),
            Res::EdgeEdgeSorted => whole(&self.edge_edge_sorted),
            Res::VertexFaceCcd => whole(&self.vertex_face_ccd),
            Res::EdgeEdgeCcd => whole(&self.edge_edge_ccd),
            Res::Buckets => whole(&self.buckets),
            Res::BlockSums => whole(&self.block_sums),
            Res::Counters => whole(&self.counters),
            Res::Args => whole(&self.args),
            other => panic!("{other:?} is a cloth_object binding (detector::bind::bind_object)"),
        }
    }

    /// Bytes of GPU memory held (mesh-dependent and outputs).
    pub fn total_bytes(&self) -> u64 {
        self.sizes.mesh_bytes() + self.sizes.output_bytes()
    }
}
