//! One module per GPU stage: its entry points and, for each, the positional binding list the
//! bind group layout, the bind groups and the shader-contract test are all made from.
//! Stage modules never call each other; `Pipeline::record_*` orders them.

pub mod bitonic_sort;
pub mod centroid_aabb;
pub mod longest_axis;
pub mod narrow_phase;
pub mod r_triangle;
pub mod refit;
pub mod subdivide;
pub mod subtree;
pub mod traverse;

/// The buffers a binding can name (resolved by `buffers::Buffers::resolve`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Res {
    Params,
    /// The per-dispatch table, bound with a dynamic offset.
    PassTable,
    Positions,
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
    NodeBounds,
    NodeAxis,
    NodeRange,
    LeafTri,
    Nodes,
    Pairs,
    VertexFace,
    EdgeEdge,
    Counters,
    Args,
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

/// One entry point and what it binds (group 0).
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    /// Pass/pipeline label suffix and WGSL function name.
    pub name: &'static str,
    pub function: &'static str,
    pub workgroup_size: u32,
    pub bindings: &'static [Binding],
}

#[derive(Clone, Copy, Debug)]
pub struct StageDesc {
    pub name: &'static str,
    pub entries: &'static [Entry],
}

impl StageDesc {
    pub fn entry(&self, name: &str) -> usize {
        self.entries
            .iter()
            .position(|e| e.name == name)
            .unwrap_or_else(|| panic!("{}: no entry {name}", self.name))
    }
}

/// Every stage, in pipeline order.
pub const ALL: [&StageDesc; 9] = [
    &centroid_aabb::DESC,
    &longest_axis::DESC,
    &bitonic_sort::DESC,
    &subdivide::DESC,
    &subtree::DESC,
    &r_triangle::DESC,
    &refit::DESC,
    &traverse::DESC,
    &narrow_phase::DESC,
];
