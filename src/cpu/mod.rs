//! The CPU path: a shader-shaped mirror of every GPU stage (same inputs, same loop shape, same
//! f32 operations), parallel with rayon. It is the reference the GPU stages are tested against
//! and a usable CPU collision path. `brute_force` is the independent f64 oracle.

pub mod axis_split;
pub mod bitonic_sort;
pub mod brute_force;
pub mod canonical_order;
pub mod ccd;
pub mod centroid_aabb;
pub mod cloth_object;
pub mod cloth_object_ccd;
pub mod longest_axis;
pub mod narrow_phase;
pub mod r_triangle;
pub mod radix_sort;
pub mod refit;
pub mod subdivide;
pub mod traverse;

use crate::contacts::RawContacts;
use crate::error::{Error, Result};
use crate::sizes::{Plan, Schedule, TreeShape};
use crate::topology::{check_positions, check_thickness, Topology};
use crate::types::{Node, NONE, PAD_REL};

/// A per-pair stage's loop (`narrow_phase`, `ccd`): `f` pushes each pair's records onto two
/// lists; the lists of all pairs are concatenated in pair order (in parallel).
pub(crate) fn per_pair<A, B, F>(pairs: &[[u32; 2]], f: F) -> (Vec<A>, Vec<B>)
where
    A: Send,
    B: Send,
    F: Fn(&[u32; 2], &mut Vec<A>, &mut Vec<B>) + Sync + Send,
{
    use rayon::prelude::*;
    pairs
        .par_iter()
        .fold(
            || (Vec::new(), Vec::new()),
            |(mut a, mut b), pr| {
                f(pr, &mut a, &mut b);
                (a, b)
            },
        )
        .reduce(
            || (Vec::new(), Vec::new()),
            |(mut a, mut b), (mut c, mut d)| {
                a.append(&mut c);
                b.append(&mut d);
                (a, b)
            },
        )
}

/// The built tree (topology of the BVH; boxes come from [`refit()`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tree {
    pub centroids: Vec<[f32; 4]>,
    pub node_bounds: Vec<u32>,
    pub node_axis: Vec<u32>,
    pub node_range: Vec<[u32; 2]>,
    pub leaf_tri: Vec<u32>,
    /// Each level's layout right after its sort (for stage tests).
    pub sorted_levels: Vec<Vec<[u32; 2]>>,
}

/// Builds the tree level by level, in the order `Pipeline::record_build` dispatches.
pub fn build(positions: &[[f32; 3]], triangles: &[[u32; 3]], plan: &Plan) -> Tree {
    build_from(positions, triangles, plan, false)
}

/// The same tree the way `plan.axis_split` builds it: every level from one sort per axis and a
/// stable partition per level (`axis_split`, then `subtree.from_axes`; no `sorted_levels`).
pub fn build_axis_split(positions: &[[f32; 3]], triangles: &[[u32; 3]], plan: &Plan) -> Tree {
    build_from(positions, triangles, plan, true)
}

fn build_from(positions: &[[f32; 3]], triangles: &[[u32; 3]], plan: &Plan, split: bool) -> Tree {
    let shape = plan.shape;
    let k = shape.triangles;
    let (centroids, mut keys) = centroid_aabb::centroids(positions, triangles, shape.virtual_len);
    let mut tree = Tree {
        node_bounds: vec![0; 6 * shape.internal_nodes() as usize],
        node_axis: vec![0; shape.internal_nodes() as usize],
        node_range: vec![[0, 0]; shape.nodes as usize],
        leaf_tri: vec![0; k as usize],
        ..Default::default()
    };
    if k == 0 {
        tree.centroids = centroids;
        return tree;
    }
    tree.node_range[0] = [0, k];
    if k == 1 {
        tree.leaf_tri[0] = 0;
    }
    if let (true, Some(_)) = (split, &plan.axis_split) {
        // Every level split as axis_split and then subtree.from_axes do, from one sort per axis.
        let mut axis_keys = radix_sort::sort_axes(k, shape.virtual_len, &centroids);
        let mut next = axis_keys.clone();
        for level in &plan.levels {
            let mut out = axis_split::NodeArrays {
                node_bounds: &mut tree.node_bounds,
                node_axis: &mut tree.node_axis,
                node_range: &mut tree.node_range,
                leaf_tri: &mut tree.leaf_tri,
            };
            let pass = &level.params;
            axis_split::split_level(
                k,
                shape.levels,
                pass,
                &centroids,
                &axis_keys,
                &mut next,
                &mut out,
            );
            std::mem::swap(&mut axis_keys, &mut next);
        }
        tree.centroids = centroids;
        return tree;
    }
    // The GPU builds the bottom levels in one `subtree` dispatch; per level it runs these same
    // steps on blocks that share no node, so one loop over every level mirrors both.
    let mut next = vec![[NONE, NONE]; keys.len()];
    for level in &plan.levels {
        let pass = &level.params;
        centroid_aabb::bounds(pass, &centroids, &keys, &mut tree.node_bounds);
        longest_axis::longest_axis(k, pass, &tree.node_bounds, &mut tree.node_axis);
        bitonic_sort::sort_level(k, pass, &centroids, &tree.node_axis, &mut keys);
        tree.sorted_levels.push(keys.clone());
        subdivide::subdivide(
            k,
            shape.levels,
            pass,
            &keys,
            &mut next,
            &mut tree.node_range,
            &mut tree.leaf_tri,
        );
        std::mem::swap(&mut keys, &mut next);
    }
    tree.centroids = centroids;
    tree
}

/// Refits every node box, level by level deepest first. Returns the nodes and whether
/// every position was finite.
pub fn refit(
    positions: &[[f32; 3]],
    triangles: &[[u32; 3]],
    tree: &Tree,
    plan: &Plan,
    h: f32,
) -> (Vec<Node>, bool) {
    refit_swept(positions, None, triangles, tree, plan, h)
}

/// [`refit()`] on boxes swept from `positions` to `end` when given (CCD).
pub fn refit_swept(
    positions: &[[f32; 3]],
    end: Option<&[[f32; 3]]>,
    triangles: &[[u32; 3]],
    tree: &Tree,
    plan: &Plan,
    h: f32,
) -> (Vec<Node>, bool) {
    let mut nodes = vec![Node::default(); plan.shape.nodes as usize];
    let mut finite = true;
    // Deepest level first, independent of how the GPU groups levels into dispatches.
    for level in (0..=plan.shape.levels).rev() {
        finite &= refit::level(
            level,
            positions,
            end,
            triangles,
            &tree.leaf_tri,
            &tree.node_range,
            h * 0.5,
            PAD_REL,
            &mut nodes,
        );
    }
    (nodes, finite)
}

/// The whole CPU path for one frame, from scratch.
pub struct CpuPipeline {
    pub plan: Plan,
    pub tree: Tree,
    pub owned: Vec<u32>,
    /// Node tests of the last traversal.
    pub visits: u64,
}

impl CpuPipeline {
    /// Builds the tree and ownership (the once-per-topology part).
    pub fn new(topo: &Topology, positions: &[[f32; 3]], ownership: bool) -> Self {
        let plan = Plan::new(TreeShape::new(topo.num_triangles()), Schedule::default());
        let tree = build(positions, &topo.triangles, &plan);
        let owned = r_triangle::owned(
            topo.num_vertices,
            topo.edges.len(),
            &topo.triangles,
            &topo.tri_edges,
            ownership,
        );
        Self {
            plan,
            tree,
            owned,
            visits: 0,
        }
    }

    /// Refit, traverse and narrow phase at `positions` (the per-frame part).
    ///
    /// # Errors
    /// As the GPU path: a count other than the mesh's vertices ([`Error::PositionCount`]),
    /// non-finite positions, `h` negative or not finite. Never a smaller answer.
    pub fn frame(
        &mut self,
        topo: &Topology,
        positions: &[[f32; 3]],
        h: f32,
    ) -> Result<RawContacts> {
        check_frame(topo, &[positions], h)?;
        let (nodes, _) = refit(positions, &topo.triangles, &self.tree, &self.plan, h);
        let (mut pairs, visits) =
            traverse::traverse(&nodes, &topo.triangles, self.plan.traverse_wide);
        self.visits = visits;
        let (vertex_face, edge_edge) = narrow_phase::narrow_phase(
            positions,
            &topo.triangles,
            &topo.tri_edges,
            &self.owned,
            &mut pairs,
            h * h,
        );
        Ok(RawContacts {
            pairs,
            vertex_face,
            edge_edge,
            ..Default::default()
        })
    }

    /// The frame of a step from `start` to `end` with CCD: swept refit, traversal, the narrow
    /// phase at the start and the continuous tests over the step.
    ///
    /// # Errors
    /// As [`CpuPipeline::frame`], for both ends.
    pub fn frame_ccd(
        &mut self,
        topo: &Topology,
        start: &[[f32; 3]],
        end: &[[f32; 3]],
        h: f32,
    ) -> Result<RawContacts> {
        check_frame(topo, &[start, end], h)?;
        let (nodes, _) = refit_swept(start, Some(end), &topo.triangles, &self.tree, &self.plan, h);
        let (mut pairs, visits) =
            traverse::traverse(&nodes, &topo.triangles, self.plan.traverse_wide);
        self.visits = visits;
        let (vertex_face, edge_edge) = narrow_phase::narrow_phase(
            start,
            &topo.triangles,
            &topo.tri_edges,
            &self.owned,
            &mut pairs,
            h * h,
        );
        let (vertex_face_ccd, edge_edge_ccd) =
            ccd::ccd(start, end, &topo.triangles, &self.owned, &pairs, h);
        Ok(RawContacts {
            pairs,
            vertex_face,
            edge_edge,
            vertex_face_ccd,
            edge_edge_ccd,
        })
    }
}

/// The CPU path's inputs checked as the GPU path checks them: each set of positions one per
/// vertex of `topo`, finite, and `h` finite and >= 0 (a negative one shrinks the boxes while h²
/// stays positive: a silent subset).
pub(crate) fn check_frame(topo: &Topology, positions: &[&[[f32; 3]]], h: f32) -> Result<()> {
    check_thickness(h)?;
    for p in positions {
        if p.len() != topo.num_vertices as usize {
            return Err(Error::PositionCount {
                expected: topo.num_vertices as usize,
                got: p.len(),
            });
        }
        check_positions(p)?;
    }
    Ok(())
}
