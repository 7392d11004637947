//! Every size and workgroup count, computed up front from the triangle count alone (the tree is
//! complete, so k fixes its shape). Testable without a GPU.

use crate::types::{PassParams, NUM_COUNTERS, PASS_SLOT};

/// WebGPU's default `maxComputeWorkgroupsPerDimension`.
pub const MAX_GROUPS_PER_DIM: u32 = 65_535;
/// Slots sorted in workgroup memory by `bitonic_sort::sort_local` (keep in sync with WGSL TILE).
pub const SORT_TILE: u32 = 2048;
/// Bitonic steps one `merge_global` dispatch takes (keep in sync with WGSL MERGE_STEPS).
pub const MERGE_STEPS: u32 = 3;
/// Workgroup sizes (keep in sync with the WGSL `@workgroup_size`s; checked by tests/shaders.rs).
pub const WG_WIDE: u32 = 256;
pub const WG_TRAVERSE: u32 = 64;
/// The self-contact narrow phase and `ccd` (one grid, from the pair count): 256 threads share
/// one stage of records in workgroup memory, whose size bounds how many workgroups an SM holds.
pub const WG_NARROW: u32 = 256;
/// cloth_object's narrow phase and continuous tests.
pub const WG_OBJECT: u32 = 64;
/// Slots one `subtree` workgroup builds in workgroup memory (keep in sync with subtree.wgsl ST).
pub const SUBTREE_SLOTS: u32 = 1024;
/// Levels one refit dispatch climbs: a workgroup of [`WG_WIDE`] threads halves 256 -> 1.
pub const REFIT_SPAN: u32 = 9;
/// Buckets one `canonical_order` scan workgroup handles (keep in sync with WGSL SCAN_BLOCK).
pub const SCAN_BLOCK: u32 = 1024;
/// Slots one `axis_split::flags` workgroup scans (keep in sync with WGSL SPLIT_BLOCK).
pub const SPLIT_BLOCK: u32 = 1024;
/// Slots one `radix_sort` workgroup counts and scatters (keep in sync with WGSL TILE).
pub const RADIX_TILE: u32 = 2048;
/// `radix_sort`'s passes: 4-bit digits of a 32-bit key.
pub const RADIX_PASSES: u32 = 8;
/// Values of one radix digit (keep in sync with WGSL DIGITS).
pub const RADIX_DIGITS: u32 = 16;
/// Default [`Schedule::axis_split_min_levels`].
pub const AXIS_SPLIT_MIN_LEVELS: u32 = 3;
/// Default [`Schedule::radix_fused_max_triangles`]: the H200 measured the scatters' own
/// histograms faster at 36k-260k triangles and slower at 1M
/// (`benches/results/nvidia-h200/ab_build_from_axes.txt`); this lies between.
pub const RADIX_FUSED_MAX_TRIANGLES: u32 = 1 << 19;
/// Default [`Schedule::traverse_wide_max_triangles`] on a GPU. The H200 measured the four-node
/// walk's frame 10 % faster at 36k and 4-5 % on Newton's 260k sheets, 1.7-2.4 % slower on the
/// 250k pleat and 2.6 % at 1M (`benches/results/nvidia-h200/ab_traverse_wide.txt`); this lies
/// between 260k and 1M.
pub const TRAVERSE_WIDE_MAX_TRIANGLES: u32 = 1 << 18;
/// Deepest tree `axis_split` builds: 3 * 2^22 keys of 8 bytes fit a 128 MiB binding.
pub const AXIS_SPLIT_MAX_LEVELS: u32 = 22;
/// Depth bound of the traversals' stacks (keep in sync with cloth_object.wgsl STACK).
pub const TRAVERSE_STACK: u32 = 32;
/// `traverse`'s stack: at most 3 nodes per two levels of a tree TRAVERSE_STACK deep (keep in
/// sync with traverse.wgsl STACK).
pub const TRAVERSE_STACK_ENTRIES: usize = 3 * TRAVERSE_STACK as usize / 2;

/// A dispatch: its slot in the pass-parameter table and its (possibly 2-D folded) grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dispatch {
    pub slot: u32,
    pub groups: [u32; 2],
}

impl Dispatch {
    pub fn offset(&self) -> u32 {
        self.slot * PASS_SLOT as u32
    }
}

/// Workgroups for `threads` threads of `wg` each, folded into 2-D past 65535.
pub fn fold_groups(threads: u32, wg: u32) -> [u32; 2] {
    let total = threads.div_ceil(wg).max(1);
    let x = total.min(MAX_GROUPS_PER_DIM);
    [x, total.div_ceil(x)]
}

/// One step of a level's sort.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SortStep {
    /// `sort_local` (mode 0: fresh keys, all stages up to min(B, TILE); mode 1: finish stage kk).
    Local(Dispatch),
    /// `merge_global`: steps j .. j >> (span - 1) of stage kk, all >= TILE.
    Global(Dispatch),
}

/// The dispatches of one build level.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LevelPlan {
    pub level: u32,
    pub params: PassParams,
    /// Slot of `params`: bounds, longest_axis, the first sort_local, subdivide and subtree use it.
    pub slot: u32,
    pub slot_groups: [u32; 2],
    pub node_groups: [u32; 2],
    pub sort: Vec<SortStep>,
}

/// The sort of a padded layout of `slots` slots in blocks of `table[slot].seg`: one
/// `sort_local` up to min(seg, TILE), then per larger stage its global steps and a local finish
/// (mode + 1), each step's parameters appended to `table`.
fn sort_steps(table: &mut Vec<PassParams>, slot: u32, slots: u32) -> Vec<SortStep> {
    let params = table[slot as usize];
    let groups = fold_groups(slots, SORT_TILE);
    let mut sort = vec![SortStep::Local(Dispatch { slot, groups })];
    let mut kk = SORT_TILE * 2;
    while kk <= params.seg {
        let mut j = kk / 2;
        while j >= SORT_TILE {
            // Up to MERGE_STEPS steps per dispatch, never below TILE.
            let span = MERGE_STEPS.min((j / SORT_TILE).trailing_zeros() + 1);
            let s = table.len() as u32;
            table.push(PassParams {
                kk,
                j,
                span,
                ..params
            });
            sort.push(SortStep::Global(Dispatch {
                slot: s,
                groups: fold_groups(slots >> span, WG_WIDE),
            }));
            j >>= span;
        }
        let s = table.len() as u32;
        table.push(PassParams {
            kk,
            mode: params.mode | 1,
            ..params
        });
        sort.push(SortStep::Local(Dispatch { slot: s, groups }));
        kk *= 2;
    }
    sort
}

/// `axis_split`'s dispatches: `radix_sort`'s passes over the three arrays (a `count` and a
/// `scatter` per pass, or with `fused_histograms` one `count` and scatters that count the next
/// pass's histograms; one workgroup per [`RADIX_TILE`] triangles of each array, at each pass's
/// slot), then per level above
/// `subtree` `flags` and `scatter` (both one workgroup per [`SPLIT_BLOCK`] of the 3 * 2^L
/// slots), at the level's pass-table slot.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AxisSplitPlan {
    pub radix: Vec<Dispatch>,
    /// Each scatter counts the next pass's histograms ([`Schedule::radix_fused_max_triangles`]),
    /// else a `count` dispatch per pass.
    pub fused_histograms: bool,
    /// Bytes of one pass's tile histograms at the start of `split_scan` (pass p's at
    /// p * this); fused, passes 1.. add into theirs, cleared before the sort.
    pub histogram_bytes: u64,
    pub flags: [u32; 2],
    pub scatter: [u32; 2],
}

/// How the tree's levels map to dispatches. Every schedule computes the same tree and boxes;
/// only the dispatch count, and so the speed on a given adapter, differs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// Levels one refit dispatch climbs in workgroup memory, 1..=[`REFIT_SPAN`].
    pub refit_levels: u32,
    /// Build the bottom levels in one `subtree` dispatch (else four dispatches per level).
    pub subtree: bool,
    /// Above `subtree`: one sort per axis and a stable partition per level (`axis_split`),
    /// else a sort per level. Needs `subtree`; meshes past 2^[`AXIS_SPLIT_MAX_LEVELS`]
    /// triangles sort per level (three arrays would pass the 128 MiB binding limit).
    pub axis_split: bool,
    /// Fewest levels above `subtree` for `axis_split` to run (default 3, i.e. more than 2^12
    /// triangles): with `subtree.from_axes` its build is faster on lavapipe from three levels
    /// (8,060 triangles: 9-13 %, 16,000: 31-34 %, 27,120: 48-50 %), mixed at two (3,000
    /// triangles 18-19 % slower, 4,096 8-21 % faster; `tests/axis_split.rs` `build_time`,
    /// lavapipe/axis_split_min_levels.txt), and on the H100 (fused build GPU time, 8,060 /
    /// 16,000 / 27,120 triangles: 0.230 / 0.245 / 0.261 ms against six levels' 0.363 / 0.458 /
    /// 0.582, benches/results/nvidia-h100/ab_axis_split_min_levels.txt).
    pub axis_split_min_levels: u32,
    /// Most triangles for `radix_sort`'s scatters to count the next pass's histograms (one
    /// `count` dispatch in all); above it a `count` dispatch per pass, whose plain stores beat
    /// the scatters' atomic flushes on large meshes.
    pub radix_fused_max_triangles: u32,
    /// Most triangles for `traverse` to test a node's four grandchildren per iteration (else its
    /// two children): half the dependent loads of a walk, which is what a small mesh's frame
    /// waits on; slightly slower where the tree's memory traffic bounds the walks (1M
    /// triangles, and the 250k pleat, which the default still walks wide: Newton's 260k sheets
    /// gain more). None: by adapter ([`Schedule::for_adapter`]).
    pub traverse_wide_max_triangles: Option<u32>,
}

impl Schedule {
    /// `traverse_wide_max_triangles` for this adapter where it is None: never on a CPU adapter
    /// (lavapipe: its SIMD lanes pay each iteration's four gathers; the traversal 6-21 % slower
    /// at 36k, `benches/results/lavapipe/ab_traverse_wide.txt`), else
    /// [`TRAVERSE_WIDE_MAX_TRIANGLES`].
    pub fn for_adapter(self, info: &wgpu::AdapterInfo) -> Self {
        let cpu = info.device_type == wgpu::DeviceType::Cpu;
        Self {
            traverse_wide_max_triangles: Some(self.traverse_wide_max_triangles.unwrap_or(if cpu {
                0
            } else {
                TRAVERSE_WIDE_MAX_TRIANGLES
            })),
            ..self
        }
    }

    /// One dispatch per level and stage: fewer workgroup barriers, many more dispatches.
    pub const PER_LEVEL: Self = Self {
        refit_levels: 1,
        subtree: false,
        axis_split: false,
        axis_split_min_levels: AXIS_SPLIT_MIN_LEVELS,
        radix_fused_max_triangles: RADIX_FUSED_MAX_TRIANGLES,
        traverse_wide_max_triangles: None,
    };
}

impl Default for Schedule {
    /// Fewest dispatches: a dispatch costs microseconds on a discrete GPU.
    fn default() -> Self {
        Self {
            refit_levels: REFIT_SPAN,
            subtree: true,
            axis_split: true,
            axis_split_min_levels: AXIS_SPLIT_MIN_LEVELS,
            radix_fused_max_triangles: RADIX_FUSED_MAX_TRIANGLES,
            traverse_wide_max_triangles: None,
        }
    }
}

/// Shape of the complete tree over k triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TreeShape {
    pub triangles: u32,
    /// L = ceil(log2 k): the deepest level.
    pub levels: u32,
    /// 2^L slots in the padded per-level layout.
    pub virtual_len: u32,
    /// 2k - 1 nodes.
    pub nodes: u32,
}

impl TreeShape {
    pub fn new(triangles: u32) -> Self {
        let levels = if triangles <= 1 {
            0
        } else {
            32 - (triangles - 1).leading_zeros()
        };
        Self {
            triangles,
            levels,
            virtual_len: 1u32 << levels,
            nodes: (2 * triangles).saturating_sub(1),
        }
    }

    pub fn internal_nodes(&self) -> u32 {
        self.triangles.saturating_sub(1)
    }

    /// First heap index of level l.
    pub fn first_node(level: u32) -> u32 {
        (1u32 << level) - 1
    }

    /// Nodes of level l that exist (the last level may be partial).
    pub fn level_nodes(&self, level: u32) -> u32 {
        let first = Self::first_node(level);
        (1u32 << level).min(self.nodes.saturating_sub(first))
    }

    /// Depth of the tree (root alone: 0); the traversal stack must hold that many entries.
    pub fn depth(&self) -> u32 {
        self.levels
    }
}

/// All per-dispatch parameters and grids of the build and of the per-frame refit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    pub shape: TreeShape,
    pub levels: Vec<LevelPlan>,
    /// Refit dispatches, deepest chunk first: each climbs up to [`REFIT_SPAN`] levels inside
    /// its workgroups, so a frame's refit is ceil((L + 1) / 9) dispatches, not L + 1.
    pub refit: Vec<Dispatch>,
    /// The `subtree` dispatch and the first level it builds: every level whose nodes own at
    /// most [`SUBTREE_SLOTS`] slots (the bottom ten), in one dispatch instead of four each.
    pub subtree: Option<(u32, Dispatch)>,
    /// The levels above `subtree` from one sort per axis (`axis_split`) instead of a sort per
    /// level; the same tree.
    pub axis_split: Option<AxisSplitPlan>,
    /// The pass-parameter table, one entry per slot.
    pub table: Vec<PassParams>,
    /// `traverse.wide` (four nodes per iteration), else `traverse.main`.
    pub traverse_wide: bool,
}

impl Plan {
    pub fn new(shape: TreeShape, schedule: Schedule) -> Self {
        let mut table = Vec::new();
        let mut levels = Vec::new();
        let n = shape.virtual_len;
        for level in 0..shape.levels {
            let seg = 1u32 << (shape.levels - level);
            let params = PassParams {
                level,
                seg,
                first_node: TreeShape::first_node(level),
                node_count: shape.level_nodes(level),
                ..Default::default()
            };
            let slot = table.len() as u32;
            table.push(params);
            let sort = sort_steps(&mut table, slot, n);
            levels.push(LevelPlan {
                level,
                params,
                slot,
                slot_groups: fold_groups(n, WG_WIDE),
                node_groups: fold_groups(params.node_count, WG_WIDE),
                sort,
            });
        }
        let subtree = (schedule.subtree && shape.levels > 0).then(|| {
            let first = shape.levels.saturating_sub(SUBTREE_SLOTS.trailing_zeros());
            let slot = levels[first as usize].slot;
            let groups = fold_groups(n.div_ceil(SUBTREE_SLOTS), 1);
            (first, Dispatch { slot, groups })
        });
        let axis_split = subtree
            .filter(|&(first, _)| {
                schedule.axis_split && first > 0 && first >= schedule.axis_split_min_levels
            })
            .filter(|_| shape.levels <= AXIS_SPLIT_MAX_LEVELS)
            .map(|_| {
                let groups = fold_groups(3 * shape.triangles.div_ceil(RADIX_TILE), 1);
                let fused = shape.triangles <= schedule.radix_fused_max_triangles;
                let radix = (0..RADIX_PASSES)
                    .map(|pass| {
                        let slot = table.len() as u32;
                        let counts_next = fused && pass + 1 < RADIX_PASSES;
                        table.push(PassParams {
                            // Pass 0 makes its keys from the centroids (bit 0); pass p sorts
                            // digit p; bit 1: its scatter counts the next pass's histograms.
                            mode: (pass == 0) as u32 | (counts_next as u32) << 1,
                            j: 4 * pass,
                            ..Default::default()
                        });
                        Dispatch { slot, groups }
                    })
                    .collect();
                let tiles = shape.triangles.div_ceil(RADIX_TILE) as u64;
                AxisSplitPlan {
                    radix,
                    fused_histograms: fused,
                    histogram_bytes: 4 * 3 * RADIX_DIGITS as u64 * tiles,
                    flags: fold_groups(3 * n, SPLIT_BLOCK),
                    scatter: fold_groups(3 * n, SPLIT_BLOCK),
                }
            });
        let mut refit = Vec::new();
        if shape.triangles > 0 {
            let mut top = shape.levels as i64;
            while top >= 0 {
                let span = (top + 1).min(schedule.refit_levels.clamp(1, REFIT_SPAN) as i64) as u32;
                let slot = table.len() as u32;
                table.push(PassParams {
                    level: top as u32,
                    span,
                    ..Default::default()
                });
                // Every position of the chunk's deepest level gets a thread: above a partial
                // last level, the missing positions' parents are leaves that still need boxes.
                refit.push(Dispatch {
                    slot,
                    groups: fold_groups(1u32 << top, WG_WIDE),
                });
                top -= span as i64;
            }
        }
        Self {
            shape,
            levels,
            refit,
            subtree,
            axis_split,
            table,
            traverse_wide: shape.triangles
                <= schedule
                    .traverse_wide_max_triangles
                    .unwrap_or(TRAVERSE_WIDE_MAX_TRIANGLES),
        }
    }

    /// The table as bytes, one [`PASS_SLOT`]-aligned slot per entry.
    pub fn table_bytes(&self) -> Vec<u8> {
        let mut bytes = vec![0u8; self.table.len().max(1) * PASS_SLOT as usize];
        for (i, p) in self.table.iter().enumerate() {
            let o = i * PASS_SLOT as usize;
            bytes[o..o + std::mem::size_of::<PassParams>()].copy_from_slice(bytemuck::bytes_of(p));
        }
        bytes
    }

    /// Dispatches a frame records (for reports and tests).
    pub fn frame_dispatches(&self) -> usize {
        // refit chunks, traverse, narrow_phase prepare + indirect main, and canonical_order's
        // prepare, count, three scan steps, scatter and rank (and ccd's one
        // indirect dispatch when on: see Detector::record_frame).
        self.refit.len() + 3 + 7
    }

    /// Levels built one dispatch per stage: all of them, or those above `subtree`'s.
    pub fn per_level(&self) -> &[LevelPlan] {
        let end = self
            .subtree
            .map_or(self.levels.len(), |(first, _)| first as usize);
        &self.levels[..end]
    }

    /// Dispatches the build records (for reports and tests): centroids, ownership (2), four
    /// stages per level (the sort one or more), and the subtree.
    pub fn build_dispatches(&self) -> usize {
        let levels: usize = match &self.axis_split {
            // The radix passes' counts (one when fused, else one each) and scatters, then
            // flags and scatter per level.
            Some(a) => {
                let counts = if a.fused_histograms { 1 } else { a.radix.len() };
                counts + a.radix.len() + 2 * self.per_level().len()
            }
            None => self.per_level().iter().map(|l| 3 + l.sort.len()).sum(),
        };
        1 + 2 + levels + self.subtree.is_some() as usize
    }
}

/// Byte sizes of every buffer, from the mesh and the output capacities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BufferSizes {
    pub positions: u64,
    pub triangles: u64,
    pub tri_edges: u64,
    pub vertex_owner: u64,
    pub edge_owner: u64,
    pub owned: u64,
    pub centroids: u64,
    /// The per-level sort's two layouts (16 bytes, unused, with `axis_split`: its arrays reach
    /// `subtree` directly).
    pub keys: u64,
    /// `axis_split`'s (16 bytes, unused, without it): two sets of three sorted arrays, the
    /// per-slot left counts and their block sums.
    pub axis_keys: u64,
    pub split_scan: u64,
    pub split_sums: u64,
    pub node_bounds: u64,
    pub node_axis: u64,
    pub node_range: u64,
    pub leaf_tri: u64,
    pub nodes: u64,
    pub pairs: u64,
    pub vf: u64,
    pub ee: u64,
    /// `canonical_order`'s outputs: the records in canonical order (pairs only when read back).
    pub pairs_sorted: u64,
    pub vf_sorted: u64,
    pub ee_sorted: u64,
    /// CCD: end-of-step positions (when selvedge holds them) and the two impact lists.
    pub end_positions: u64,
    pub vf_ccd: u64,
    pub ee_ccd: u64,
    /// `canonical_order`'s histogram ([`order_buckets`]) and its scan's block sums.
    pub buckets: u64,
    pub block_sums: u64,
    pub counters: u64,
    pub args: u64,
    pub pass_table: u64,
}

/// The grids of `canonical_order`'s fixed-size dispatches (its per-record ones are indirect).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OrderPlan {
    /// One workgroup per [`SCAN_BLOCK`] buckets (`scan_blocks`, `scan_add`).
    pub blocks: Dispatch,
}

/// `canonical_order`'s buckets: K pair buckets (by a), V vertex-face buckets (by v), then the
/// edge-edge buckets, max(E, V): by the lower edge's id for contacts, by its low vertex for
/// CCD impacts (whose records carry no edge id).
pub fn order_buckets(triangles: u64, vertices: u64, edges: u64) -> u64 {
    triangles + vertices + edges.max(vertices)
}

impl OrderPlan {
    /// One scan workgroup per block of [`order_buckets`].
    pub fn new(triangles: u32, vertices: u32, edges: u32) -> Self {
        let buckets = order_buckets(triangles.into(), vertices.into(), edges.into()) as u32;
        Self {
            blocks: Dispatch {
                slot: 0,
                groups: fold_groups(buckets, SCAN_BLOCK),
            },
        }
    }
}

/// Bytes per output record (triangle pair; vertex-face and its CCD impact; edge-edge and its
/// impact; cloth-object pair; cloth-object contact): the types in wgsl/shared/types.wgsl.
pub const RECORD_BYTES: Records = Records {
    pair: 8,
    vertex_face: 24,
    edge_edge: 32,
    object_pair: 48,
    object_contact: 32,
};

/// Bytes per record of each output list (see [`RECORD_BYTES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Records {
    pub pair: u64,
    pub vertex_face: u64,
    pub edge_edge: u64,
    pub object_pair: u64,
    pub object_contact: u64,
}

/// Output capacities, in records.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Capacities {
    pub pairs: u32,
    pub vertex_face: u32,
    pub edge_edge: u32,
    /// Records of each CCD list (vertex-face and edge-edge impacts); 0 without CCD.
    pub ccd: u32,
    /// (cloth triangle, obstacle triangle) candidates, all obstacles together.
    pub cloth_object_pairs: u32,
    /// Cloth vertex–obstacle face, cloth face–obstacle vertex, cloth edge–obstacle edge.
    pub cloth_object_vf: u32,
    pub cloth_object_fv: u32,
    pub cloth_object_ee: u32,
    /// Records of each continuous cloth–object list (vertex–face, face–vertex, edge–edge
    /// impacts); 0 without CCD.
    pub cloth_object_ccd: u32,
}

impl Capacities {
    /// A starting guess sized from the mesh: a few records per triangle (no CCD lists).
    pub fn for_triangles(k: u32) -> Self {
        let base = k.max(64);
        Self {
            pairs: base.saturating_mul(8),
            vertex_face: base.saturating_mul(2),
            edge_edge: base.saturating_mul(4),
            ccd: 0,
            cloth_object_pairs: base.saturating_mul(4),
            cloth_object_vf: base,
            cloth_object_fv: base,
            cloth_object_ee: base.saturating_mul(2),
            cloth_object_ccd: 0,
        }
    }

    /// The same with every list cut to what one binding of `max_binding` bytes holds. For the
    /// starting guess only: a guess past the device's limit would fail a mesh whose lists need
    /// far less. A list that does need more still overflows and [`Detector::grow`] then reports
    /// [`Error::DeviceLimit`](crate::Error::DeviceLimit) with what it needs.
    ///
    /// [`Detector::grow`]: crate::Detector::grow
    pub fn fit_binding(self, max_binding: u64) -> Self {
        let r = RECORD_BYTES;
        let fit = |cap: u32, bytes: u64| cap.min(records_in(max_binding, bytes));
        Self {
            pairs: fit(self.pairs, r.pair),
            vertex_face: fit(self.vertex_face, r.vertex_face),
            edge_edge: fit(self.edge_edge, r.edge_edge),
            ccd: fit(self.ccd, r.edge_edge),
            cloth_object_pairs: fit(self.cloth_object_pairs, r.object_pair),
            cloth_object_vf: fit(self.cloth_object_vf, r.object_contact),
            cloth_object_fv: fit(self.cloth_object_fv, r.object_contact),
            cloth_object_ee: fit(self.cloth_object_ee, r.object_contact),
            cloth_object_ccd: fit(self.cloth_object_ccd, r.object_contact),
        }
    }

    /// The same with room for CCD impacts when `ccd` (as given, or four per triangle when 0;
    /// cloth–object impacts: as given, or one per triangle), none otherwise.
    pub fn with_ccd(self, ccd: bool, k: u32) -> Self {
        let room = |given: u32, per_triangle: u32| match (ccd, given) {
            (false, _) => 0,
            (true, 0) => k.max(64).saturating_mul(per_triangle),
            (true, given) => given,
        };
        Self {
            ccd: room(self.ccd, 4),
            cloth_object_ccd: room(self.cloth_object_ccd, 1),
            ..self
        }
    }
}

/// Byte sizes of the cloth_object buffers (allocated with the first obstacle).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObjectSizes {
    pub pairs: u64,
    pub vf: u64,
    pub fv: u64,
    pub ee: u64,
    /// Each continuous cloth–object list (a 16-byte stand-in without CCD).
    pub ccd: u64,
    /// The ordering's indirect grid and, per obstacle, its own (16 bytes each); per obstacle its
    /// pair range (8 bytes). The sorted lists are the size of the lists.
    pub args: u64,
    pub ranges: u64,
}

impl ObjectSizes {
    pub fn new(caps: &Capacities, obstacles: u32) -> Self {
        let n = obstacles.max(1) as u64;
        Self {
            pairs: nz(RECORD_BYTES.object_pair * caps.cloth_object_pairs as u64),
            vf: nz(RECORD_BYTES.object_contact * caps.cloth_object_vf as u64),
            fv: nz(RECORD_BYTES.object_contact * caps.cloth_object_fv as u64),
            ee: nz(RECORD_BYTES.object_contact * caps.cloth_object_ee as u64),
            ccd: nz(RECORD_BYTES.object_contact * caps.cloth_object_ccd as u64),
            args: 16 * (n + 1),
            ranges: nz(8 * n),
        }
    }

    pub fn total(&self) -> u64 {
        let sorted = self.vf.max(self.ccd) + self.fv.max(self.ccd) + self.ee.max(self.ccd);
        self.pairs + self.vf + self.fv + self.ee + sorted + 3 * self.ccd + self.args + self.ranges
    }

    /// The largest binding, for the device-limit check.
    pub fn largest(&self) -> (&'static str, u64) {
        [
            ("cloth_object pairs", self.pairs),
            ("cloth_object vertex_face", self.vf),
            ("cloth_object face_vertex", self.fv),
            ("cloth_object edge_edge", self.ee),
            ("cloth_object ccd", self.ccd),
        ]
        .into_iter()
        .max_by_key(|x| x.1)
        .unwrap()
    }
}

/// Records of `bytes` each that one binding of `max_binding` bytes holds.
pub fn records_in(max_binding: u64, bytes: u64) -> u32 {
    (max_binding / bytes).min(u32::MAX as u64) as u32
}

/// Never 0: wgpu bindings must not be empty.
fn nz(bytes: u64) -> u64 {
    bytes.max(16).next_multiple_of(4)
}

impl BufferSizes {
    pub fn new(
        num_vertices: u32,
        num_edges: u32,
        shape: &TreeShape,
        caps: &Capacities,
        plan: &Plan,
        sort_pairs: bool,
    ) -> Self {
        let k = shape.triangles as u64;
        let v = num_vertices as u64;
        let buckets = order_buckets(k, v, num_edges.into());
        let (split, n) = (plan.axis_split.is_some(), shape.virtual_len as u64);
        Self {
            positions: nz(12 * v),
            triangles: nz(12 * k),
            tri_edges: nz(12 * k),
            vertex_owner: nz(4 * v),
            edge_owner: nz(4 * num_edges as u64),
            owned: nz(4 * k),
            centroids: nz(16 * k),
            keys: nz(if split { 0 } else { 8 * n }),
            axis_keys: nz(if split { 24 * n } else { 0 }),
            split_scan: nz(if split { 12 * n } else { 0 }),
            split_sums: nz(if split {
                4 * (3 * n).div_ceil(SPLIT_BLOCK as u64)
            } else {
                0
            }),
            node_bounds: nz(24 * shape.internal_nodes() as u64),
            node_axis: nz(4 * shape.internal_nodes() as u64),
            node_range: nz(8 * shape.nodes as u64),
            leaf_tri: nz(4 * k),
            nodes: nz(32 * shape.nodes as u64),
            pairs: nz(RECORD_BYTES.pair * caps.pairs as u64),
            vf: nz(RECORD_BYTES.vertex_face * caps.vertex_face as u64),
            ee: nz(RECORD_BYTES.edge_edge * caps.edge_edge as u64),
            pairs_sorted: nz(if sort_pairs {
                RECORD_BYTES.pair * caps.pairs as u64
            } else {
                0
            }),
            // Scratch for the contact lists, then (with CCD) the impact lists.
            vf_sorted: nz(RECORD_BYTES.vertex_face * caps.vertex_face.max(caps.ccd) as u64),
            ee_sorted: nz(RECORD_BYTES.edge_edge * caps.edge_edge.max(caps.ccd) as u64),
            end_positions: nz(if caps.ccd > 0 { 12 * v } else { 0 }),
            vf_ccd: nz(RECORD_BYTES.vertex_face * caps.ccd as u64),
            ee_ccd: nz(RECORD_BYTES.edge_edge * caps.ccd as u64),
            buckets: nz(4 * buckets),
            block_sums: nz(4 * buckets.div_ceil(SCAN_BLOCK as u64)),
            counters: (4 * NUM_COUNTERS as u64).next_multiple_of(16),
            // narrow_phase's indirect grid at word 0, canonical_order's at word 4.
            args: 32,
            pass_table: (plan.table.len().max(1) as u64) * PASS_SLOT,
        }
    }

    /// Bytes that depend on the mesh (everything but the contact outputs).
    pub fn mesh_bytes(&self) -> u64 {
        self.positions
            + self.end_positions
            + self.triangles
            + self.tri_edges
            + self.vertex_owner
            + self.edge_owner
            + self.owned
            + self.centroids
            + 2 * self.keys
            + 2 * self.axis_keys
            + self.split_scan
            + self.split_sums
            + self.node_bounds
            + self.buckets
            + self.block_sums
            + self.node_axis
            + self.node_range
            + self.leaf_tri
            + self.nodes
            + self.pass_table
    }

    pub fn output_bytes(&self) -> u64 {
        self.pairs
            + self.vf
            + self.ee
            + self.pairs_sorted
            + self.vf_sorted
            + self.ee_sorted
            + self.vf_ccd
            + self.ee_ccd
            + self.counters
            + self.args
    }

    /// The largest single binding and its name, for the device-limit check.
    pub fn largest(&self) -> (&'static str, u64) {
        [
            ("positions", self.positions),
            ("keys", self.keys),
            ("axis_keys", self.axis_keys),
            ("nodes", self.nodes),
            ("centroids", self.centroids),
            ("node_bounds", self.node_bounds),
            ("pairs", self.pairs),
            ("vertex_face", self.vf),
            ("edge_edge", self.ee),
            ("edge_edge_ccd", self.ee_ccd),
            ("buckets", self.buckets),
        ]
        .into_iter()
        .max_by_key(|x| x.1)
        .unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traversal_width_by_size() {
        let wide = |k, max| {
            let s = Schedule {
                traverse_wide_max_triangles: max,
                ..Schedule::default()
            };
            Plan::new(TreeShape::new(k), s).traverse_wide
        };
        assert!(wide(36_000, None) && wide(TRAVERSE_WIDE_MAX_TRIANGLES, None));
        assert!(!wide(TRAVERSE_WIDE_MAX_TRIANGLES + 1, None) && !wide(1_000_000, None));
        assert!(!wide(36_000, Some(0)) && wide(1_000_000, Some(u32::MAX)));
    }

    #[test]
    fn shapes() {
        for (k, l) in [
            (0, 0),
            (1, 0),
            (2, 1),
            (3, 2),
            (4, 2),
            (5, 3),
            (8, 3),
            (9, 4),
            (36_000, 16),
        ] {
            let s = TreeShape::new(k);
            assert_eq!(s.levels, l, "k={k}");
            assert!(s.virtual_len >= k && s.virtual_len < 2 * k.max(1));
        }
        let s = TreeShape::new(5);
        assert_eq!(
            (
                s.level_nodes(0),
                s.level_nodes(1),
                s.level_nodes(2),
                s.level_nodes(3)
            ),
            (1, 2, 4, 2)
        );
    }

    #[test]
    fn fold() {
        assert_eq!(fold_groups(0, 256), [1, 1]);
        assert_eq!(fold_groups(256 * 65_535, 256), [65_535, 1]);
        assert_eq!(fold_groups(256 * 65_536, 256), [65_535, 2]);
    }

    #[test]
    fn sort_plan_counts() {
        // 2^16 slots: level 0 sorts blocks of 65536: local + (global 1..5 steps in dispatches
        // of up to three, + local) per stage.
        let p = Plan::new(TreeShape::new(36_000), Schedule::default());
        let l0 = &p.levels[0];
        assert_eq!(
            l0.sort.len(),
            1 + (1 + 1) + (1 + 1) + (1 + 1) + (2 + 1) + (2 + 1)
        );
        let steps = |sort: &[SortStep]| -> u32 {
            sort.iter()
                .map(|s| match s {
                    SortStep::Global(d) => p.table[d.slot as usize].span,
                    SortStep::Local(_) => 0,
                })
                .sum()
        };
        assert_eq!(steps(&l0.sort), 1 + 2 + 3 + 4 + 5);
        let axes = p.axis_split.as_ref().unwrap();
        assert_eq!(axes.radix.len(), RADIX_PASSES as usize);
        // 36,000 triangles: one workgroup per tile of each array.
        let groups = 3 * 36_000u32.div_ceil(RADIX_TILE);
        assert!(axes.radix.iter().all(|d| d.groups == [groups, 1]));
        let shifts: Vec<_> = axes
            .radix
            .iter()
            .map(|d| p.table[d.slot as usize].j)
            .collect();
        assert_eq!(shifts, [0, 4, 8, 12, 16, 20, 24, 28]);
        assert!(p.levels[5..].iter().all(|l| l.sort.len() == 1));
        assert!(p.table.len() < 200);
    }

    #[test]
    fn axis_split_dispatches() {
        let old = Schedule {
            axis_split: false,
            ..Schedule::default()
        };
        let count = |k, s| Plan::new(TreeShape::new(k), s).build_dispatches();
        // 36k (L = 16): centroids + ownership (3), the radix sort's count and 8 scatters (9),
        // six levels of flags + scatter (12), subtree (1); a sort per level needs 61.
        assert_eq!(count(36_000, Schedule::default()), 25);
        assert_eq!(count(36_000, old), 61);
        // 1M (L = 20), past RADIX_FUSED_MAX_TRIANGLES: 3 + 16 + 20 + 1; fused 3 + 9 + 20 + 1.
        assert_eq!(count(1_000_000, Schedule::default()), 40);
        let fused = Schedule {
            radix_fused_max_triangles: u32::MAX,
            ..Schedule::default()
        };
        assert_eq!(count(1_000_000, fused), 33);
        assert_eq!(count(1_000_000, old), 161);
        // A frame: refit chunks (2 at 36k, 3 at 1M) + traverse + narrow phase (2) + ordering (7).
        let frame = |k| Plan::new(TreeShape::new(k), Schedule::default()).frame_dispatches();
        assert_eq!((frame(36_000), frame(1_000_000)), (12, 13));
        // Bytes per slot it adds: two sets of three arrays of (key, id), the scan and its sums.
        let shape = TreeShape::new(36_000);
        let plan = Plan::new(shape, Schedule::default());
        let b = BufferSizes::new(18_000, 54_000, &shape, &Capacities::default(), &plan, false);
        let n = shape.virtual_len as u64;
        assert_eq!(2 * b.axis_keys + b.split_scan, 60 * n);
        // ... and drops the per-level sort's two layouts (8 bytes per slot each): 44 net.
        let per_level = Plan::new(shape, old);
        let c = BufferSizes::new(
            18_000,
            54_000,
            &shape,
            &Capacities::default(),
            &per_level,
            false,
        );
        assert_eq!((b.keys, c.keys), (16, 8 * n));
        assert_eq!(b.split_sums, 4 * 3 * n / SPLIT_BLOCK as u64);
        // split_scan holds radix_sort's histograms first: per pass 16 digits per tile of each
        // array.
        let tiles = 36_000u64.div_ceil(RADIX_TILE as u64);
        let histograms = plan.axis_split.as_ref().unwrap().histogram_bytes;
        assert_eq!(histograms, 4 * 3 * 16 * tiles);
        assert!(b.split_scan >= RADIX_PASSES as u64 * histograms);
    }
}
