//! Validators as library functions: tree topology after subdivision, boxes after refit, the
//! traversal's depth bound, and contact sets against the f64 oracle. Tests call them on GPU
//! output; they return a description of the first violation.

use std::collections::HashSet;

use crate::contacts::{ClothObjectContacts, Contacts, RawContacts};
use crate::cpu::brute_force::{ObjectOracle, Oracle};
use crate::mesh::Mesh;
use crate::sizes::{TreeShape, TRAVERSE_STACK};
use crate::types::{Node, NONE};

/// The subdivision is a complete binary tree in heap layout over k leaves: the root holds all
/// ranks, children split their parent's range (left first), every leaf holds one triangle, the
/// leaves are exactly heap indices k-1..2k-2, each triangle appears once.
///
/// # Errors
/// The first violation found.
pub fn tree_topology(
    shape: &TreeShape,
    node_range: &[[u32; 2]],
    leaf_tri: &[u32],
) -> Result<(), String> {
    let k = shape.triangles as usize;
    if k == 0 {
        return Ok(());
    }
    if node_range[0] != [0, k as u32] {
        return Err(format!("root range {:?}, expected [0, {k}]", node_range[0]));
    }
    for n in 0..k - 1 {
        let [s, c] = node_range[n];
        let (l, r) = (node_range[2 * n + 1], node_range[2 * n + 2]);
        if l[0] != s || r[0] != s + l[1] || l[1] + r[1] != c || l[1] == 0 || r[1] == 0 {
            return Err(format!(
                "node {n} {:?} does not split into {l:?} + {r:?}",
                node_range[n]
            ));
        }
        if l[1] < r[1] {
            return Err(format!(
                "node {n}: left child smaller than right ({l:?} < {r:?})"
            ));
        }
    }
    if let Some(n) = (k - 1..2 * k - 1).find(|&n| node_range[n][1] != 1) {
        return Err(format!("leaf {n} holds {} triangles", node_range[n][1]));
    }
    let mut seen = vec![false; k];
    for (i, &t) in leaf_tri.iter().enumerate() {
        if t as usize >= k || std::mem::replace(&mut seen[t as usize], true) {
            return Err(format!("leaf {i}: triangle {t} out of range or repeated"));
        }
    }
    if shape.depth() > TRAVERSE_STACK {
        return Err(format!(
            "depth {} exceeds the traversal stack {TRAVERSE_STACK}",
            shape.depth()
        ));
    }
    Ok(())
}

/// Every internal node's box contains its children's, ranks are the right child's, and every
/// leaf box contains its triangle's vertices.
///
/// # Errors
/// The first violation found.
pub fn tree_boxes(
    nodes: &[Node],
    positions: &[[f32; 3]],
    triangles: &[[u32; 3]],
) -> Result<(), String> {
    let k = triangles.len();
    for n in 0..k.saturating_sub(1) {
        let nd = &nodes[n];
        for c in [2 * n + 1, 2 * n + 2] {
            let ch = &nodes[c];
            if (0..3).any(|i| nd.lo[i] > ch.lo[i] || nd.hi[i] < ch.hi[i]) {
                return Err(format!("node {n} {nd:?} does not contain child {c} {ch:?}"));
            }
        }
        if nd.rank != nodes[2 * n + 2].rank || nd.tri != NONE {
            return Err(format!("node {n}: rank/tri {nd:?}"));
        }
    }
    for (n, nd) in nodes.iter().enumerate().skip(k.saturating_sub(1)) {
        for &v in &triangles[nd.tri as usize] {
            let p = positions[v as usize];
            if (0..3).any(|i| p[i] < nd.lo[i] || p[i] > nd.hi[i]) {
                return Err(format!("leaf {n} box {nd:?} misses vertex {v} {p:?}"));
            }
        }
    }
    Ok(())
}

/// No record repeats another's indices.
///
/// # Errors
/// The number of duplicates.
pub fn contacts_unique(raw: &RawContacts) -> Result<(), String> {
    match raw.duplicates() {
        0 => Ok(()),
        d => Err(format!("{d} duplicate records")),
    }
}

/// Outcome of comparing found contacts with the oracle.
#[derive(Clone, Debug, Default)]
pub struct Comparison {
    /// Sure contacts (measure <= h - band; pairs: gap <= h) that were not found.
    pub missing: Vec<String>,
    /// Found contacts with measure > h + band (or unknown to the oracle).
    pub extra: Vec<String>,
    /// Oracle entries inside the band (either answer accepted), and how many were found. Against
    /// a reference set: the differences inside the band.
    pub borderline: usize,
    pub borderline_found: usize,
    /// Oracle entries at or below the sure threshold (against a reference set: its entries).
    pub sure: usize,
}

impl Comparison {
    pub fn is_exact(&self) -> bool {
        self.missing.is_empty() && self.extra.is_empty()
    }
}

/// The borderline band for meshes tested together (a cloth and its obstacles): a few f32 ulps of
/// the scene scale, the largest |coordinate| of a vertex some triangle uses + h. A vertex no
/// triangle uses takes part in no test, so a stray one far away does not widen the band.
pub fn band(meshes: &[&Mesh], h: f32) -> f64 {
    let scale = meshes
        .iter()
        .flat_map(|m| {
            m.triangles
                .iter()
                .flatten()
                .map(|&v| m.positions[v as usize])
        })
        .flatten()
        .fold(0.0f32, |m, x| m.max(x.abs())) as f64
        + h as f64;
    64.0 * f32::EPSILON as f64 * scale
}

fn compare_set<K: std::hash::Hash + Eq + Copy + std::fmt::Debug>(
    found: &[K],
    oracle: &[(K, f64)],
    sure_below: f64,
    allowed_below: f64,
    what: &str,
    out: &mut Comparison,
) {
    let found: HashSet<K> = found.iter().copied().collect();
    let mut known = HashSet::new();
    for (k, m) in oracle {
        known.insert(*k);
        if *m <= sure_below {
            out.sure += 1;
            if !found.contains(k) {
                out.missing.push(format!("{what} {k:?} (measure {m:e})"));
            }
        } else if *m <= allowed_below {
            out.borderline += 1;
            out.borderline_found += found.contains(k) as usize;
        } else if found.contains(k) {
            out.extra.push(format!("{what} {k:?} (measure {m:e})"));
        }
    }
    for k in found.iter().filter(|k| !known.contains(*k)) {
        out.extra
            .push(format!("{what} {k:?} (not within h + band)"));
    }
}

/// Exact set comparison against the oracle, accepting either answer only inside the band:
/// pairs with gap in (h, h + band], contacts with distance in (h - band, h + band].
pub fn compare_with_oracle(found: &Contacts, oracle: &Oracle, band: f64) -> Comparison {
    let h = oracle.h;
    let mut out = Comparison::default();
    compare_set(
        &found.pair_keys(),
        &oracle.pairs,
        h,
        h + band,
        "pair",
        &mut out,
    );
    compare_set(
        &found.vf_keys(),
        &oracle.vertex_face,
        h - band,
        h + band,
        "vertex-face",
        &mut out,
    );
    compare_set(
        &found.ee_keys(),
        &oracle.edge_edge,
        h - band,
        h + band,
        "edge-edge",
        &mut out,
    );
    out
}

/// [`compare_with_oracle`] for cloth–object contacts, with the same band.
pub fn compare_cloth_object(
    found: &ClothObjectContacts,
    oracle: &ObjectOracle,
    band: f64,
) -> Comparison {
    let h = oracle.h;
    let mut out = Comparison::default();
    let (lo, hi) = (h - band, h + band);
    compare_set(
        &found.vf_keys(),
        &oracle.vertex_face,
        lo,
        hi,
        "cloth-object vertex-face",
        &mut out,
    );
    compare_set(
        &found.fv_keys(),
        &oracle.face_vertex,
        lo,
        hi,
        "cloth-object face-vertex",
        &mut out,
    );
    compare_set(
        &found.ee_keys(),
        &oracle.edge_edge,
        lo,
        hi,
        "cloth-object edge-edge",
        &mut out,
    );
    out
}

/// Compares `found` with a reference set computed another way (the CPU path, on meshes too big
/// for the oracle). Each contact in one set and not the other is measured exactly in f64:
/// missing (only in the reference) counts when its measure is sure (pairs: gap <= h; contacts:
/// distance <= h - band), extra (only in `found`) when it is beyond h + band; every other
/// difference lies inside the band. Contacts in both sets are not re-measured.
pub fn compare_with_reference(
    found: &Contacts,
    reference: &Contacts,
    mesh: &Mesh,
    h: f64,
    band: f64,
) -> Comparison {
    use crate::cpu::brute_force::{ee_distance, positions_f64, vf_distance};
    let p = positions_f64(mesh);
    let tri_box = |t: u32| {
        let v = mesh.triangles[t as usize].map(|i| p[i as usize]);
        (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]))
    };
    let pair_gap = |&(a, b): &(u32, u32)| {
        let (alo, ahi) = tri_box(a);
        let (blo, bhi) = tri_box(b);
        (alo - bhi).max(blo - ahi).max_element()
    };
    let vf_dist = |&(v, f): &(u32, u32)| vf_distance(&p, v, mesh.triangles[f as usize]);
    let ee_dist = |e: &[u32; 4]| ee_distance(&p, [e[0], e[1]], [e[2], e[3]]);
    let mut out = Comparison::default();
    diff_set(
        &found.pair_keys(),
        &reference.pair_keys(),
        pair_gap,
        h,
        h + band,
        "pair",
        &mut out,
    );
    diff_set(
        &found.vf_keys(),
        &reference.vf_keys(),
        vf_dist,
        h - band,
        h + band,
        "vertex-face",
        &mut out,
    );
    diff_set(
        &found.ee_keys(),
        &reference.ee_keys(),
        ee_dist,
        h - band,
        h + band,
        "edge-edge",
        &mut out,
    );
    out
}

fn diff_set<K: std::hash::Hash + Eq + Copy + std::fmt::Debug>(
    found: &[K],
    reference: &[K],
    measure: impl Fn(&K) -> f64,
    sure_below: f64,
    allowed_below: f64,
    what: &str,
    out: &mut Comparison,
) {
    let f: HashSet<K> = found.iter().copied().collect();
    let r: HashSet<K> = reference.iter().copied().collect();
    out.sure += r.len();
    for k in r.difference(&f) {
        let m = measure(k);
        if m <= sure_below {
            out.missing.push(format!("{what} {k:?} (measure {m:e})"));
        } else {
            out.borderline += 1;
        }
    }
    for k in f.difference(&r) {
        let m = measure(k);
        if m > allowed_below {
            out.extra.push(format!("{what} {k:?} (measure {m:e})"));
        } else {
            out.borderline += 1;
            out.borderline_found += 1;
        }
    }
}
