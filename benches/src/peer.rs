//! The peer crate: parry3d's BVH over the same inflated boxes (binned build + parallel
//! self-traversal), against selvedge's broad phase on the CPU and the GPU.

use std::time::{Duration, Instant};

use crate::rows::{ms, PeerRow};
use crate::timing::{median, GpuTimes};
use selvedge::{Contacts, Mesh};

/// One size: parry3d's build + traversal (median of 4) and whether its pairs equal ours.
/// `cpu`: the CPU path's broad phase (build + refit + traverse).
pub(crate) fn row(mesh: &Mesh, h: f32, found: &Contacts, t: &GpuTimes, cpu: Duration) -> PeerRow {
    use parry3d::bounding_volume::Aabb;
    use parry3d::math::Vector;
    use parry3d::partitioning::{Bvh, BvhBuildStrategy};
    let boxes: Vec<Aabb> = mesh
        .triangles
        .iter()
        .map(|t| {
            let (lo, hi) = selvedge::cpu::refit::triangle_box(
                t.map(|v| mesh.positions[v as usize]),
                h * 0.5,
                selvedge::low_level::types::PAD_REL,
            );
            Aabb::new(
                Vector::new(lo[0], lo[1], lo[2]),
                Vector::new(hi[0], hi[1], hi[2]),
            )
        })
        .collect();
    let mut times = vec![];
    let mut pairs = vec![];
    for _ in 0..4 {
        let t0 = Instant::now();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        pairs = bvh.traverse_bvtt_single_tree_parallel::<false>();
        times.push(t0.elapsed());
    }
    let mut ours: Vec<(u32, u32)> = found.pair_keys();
    let mut theirs: Vec<(u32, u32)> = pairs.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    ours.sort_unstable();
    theirs.sort_unstable();
    theirs.dedup();
    let gpu_bp = if t.has_timestamps {
        t.pass("selvedge.refit") + t.pass("selvedge.traverse")
    } else {
        t.frame_wall.median
    };
    PeerRow {
        triangles: mesh.num_triangles(),
        parry_ms: ms(median(times)),
        cpu_ms: ms(cpu),
        gpu_ms: ms(gpu_bp),
        gpu_rebuild_ms: ms(t.build().median + gpu_bp),
        same_pairs: ours == theirs,
        pairs: ours.len(),
    }
}
