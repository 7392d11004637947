//! `wgsl/bitonic_sort.wgsl`: per-node block sort of a level (workgroup-local stages and global
//! merge steps; the step list comes from `sizes::Plan`).

use super::{b, Access::*, Binding, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

const BINDINGS: &[Binding] = &[
    b(0, Params, Uniform),
    b(1, PassTable, UniformDynamic),
    b(2, Centroids, Read),
    b(3, NodeAxis, Read),
    b(4, Keys, ReadWrite),
];

pub const SHADER: Shader = stage_shader!("bitonic_sort");

pub const SORT_LOCAL: Entry = Entry {
    shader: &SHADER,
    function: "sort_local",
    workgroup_size: WG_WIDE,
    bindings: BINDINGS,
};

pub const MERGE_GLOBAL: Entry = Entry {
    shader: &SHADER,
    function: "merge_global",
    workgroup_size: WG_WIDE,
    bindings: &[
        b(0, Params, Uniform),
        b(1, PassTable, UniformDynamic),
        b(4, Keys, ReadWrite),
    ],
};
