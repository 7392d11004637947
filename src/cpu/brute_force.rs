//! The f64 oracle: every triangle pair, vertex–face and edge–edge pair tested exactly against h,
//! independent of the BVH. Candidates are culled only by an exact test (an x-sorted sweep: a
//! pair further than h apart on x cannot be within h), so the result is the O(n^2) answer.
//!
//! Its distances come from [`distance`], a formulation of its own (not the shared body the f32
//! mirror and the WGSL use), so agreement between them tests that body too.

use glam::DVec3;
use rayon::prelude::*;

pub mod ccd;
mod cloth_object;
pub mod distance;

pub use cloth_object::{cloth_object, ObjectOracle};

use crate::mesh::Mesh;
use crate::topology::Topology;
use distance::{point_triangle, segment_segment};

/// Everything within `h + band`, with its exact measure (box gap or distance) in f64.
#[derive(Clone, Debug, Default)]
pub struct Oracle {
    pub h: f64,
    pub pairs: Vec<((u32, u32), f64)>,
    pub vertex_face: Vec<((u32, u32), f64)>,
    pub edge_edge: Vec<([u32; 4], f64)>,
}

#[derive(Clone, Copy)]
struct Item {
    lo: DVec3,
    hi: DVec3,
    id: u32,
}

fn boxes<const N: usize>(pts: impl Iterator<Item = [DVec3; N]>) -> Vec<Item> {
    let mut items: Vec<Item> = pts
        .enumerate()
        .map(|(id, p)| Item {
            lo: p.iter().fold(DVec3::INFINITY, |a, &b| a.min(b)),
            hi: p.iter().fold(DVec3::NEG_INFINITY, |a, &b| a.max(b)),
            id: id as u32,
        })
        .collect();
    items.sort_by(|a, b| a.lo.x.total_cmp(&b.lo.x).then(a.id.cmp(&b.id)));
    items
}

/// Largest per-axis gap between two boxes (<= 0 when they overlap).
fn gap(a: &Item, b: &Item) -> f64 {
    (a.lo - b.hi).max(b.lo - a.hi).max_element()
}

/// Pairs of items (either order) whose boxes are within `reach` on every axis.
fn sweep<F, T>(items: &[Item], reach: f64, f: F) -> Vec<T>
where
    F: Fn(&Item, &Item, f64) -> Option<T> + Sync,
    T: Send,
{
    (0..items.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            let a = &items[i];
            let f = &f;
            items[i + 1..]
                .iter()
                .take_while(move |b| b.lo.x - a.hi.x <= reach)
                .filter_map(move |b| {
                    let g = gap(a, b);
                    if g <= reach {
                        f(a, b, g)
                    } else {
                        None
                    }
                })
        })
        .collect()
}

/// The mesh's positions in f64, as the oracle measures them.
pub fn positions_f64(mesh: &Mesh) -> Vec<DVec3> {
    mesh.positions
        .iter()
        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect()
}

/// Distance from vertex `v` to triangle `t`, in f64 ([`distance::point_triangle`]).
pub fn vf_distance(p: &[DVec3], v: u32, t: [u32; 3]) -> f64 {
    let at = |i: u32| p[i as usize];
    point_triangle(at(v), at(t[0]), at(t[1]), at(t[2]))
}

/// Distance between edges `a` and `b`, in f64 ([`distance::segment_segment`]).
pub fn ee_distance(p: &[DVec3], a: [u32; 2], b: [u32; 2]) -> f64 {
    let at = |i: u32| p[i as usize];
    segment_segment(at(a[0]), at(a[1]), at(b[0]), at(b[1]))
}

/// All contacts within `h + band`.
pub fn contacts(mesh: &Mesh, topo: &Topology, h: f64, band: f64) -> Oracle {
    let p = positions_f64(mesh);
    let reach = h + band;
    let tris = &topo.triangles;
    let tri_items = boxes(tris.iter().map(|t| t.map(|v| p[v as usize])));
    let mut pairs = sweep(&tri_items, reach, |a, b, g| {
        Some(((a.id.min(b.id), a.id.max(b.id)), g))
    });
    pairs.par_sort_by_key(|x| x.0);

    // Vertex–face: points are degenerate boxes in the same sweep.
    // Vertices no triangle uses are not part of the surface: they take no part.
    let mut used = vec![false; p.len()];
    tris.iter().flatten().for_each(|&v| used[v as usize] = true);
    let mut items: Vec<Item> = tri_items.clone();
    let nt = tris.len() as u32;
    items.extend(
        p.iter()
            .enumerate()
            .filter(|(v, _)| used[*v])
            .map(|(v, &q)| Item {
                lo: q,
                hi: q,
                id: nt + v as u32,
            }),
    );
    items.sort_by(|a, b| a.lo.x.total_cmp(&b.lo.x).then(a.id.cmp(&b.id)));
    let mut vertex_face = sweep(&items, reach, |a, b, _| {
        let (f, v) = match (a.id < nt, b.id < nt) {
            (true, false) => (a.id, b.id - nt),
            (false, true) => (b.id, a.id - nt),
            _ => return None,
        };
        let t = tris[f as usize];
        if t.contains(&v) {
            return None;
        }
        let d = vf_distance(&p, v, t);
        (d <= reach).then_some(((v, f), d))
    });
    vertex_face.par_sort_by_key(|x| x.0);

    let edge_items = boxes(
        topo.edges
            .iter()
            .map(|e| [p[e[0] as usize], p[e[1] as usize]]),
    );
    let edges = &topo.edges;
    let mut edge_edge = sweep(&edge_items, reach, |a, b, _| {
        let (ea, eb) = (edges[a.id as usize], edges[b.id as usize]);
        if ea.iter().any(|v| eb.contains(v)) {
            return None;
        }
        let d = ee_distance(&p, ea, eb);
        let (lo, hi) = if ea < eb { (ea, eb) } else { (eb, ea) };
        (d <= reach).then_some(([lo[0], lo[1], hi[0], hi[1]], d))
    });
    edge_edge.par_sort_by_key(|x| x.0);
    Oracle {
        h,
        pairs,
        vertex_face,
        edge_edge,
    }
}
