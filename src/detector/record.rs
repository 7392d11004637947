//! Recording into the caller's encoder: the only place that lists the stages in order.

use super::bind::Bound;
use super::ring::{FrameId, COUNTERS_BYTES};
use super::Detector;
use crate::buffers::Buffers;
use crate::config::PassMode;
use crate::profile::Profiler;
use crate::sizes::{fold_groups, Dispatch, OrderPlan, Plan, SortStep, WG_TRAVERSE, WG_WIDE};
use crate::stages::{Kernels, ObjectKernels};

/// One workgroup, for the one-thread steps (indirect grids, the unordered flag).
const ONE: Dispatch = Dispatch {
    slot: 0,
    groups: [1, 1],
};

/// Byte offset of `canonical_order`'s indirect grid in the args buffer (WGSL ARGS = word 4).
const ORDER_ARGS: u64 = 16;

/// The ordering's pass label, and with `PassMode::PerStage` its steps' (prepare, count, the
/// bucket scan, scatter, rank).
struct OrderLabels {
    pass: &'static str,
    steps: [&'static str; 5],
}

const CONTACT_ORDER: OrderLabels = OrderLabels {
    pass: "selvedge.canonical_order",
    steps: [
        "selvedge.canonical_order.prepare",
        "selvedge.canonical_order.count",
        "selvedge.canonical_order.scan",
        "selvedge.canonical_order.scatter",
        "selvedge.canonical_order.rank",
    ],
};

const IMPACT_ORDER: OrderLabels = OrderLabels {
    pass: "selvedge.ccd_order",
    steps: [
        "selvedge.ccd_order.prepare",
        "selvedge.ccd_order.count",
        "selvedge.ccd_order.scan",
        "selvedge.ccd_order.scatter",
        "selvedge.ccd_order.rank",
    ],
};

/// `canonical_order` over one set of lists (the caller has cleared the buckets): `steps` are
/// that set's `prepare`, `count`, `scatter` and `rank` (the contacts', or with
/// CCD the impacts'); the bucket scan is the same for both. Into the frame's `shared` pass, or
/// a pass of its own, or with `PassMode::PerStage` one timestamped pass per step.
#[allow(clippy::too_many_arguments)]
fn record_order(
    encoder: &mut wgpu::CommandEncoder,
    shared: &mut Option<wgpu::ComputePass<'static>>,
    labels: &OrderLabels,
    mode: PassMode,
    profiler: &mut Option<&mut Profiler>,
    kn: &Kernels<Bound>,
    steps: [&Bound; 4],
    b: &Buffers,
    order: &OrderPlan,
) {
    let [prepare, count, scatter, rank] = steps;
    let run = |pass: &mut wgpu::ComputePass<'_>, step: usize| match step {
        0 => prepare.dispatch(pass, 0, ONE),
        1 => count.dispatch_indirect(pass, &b.args, ORDER_ARGS),
        2 => {
            kn.scan_blocks.dispatch(pass, 0, order.blocks);
            kn.scan_sums.dispatch(pass, 0, ONE);
            kn.scan_add.dispatch(pass, 0, order.blocks);
        }
        3 => scatter.dispatch_indirect(pass, &b.args, ORDER_ARGS),
        _ => rank.dispatch_indirect(pass, &b.args, ORDER_ARGS),
    };
    if let Some(pass) = shared {
        (0..labels.steps.len()).for_each(|i| run(pass, i));
    } else if mode == PassMode::PerStage {
        for (i, label) in labels.steps.iter().enumerate() {
            run(&mut Profiler::begin_pass(encoder, label, profiler), i);
        }
    } else {
        let mut pass = Profiler::begin_pass(encoder, labels.pass, profiler);
        (0..labels.steps.len()).for_each(|i| run(&mut pass, i));
    }
}

/// The frame's `shared` pass when it has one, else a pass of its own (held in `own`, ended
/// when the caller drops it).
fn stage_pass<'a>(
    encoder: &mut wgpu::CommandEncoder,
    label: &'static str,
    profiler: &mut Option<&mut Profiler>,
    shared: &'a mut Option<wgpu::ComputePass<'static>>,
    own: &'a mut Option<wgpu::ComputePass<'static>>,
) -> &'a mut wgpu::ComputePass<'static> {
    match shared {
        Some(pass) => pass,
        None => own.insert(Profiler::begin_pass(encoder, label, profiler)),
    }
}

fn wide(threads: u32) -> Dispatch {
    Dispatch {
        slot: 0,
        groups: fold_groups(threads, WG_WIDE),
    }
}

impl Detector {
    /// Records the build (once per topology, or to rebuild a stale tree): centroids, ownership,
    /// then per level centroid bounds, longest axis, sort and subdivision, the bottom ten
    /// levels in one `subtree` dispatch. Call [`Detector::record_frame`] after it for contacts.
    pub fn record_build(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        mode: PassMode,
        profiler: Option<&mut Profiler>,
    ) {
        let mut profiler = profiler;
        self.record_build_until(encoder, mode, profiler.as_deref_mut(), None);
        // Moved obstacles' trees are as stale as the cloth's: rebuilt with it.
        for o in self.obstacles.iter_mut().filter(|o| o.moving || o.dirty) {
            o.built = false;
        }
        self.record_obstacle_builds(encoder, mode, profiler);
        self.built = true;
        // A new tree: the next observed frame sets the rebuild policy's baseline.
        self.visits_at_build = None;
    }

    /// The build, stopped right after the sort of level `stop` (stage tests read the keys).
    /// Stopping needs a plan without `axis_split`, whose detector has no per-level layouts.
    pub fn record_build_until(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        mode: PassMode,
        mut profiler: Option<&mut Profiler>,
        stop: Option<u32>,
    ) {
        assert!(
            stop.is_none() || self.plan.axis_split.is_none(),
            "record_build_until: a stopped build sorts per level; this plan splits by axis"
        );
        record_tree(
            encoder,
            mode,
            &mut profiler,
            stop,
            (&self.plan, &self.buffers, &self.kernels),
        );
    }

    /// Builds every obstacle tree not built yet or asked to be rebuilt (static ones stay as
    /// built) and leaves its boxes to the frame's refit: that one runs after the frame clears
    /// the counters, so a non-finite position it meets is reported (a refit here, in a build
    /// recorded before the frame, had its flag cleared).
    fn record_obstacle_builds(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        mode: PassMode,
        mut profiler: Option<&mut Profiler>,
    ) {
        for o in self.obstacles.iter_mut().filter(|o| !o.built) {
            record_tree(
                encoder,
                mode,
                &mut profiler,
                None,
                (&o.plan, &o.buffers, &o.kernels),
            );
            o.built = true;
            o.dirty = true;
        }
    }

    /// Records one frame: refit (chunks of levels, deepest first; swept boxes with CCD),
    /// traversal, narrow phase, the continuous tests (with [`Config::ccd`](crate::Config::ccd)),
    /// the canonical ordering of the records (with [`Config::order_on_gpu`](crate::Config::order_on_gpu)
    /// off, only the frame's `FLAG_UNORDERED`), then with obstacles the refit of moved ones and
    /// `cloth_object` per obstacle, and a copy of the counters into a ring
    /// slot of their own (read with [`Detector::map_counts`] + [`Detector::try_counts`], or
    /// [`Detector::counts`]). Allocates nothing, unless more frames are in flight than the ring
    /// has slots (it then grows by one). The self-contact stages share one compute pass; with a
    /// `profiler` each gets a timestamped pass of its own (and each step of the ordering with
    /// [`Detector::set_frame_pass_mode`]`(PassMode::PerStage)`).
    ///
    /// # Panics
    /// If [`Detector::record_build`] was never recorded.
    pub fn record_frame(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        mut profiler: Option<&mut Profiler>,
    ) -> FrameId {
        assert!(
            self.built,
            "record_build must be recorded before record_frame"
        );
        let (b, kn) = (&self.buffers, &self.kernels);
        let k = self.plan.shape.triangles;
        encoder.clear_buffer(&b.counters, 0, None);
        let ordered = self.config.order_on_gpu;
        if k > 0 {
            if ordered {
                encoder.clear_buffer(&b.buckets, 0, None);
            }
            // Without timestamps every stage shares one pass: a pass costs far more than a
            // dispatch (~15 against ~3 µs on the H100, ../shared/GPU.md), and the dispatches
            // inside one are still ordered and synchronised.
            let mode = self.frame_mode;
            let mut shared = (profiler.is_none() && mode == PassMode::Fused)
                .then(|| Profiler::begin_pass(encoder, "selvedge.frame", &mut None));
            {
                let mut own = None;
                let label = "selvedge.refit";
                let pass = stage_pass(encoder, label, &mut profiler, &mut shared, &mut own);
                let refit = match &self.ccd_kernels {
                    Some(ccd) => &ccd.refit_swept,
                    None => &kn.refit,
                };
                record_refit(pass, &self.plan, refit);
            }
            {
                let mut own = None;
                let label = "selvedge.traverse";
                let pass = stage_pass(encoder, label, &mut profiler, &mut shared, &mut own);
                let groups = fold_groups(k, WG_TRAVERSE);
                let traverse = match self.plan.traverse_wide {
                    true => &kn.traverse_wide,
                    false => &kn.traverse,
                };
                traverse.dispatch(pass, 0, Dispatch { slot: 0, groups });
            }
            {
                let mut own = None;
                let label = "selvedge.narrow_phase";
                let pass = stage_pass(encoder, label, &mut profiler, &mut shared, &mut own);
                // One thread turns the pair count into the indirect grid.
                kn.narrow_prepare.dispatch(pass, 0, ONE);
                kn.narrow_phase.dispatch_indirect(pass, &b.args, 0);
            }
            if let Some(ccd) = &self.ccd_kernels {
                // The same pairs, on the grid narrow_prepare wrote.
                let mut own = None;
                let label = "selvedge.ccd";
                let pass = stage_pass(encoder, label, &mut profiler, &mut shared, &mut own);
                ccd.ccd.dispatch_indirect(pass, &b.args, 0);
            }
            if ordered {
                let contacts = [
                    &kn.order_prepare,
                    &kn.order_count,
                    &kn.order_scatter,
                    &kn.order_rank,
                ];
                record_order(
                    encoder,
                    &mut shared,
                    &CONTACT_ORDER,
                    mode,
                    &mut profiler,
                    kn,
                    contacts,
                    b,
                    &self.order,
                );
            } else {
                // The records stay as the narrow phase wrote them; the flag tells every reader.
                let mut own = None;
                let label = CONTACT_ORDER.pass;
                let pass = stage_pass(encoder, label, &mut profiler, &mut shared, &mut own);
                kn.mark_unordered.dispatch(pass, 0, ONE);
            }
            // The buckets are cleared again for the impacts: outside any pass.
            drop(shared);
            if let Some(ccd) = self.ccd_kernels.as_ref().filter(|_| ordered) {
                // The impact lists, the same way.
                let impacts = [
                    &ccd.order_prepare,
                    &ccd.order_count,
                    &ccd.order_scatter,
                    &ccd.order_rank,
                ];
                encoder.clear_buffer(&b.buckets, 0, None);
                record_order(
                    encoder,
                    &mut None,
                    &IMPACT_ORDER,
                    mode,
                    &mut profiler,
                    kn,
                    impacts,
                    b,
                    &self.order,
                );
            }
        }
        if k > 0 && !self.obstacles.is_empty() {
            self.record_cloth_object(encoder, &mut profiler);
        }
        let device = self.device.clone();
        let slot = self.claim_slot(&device);
        encoder.copy_buffer_to_buffer(&self.buffers.counters, 0, &slot, 0, COUNTERS_BYTES);
        self.last_frame()
    }
}

impl Detector {
    /// Obstacles not built yet are built; moving (or rewritten) ones refitted; then per obstacle
    /// the two-tree traversal, its pair range and the narrow phase over that range.
    fn record_cloth_object(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        profiler: &mut Option<&mut Profiler>,
    ) {
        self.record_obstacle_builds(encoder, PassMode::Fused, profiler.as_deref_mut());
        if self.obstacles.iter().any(|o| o.moving || o.dirty) {
            let mut pass = Profiler::begin_pass(encoder, "selvedge.refit", profiler);
            for o in self.obstacles.iter_mut().filter(|o| o.moving || o.dirty) {
                record_refit(&mut pass, &o.plan, o.refit_kernel());
                o.dirty = false;
            }
        }
        let k = self.plan.shape.triangles;
        let mut pass = Profiler::begin_pass(encoder, "selvedge.cloth_object", profiler);
        for (i, o) in self.obstacles.iter().enumerate() {
            let kn = o.object.as_ref().expect("cloth_object bound");
            let groups = fold_groups(k, WG_TRAVERSE);
            kn.traverse
                .dispatch(&mut pass, 0, Dispatch { slot: 0, groups });
            kn.prepare.dispatch(&mut pass, 0, ONE);
            let grid = 16 * (i as u64 + 1);
            kn.narrow_phase
                .dispatch_indirect(&mut pass, &self.object.args, grid);
            if let Some(ccd) = &o.object_ccd {
                // The continuous tests over the same pairs, on the same grid.
                for k in ccd.iter() {
                    k.dispatch_indirect(&mut pass, &self.object.args, grid);
                }
            }
        }
        drop(pass);
        // cloth_object_order over the cloth's buckets, with canonical_order's scan; with CCD
        // again over the impact lists (their own uniform and bind groups).
        if !self.config.order_on_gpu {
            return;
        }
        let kn = self.obstacles[0]
            .object
            .as_ref()
            .expect("cloth_object bound");
        let label = "selvedge.cloth_object_order";
        self.record_object_order(encoder, label, profiler, kn);
        if let Some(kn) = &self.impact_order {
            let label = "selvedge.cloth_object_ccd_order";
            self.record_object_order(encoder, label, profiler, kn);
        }
    }
}

impl Detector {
    /// One `cloth_object_order` pass over the lists `kn` is bound to: the cloth's buckets
    /// cleared, count, canonical_order's scan, scatter, rank and check.
    fn record_object_order(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        label: &'static str,
        profiler: &mut Option<&mut Profiler>,
        kn: &ObjectKernels<Bound>,
    ) {
        let (b, cloth, order, args) =
            (&self.buffers, &self.kernels, &self.order, &self.object.args);
        encoder.clear_buffer(&b.buckets, 0, None);
        let mut pass = Profiler::begin_pass(encoder, label, profiler);
        kn.order_prepare.dispatch(&mut pass, 0, ONE);
        kn.order_count.dispatch_indirect(&mut pass, args, 0);
        cloth.scan_blocks.dispatch(&mut pass, 0, order.blocks);
        cloth.scan_sums.dispatch(&mut pass, 0, ONE);
        cloth.scan_add.dispatch(&mut pass, 0, order.blocks);
        kn.order_scatter.dispatch_indirect(&mut pass, args, 0);
        kn.order_rank.dispatch_indirect(&mut pass, args, 0);
        kn.order_check.dispatch_indirect(&mut pass, args, 0);
    }
}

/// One mesh's tree: its plan, buffers and the stages bound over them.
type Tree<'a> = (&'a Plan, &'a Buffers, &'a Kernels<Bound>);

/// The tree build of one mesh (the cloth's or an obstacle's), stopped after the sort of level
/// `stop` when given.
fn record_tree(
    encoder: &mut wgpu::CommandEncoder,
    mode: PassMode,
    profiler: &mut Option<&mut Profiler>,
    stop: Option<u32>,
    tree: Tree<'_>,
) {
    let (plan, b, kn) = tree;
    let k = plan.shape.triangles;
    encoder.clear_buffer(&b.node_bounds, 0, None);
    encoder.clear_buffer(&b.vertex_owner, 0, None);
    encoder.clear_buffer(&b.edge_owner, 0, None);
    if k == 0 {
        return;
    }
    {
        let mut pass = Profiler::begin_pass(encoder, "selvedge.centroid_aabb", profiler);
        let groups = [fold_groups(plan.shape.virtual_len, WG_WIDE)[0], 1];
        kn.centroids
            .dispatch(&mut pass, 0, Dispatch { slot: 0, groups });
    }
    {
        let mut pass = Profiler::begin_pass(encoder, "selvedge.r_triangle", profiler);
        kn.r_triangle_claim.dispatch(&mut pass, 0, wide(k));
        kn.r_triangle_mark.dispatch(&mut pass, 0, wide(k));
    }
    // Fused, passes 1.. of radix_sort add into their histograms (split_scan's first words).
    if let Some(split) = plan.axis_split.as_ref().filter(|s| s.fused_histograms) {
        let h = split.histogram_bytes;
        encoder.clear_buffer(&b.split_scan, h, Some((split.radix.len() as u64 - 1) * h));
    }
    let mut fused = (mode == PassMode::Fused)
        .then(|| Profiler::begin_pass(encoder, "selvedge.build_levels", profiler));
    // In PerStage mode each stage of each level gets its own timestamped pass.
    let mut pass_for = |label: &'static str,
                        encoder: &mut wgpu::CommandEncoder,
                        fused: &mut Option<wgpu::ComputePass<'static>>,
                        f: &mut dyn FnMut(&mut wgpu::ComputePass<'_>)| {
        match fused {
            Some(pass) => f(pass),
            None => f(&mut Profiler::begin_pass(encoder, label, profiler)),
        }
    };
    // The bottom levels go to one `subtree` dispatch, except for stage tests that stop
    // after a level's sort (they read that level's keys, which `subtree` keeps on chip).
    let subtree = plan.subtree.filter(|_| stop.is_none());
    let levels = match subtree {
        Some(_) => plan.per_level(),
        None => &plan.levels[..],
    };
    // Above subtree, from one sort per axis: per level axis_split's flags -> scatter.
    if let Some(split) = plan.axis_split.as_ref().filter(|_| subtree.is_some()) {
        pass_for("selvedge.radix_sort", encoder, &mut fused, &mut |p| {
            // Pass p reads the array pass p - 1 wrote: the bind groups swap them by parity.
            // Fused, pass 0's histograms are counted and each scatter counts the next pass's.
            for (pass, &d) in split.radix.iter().enumerate() {
                if pass == 0 || !split.fused_histograms {
                    kn.radix_count.dispatch(p, pass % 2, d);
                }
                kn.radix_scatter.dispatch(p, pass % 2, d);
            }
        });
        for lp in levels {
            let parity = (lp.level % 2) as usize;
            let at = |groups| Dispatch {
                slot: lp.slot,
                groups,
            };
            pass_for("selvedge.axis_split", encoder, &mut fused, &mut |p| {
                kn.split_flags.dispatch(p, parity, at(split.flags));
                kn.split_scatter.dispatch(p, parity, at(split.scatter));
            });
        }
    }
    // Per level: centroid_aabb.bounds -> longest_axis -> bitonic_sort -> subdivide.
    let levels = if plan.axis_split.is_some() && subtree.is_some() {
        &[][..]
    } else {
        levels
    };
    for lp in levels {
        let parity = (lp.level % 2) as usize;
        let at = |groups| Dispatch {
            slot: lp.slot,
            groups,
        };
        pass_for("selvedge.centroid_aabb", encoder, &mut fused, &mut |p| {
            kn.bounds.dispatch(p, parity, at(lp.slot_groups))
        });
        pass_for("selvedge.longest_axis", encoder, &mut fused, &mut |p| {
            kn.longest_axis.dispatch(p, parity, at(lp.node_groups))
        });
        pass_for("selvedge.bitonic_sort", encoder, &mut fused, &mut |p| {
            record_sort(p, parity, &lp.sort, kn)
        });
        if stop == Some(lp.level) {
            return;
        }
        pass_for("selvedge.subdivide", encoder, &mut fused, &mut |p| {
            kn.subdivide.dispatch(p, parity, at(lp.slot_groups))
        });
    }
    if let Some((first, d)) = subtree {
        // After axis_split its last level's arrays (parity first % 2's AxisKeys) are the input.
        let entry = match plan.axis_split.is_some() {
            true => &kn.subtree_axes,
            false => &kn.subtree,
        };
        pass_for("selvedge.subtree", encoder, &mut fused, &mut |p| {
            entry.dispatch(p, (first % 2) as usize, d)
        });
    }
}

/// Refit of one mesh's tree (chunks of levels, deepest first), into an open pass, with
/// `kernel`: `refit`, or CCD's `refit_swept` over swept boxes.
fn record_refit(pass: &mut wgpu::ComputePass<'_>, plan: &Plan, kernel: &Bound) {
    for &d in &plan.refit {
        kernel.dispatch(pass, 0, d);
    }
}

/// One level's bitonic sort steps.
fn record_sort(
    pass: &mut wgpu::ComputePass<'_>,
    parity: usize,
    steps: &[SortStep],
    kn: &Kernels<Bound>,
) {
    for step in steps {
        match *step {
            SortStep::Local(d) => kn.sort_local.dispatch(pass, parity, d),
            SortStep::Global(d) => kn.merge_global.dispatch(pass, parity, d),
        }
    }
}
