//! `wgsl/radix_sort.wgsl`: `axis_split`'s one sort, the three per-axis arrays by an LSD radix
//! sort of 4-bit digits (per pass a stable scatter after its tile histograms: from a `count`
//! dispatch, or, up to `Schedule::radix_fused_max_triangles`, counted by the previous scatter).

use super::{b, Access::*, Binding, Entry, Res::*};
use crate::shaders::{stage_shader, Shader};
use crate::sizes::WG_WIDE;

pub const SHADER: Shader = stage_shader!("radix_sort");

/// `scatter`'s; `count` binds all but the output. The tile histograms go to `split_scan`,
/// which `axis_split` fills only after the sort.
const BINDINGS: [Binding; 6] = [
    b(0, Params, Uniform),
    b(1, PassTable, UniformDynamic),
    b(2, Centroids, Read),
    b(3, AxisKeys, Read),
    b(4, SplitScan, ReadWrite),
    b(5, NextAxisKeys, ReadWrite),
];

pub const COUNT: Entry = Entry {
    shader: &SHADER,
    function: "count",
    workgroup_size: WG_WIDE,
    bindings: BINDINGS.split_at(5).0,
};

pub const SCATTER: Entry = Entry {
    shader: &SHADER,
    function: "scatter",
    workgroup_size: WG_WIDE,
    bindings: &BINDINGS,
};
