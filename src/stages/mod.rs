//! One module per GPU stage. Each owns its WGSL ([`Shader`]) and its entry points ([`Entry`]:
//! function, workgroup size, and the positional binding list that the bind group layout, the
//! bind groups and the shader-contract test are all made from). [`KERNELS`], [`CCD_KERNELS`],
//! [`OBJECT_KERNELS`] and [`OBJECT_CCD_KERNELS`] list every entry point; `Detector::record_*`
//! orders them. Stage modules never call each other.

pub mod axis_split;
pub mod bitonic_sort;
pub mod canonical_order;
pub mod ccd;
pub mod centroid_aabb;
pub mod cloth_object;
pub mod cloth_object_ccd;
pub mod cloth_object_order;
pub mod longest_axis;
pub mod narrow_phase;
pub mod r_triangle;
pub mod radix_sort;
pub mod refit;
pub mod subdivide;
pub mod subtree;
pub mod traverse;

use crate::shaders::Shader;

/// The buffers a binding can name (resolved by `buffers::Buffers::resolve`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Res {
    Params,
    /// The per-dispatch table, bound with a dynamic offset.
    PassTable,
    Positions,
    /// End-of-step positions (CCD); the start positions when CCD is off.
    EndPositions,
    Triangles,
    TriEdges,
    VertexOwner,
    EdgeOwner,
    Owned,
    Centroids,
    /// This level's sort layout (ping-pong by level parity).
    Keys,
    /// The next level's.
    NextKeys,
    /// `axis_split`'s three per-axis sorted arrays (ping-pong by level parity, and by pass
    /// parity in `radix_sort`, which sorts them).
    AxisKeys,
    NextAxisKeys,
    /// `axis_split`'s per-slot left counts (flag in bit 31) and their block sums; before
    /// them, `radix_sort`'s tile histograms.
    SplitScan,
    SplitSums,
    NodeBounds,
    NodeAxis,
    NodeRange,
    LeafTri,
    Nodes,
    Pairs,
    VertexFace,
    EdgeEdge,
    PairsSorted,
    VertexFaceSorted,
    EdgeEdgeSorted,
    VertexFaceCcd,
    EdgeEdgeCcd,
    Buckets,
    BlockSums,
    Counters,
    Args,
    /// `cloth_object`'s: one obstacle's uniform and tree, and the lists shared by all obstacles.
    ObjectParams,
    ObstacleNodes,
    ObstacleTriangles,
    ObstacleOwned,
    ObstaclePositions,
    /// One obstacle's end-of-step positions (its positions when it has none).
    ObstacleEndPositions,
    ObjectPairs,
    ObjectArgs,
    ObjectRanges,
    ObjectVertexFace,
    ObjectFaceVertex,
    ObjectEdgeEdge,
    /// `cloth_object_order`'s outputs: the same lists in canonical order.
    ObjectVertexFaceSorted,
    ObjectFaceVertexSorted,
    ObjectEdgeEdgeSorted,
    /// `cloth_object_ccd`'s impact lists.
    ObjectVertexFaceCcd,
    ObjectFaceVertexCcd,
    ObjectEdgeEdgeCcd,
}

/// How a binding is accessed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Uniform,
    UniformDynamic,
    Read,
    ReadWrite,
}

#[derive(Clone, Copy, Debug)]
pub struct Binding {
    pub binding: u32,
    pub res: Res,
    pub access: Access,
}

pub const fn b(binding: u32, res: Res, access: Access) -> Binding {
    Binding {
        binding,
        res,
        access,
    }
}

/// One entry point of a stage and what it binds (group 0).
#[derive(Debug)]
pub struct Entry {
    pub shader: &'static Shader,
    /// WGSL function name.
    pub function: &'static str,
    pub workgroup_size: u32,
    pub bindings: &'static [Binding],
}

impl Entry {
    /// `selvedge.<stage>.<function>`: the label of its pipeline and bind groups.
    pub fn label(&self) -> String {
        format!("selvedge.{}.{}", self.shader.name, self.function)
    }

    /// Whether it takes a per-dispatch slot of the pass table (a dynamic offset).
    pub fn dynamic(&self) -> bool {
        self.bindings
            .iter()
            .any(|b| b.access == Access::UniformDynamic)
    }
}

/// Declares a table with one value per entry point (vello's `FullShaders`), its fields in
/// pipeline order, with `iter` (every value, in that order) and `map` (the same table with `f`
/// applied to every value).
macro_rules! entry_table {
    ($(#[$meta:meta])* $name:ident { $($(#[$fmeta:meta])* $field:ident,)* }) => {
        $(#[$meta])*
        #[derive(Clone, Debug)]
        pub struct $name<T> {
            $($(#[$fmeta])* pub $field: T,)*
        }

        impl<T> $name<T> {
            /// Every value, in pipeline order.
            pub fn iter(&self) -> impl Iterator<Item = &T> {
                [$(&self.$field),*].into_iter()
            }

            /// The same table with `f` applied to every value.
            pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> $name<U> {
                $name {
                    $($field: f(&self.$field),)*
                }
            }
        }
    };
}

entry_table! {
    /// The self-collision entry points: the entries themselves ([`KERNELS`]), their compiled
    /// pipelines, or a detector's bind groups.
    Kernels {
        centroids,
        r_triangle_claim,
        r_triangle_mark,
        bounds,
        longest_axis,
        sort_local,
        merge_global,
        radix_count,
        radix_scatter,
        split_flags,
        split_scatter,
        subdivide,
        subtree,
        /// `subtree` after `axis_split`.
        subtree_axes,
        refit,
        traverse,
        /// `traverse` four nodes an iteration ([`crate::Schedule::traverse_wide_max_triangles`]).
        traverse_wide,
        narrow_prepare,
        narrow_phase,
        order_prepare,
        order_count,
        scan_blocks,
        scan_sums,
        scan_add,
        order_scatter,
        order_rank,
        /// In place of the ordering, with `Config::order_on_gpu` off.
        mark_unordered,
    }
}

entry_table! {
    /// The continuous entry points ([`crate::Config::ccd`]): the swept refit, the `ccd` tests,
    /// and `canonical_order` again over the impact lists. Apart from [`Kernels`] so that a
    /// detector without CCD binds none, and [`crate::Pipelines::with`] can leave them uncompiled.
    CcdKernels {
        /// `refit` over the step's start and end positions (swept boxes).
        refit_swept,
        ccd,
        order_prepare,
        order_count,
        order_scatter,
        order_rank,
    }
}

/// Every CCD entry point.
pub const CCD_KERNELS: CcdKernels<&'static Entry> = CcdKernels {
    refit_swept: &refit::CHUNK_SWEPT,
    ccd: &ccd::MAIN,
    order_prepare: &canonical_order::PREPARE_CCD,
    order_count: &canonical_order::COUNT_CCD,
    order_scatter: &canonical_order::SCATTER_CCD,
    order_rank: &canonical_order::RANK_CCD,
};

entry_table! {
    /// The two-mesh entry points (`cloth_object`), bound once per obstacle over the cloth's and
    /// that obstacle's buffers. Apart from [`Kernels`] so that a detector without obstacles binds
    /// none.
    ObjectKernels {
        traverse,
        prepare,
        narrow_phase,
        /// `cloth_object_order` (dispatched once per frame, with obstacle 0's bind groups).
        order_prepare,
        order_count,
        order_scatter,
        order_rank,
        order_check,
    }
}

/// Every cloth–object entry point.
pub const OBJECT_KERNELS: ObjectKernels<&'static Entry> = ObjectKernels {
    traverse: &cloth_object::TRAVERSE,
    prepare: &cloth_object::PREPARE,
    narrow_phase: &cloth_object::NARROW_PHASE,
    order_prepare: &cloth_object_order::PREPARE,
    order_count: &cloth_object_order::COUNT,
    order_scatter: &cloth_object_order::SCATTER,
    order_rank: &cloth_object_order::RANK,
    order_check: &cloth_object_order::CHECK_ORDER,
};

entry_table! {
    /// The continuous cloth–object entry points (`cloth_object_ccd`), bound once per obstacle
    /// when the detector has both obstacles and [`crate::Config::ccd`]; compiled only when
    /// both groups are.
    ObjectCcdKernels {
        vertex_face,
        face_vertex,
        edge_edge,
    }
}

/// Every continuous cloth–object entry point.
pub const OBJECT_CCD_KERNELS: ObjectCcdKernels<&'static Entry> = ObjectCcdKernels {
    vertex_face: &cloth_object_ccd::VERTEX_FACE,
    face_vertex: &cloth_object_ccd::FACE_VERTEX,
    edge_edge: &cloth_object_ccd::EDGE_EDGE,
};

/// Every self-collision entry point (the optional groups: [`CCD_KERNELS`], [`OBJECT_KERNELS`]).
pub const KERNELS: Kernels<&'static Entry> = Kernels {
    centroids: &centroid_aabb::CENTROIDS,
    r_triangle_claim: &r_triangle::CLAIM,
    r_triangle_mark: &r_triangle::MARK,
    bounds: &centroid_aabb::BOUNDS,
    longest_axis: &longest_axis::MAIN,
    sort_local: &bitonic_sort::SORT_LOCAL,
    merge_global: &bitonic_sort::MERGE_GLOBAL,
    radix_count: &radix_sort::COUNT,
    radix_scatter: &radix_sort::SCATTER,
    split_flags: &axis_split::FLAGS,
    split_scatter: &axis_split::SCATTER,
    subdivide: &subdivide::MAIN,
    subtree: &subtree::MAIN,
    subtree_axes: &subtree::FROM_AXES,
    refit: &refit::CHUNK,
    traverse: &traverse::MAIN,
    traverse_wide: &traverse::WIDE,
    narrow_prepare: &narrow_phase::PREPARE,
    narrow_phase: &narrow_phase::MAIN,
    order_prepare: &canonical_order::PREPARE,
    order_count: &canonical_order::COUNT,
    scan_blocks: &canonical_order::SCAN_BLOCKS,
    scan_sums: &canonical_order::SCAN_SUMS,
    scan_add: &canonical_order::SCAN_ADD,
    order_scatter: &canonical_order::SCATTER,
    order_rank: &canonical_order::RANK,
    mark_unordered: &canonical_order::MARK_UNORDERED,
};
