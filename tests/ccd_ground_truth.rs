//! CCD against Scalable-CCD's public ground truth (issue 12): real simulation steps whose
//! candidate queries were decided exactly (Mathematica). Every pair whose boolean is true must
//! be reported at thickness 0; false positives are counted and printed. Data:
//! ../shared/data/external/scalable-ccd-sample (its README gives the id conventions).
//!
//! The funnel and armadillo scenes run by default; the other three are ignored (about a minute
//! together on lavapipe) and `.ci/run` runs them with `--ignored`.

mod common;

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use common::ccd::gpu_ccd;
use selvedge::Mesh;

fn data(rel: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/external/scalable-ccd-sample")
        .join(rel);
    assert!(
        p.exists(),
        "ground-truth data missing: {} (see ../shared/data/external/README.md)",
        p.display()
    );
    p
}

fn load(rel: &str) -> Mesh {
    selvedge_scenes::mesh_io::load_mesh(&data(rel))
        .unwrap_or_else(|e| panic!("{rel}: {e}"))
        .mesh
}

fn json<T: serde::de::DeserializeOwned>(rel: &str) -> T {
    let text = std::fs::read_to_string(data(rel)).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Unique edges in libigl's `igl::edges` order (column-major over the adjacency matrix's upper
/// triangle: by high vertex, then low), which the box ids number.
fn igl_edges(triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut e: Vec<[u32; 2]> = triangles
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .map(|[a, b]| [a.max(b), a.min(b)])
        .collect();
    e.sort_unstable();
    e.dedup();
    e.into_iter().map(|[hi, lo]| [lo, hi]).collect()
}

/// What one scene measured.
struct Outcome {
    true_vf: usize,
    true_ee: usize,
    /// Ground-truth pairs that collide and were not reported (must be 0).
    missed: usize,
    /// Reported pairs the ground truth decides as no collision.
    false_vf: usize,
    false_ee: usize,
    /// False positives the f64 reference puts within sqrt(3) delta during the step.
    near_false: usize,
    /// Reported pairs outside the ground truth's query set (undecided by it).
    other_vf: usize,
    other_ee: usize,
    /// Of those, the ones the f64 reference puts within sqrt(3) delta during the step.
    other_near: usize,
}

fn scene(dir: &str, t0: &str, t1: &str, frame: &str) -> Outcome {
    let start = load(&format!("{dir}/frames/{t0}"));
    let end = load(&format!("{dir}/frames/{t1}"));
    assert_eq!(
        start.triangles, end.triangles,
        "{dir}: the frames' faces differ"
    );
    let started = std::time::Instant::now();
    let got = gpu_ccd(&start, &end.positions, 0.0);
    eprintln!(
        "{dir}: {} triangles, CCD frame {:.2?}",
        start.triangles.len(),
        started.elapsed()
    );
    let nv = start.num_vertices() as u32;
    let edges = igl_edges(&start.triangles);
    let first_face = nv + edges.len() as u32;
    let vf_pairs: Vec<[u32; 2]> = json(&format!("{dir}/boxes/{frame}vf.json"));
    let vf_truth: Vec<bool> = json(&format!("{dir}/mma_bool/{frame}vf_mma_bool.json"));
    let ee_pairs: Vec<[u32; 2]> = json(&format!("{dir}/boxes/{frame}ee.json"));
    let ee_truth: Vec<bool> = json(&format!("{dir}/mma_bool/{frame}ee_mma_bool.json"));
    assert_eq!(vf_pairs.len(), vf_truth.len());
    assert_eq!(ee_pairs.len(), ee_truth.len());

    let vf_got: HashSet<(u32, u32)> = got.vf_ccd_keys().into_iter().collect();
    let ee_got: HashSet<[u32; 4]> = got.ee_ccd_keys().into_iter().collect();
    let vf_key = |p: &[u32; 2]| (p[0], p[1] - first_face);
    let ee_key = |p: &[u32; 2]| {
        let (a, b) = (edges[(p[0] - nv) as usize], edges[(p[1] - nv) as usize]);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        [lo[0], lo[1], hi[0], hi[1]]
    };
    let mut missed = 0;
    for (p, &truth) in vf_pairs.iter().zip(&vf_truth) {
        if truth && !vf_got.contains(&vf_key(p)) {
            missed += 1;
            eprintln!("{dir}: missed vertex-face {:?}", vf_key(p));
        }
    }
    for (p, &truth) in ee_pairs.iter().zip(&ee_truth) {
        if truth && !ee_got.contains(&ee_key(p)) {
            missed += 1;
            eprintln!("{dir}: missed edge-edge {:?}", ee_key(p));
        }
    }
    let vf_known: HashSet<_> = vf_pairs.iter().map(vf_key).collect();
    let ee_known: HashSet<_> = ee_pairs.iter().map(ee_key).collect();
    let count_false = |pairs: &[[u32; 2]], truth: &[bool], hit: &dyn Fn(&[u32; 2]) -> bool| {
        pairs
            .iter()
            .zip(truth)
            .filter(|(p, &t)| !t && hit(p))
            .count()
    };
    // False positives the f64 reference finds within sqrt(3) delta of each other during the
    // step (the near-misses the README's bound allows).
    let near = |ids: [u32; 4], vf: bool| {
        use selvedge::cpu::brute_force::ccd::{toi, Toi};
        let f = |p: &[[f32; 3]]| ids.map(|i| glam::DVec3::from_array(p[i as usize].map(f64::from)));
        let (s, e) = (f(&start.positions), f(&end.positions));
        let m = s
            .iter()
            .chain(&e)
            .map(|p| p.abs().max_element())
            .fold(0.0, f64::max);
        let delta = 3f64.sqrt() * m / f64::from(1u32 << 18);
        !matches!(toi(&s, &e, vf, delta), Toi::Miss)
    };
    let tris = &start.triangles;
    let near_false = vf_pairs
        .iter()
        .zip(&vf_truth)
        .filter(|(p, &t)| !t && vf_got.contains(&vf_key(p)))
        .filter(|(p, _)| {
            let (v, f) = vf_key(p);
            let t = tris[f as usize];
            near([v, t[0], t[1], t[2]], true)
        })
        .count()
        + ee_pairs
            .iter()
            .zip(&ee_truth)
            .filter(|(p, &t)| !t && ee_got.contains(&ee_key(p)))
            .filter(|(p, _)| near(ee_key(p), false))
            .count();
    let out = Outcome {
        true_vf: vf_truth.iter().filter(|&&t| t).count(),
        true_ee: ee_truth.iter().filter(|&&t| t).count(),
        missed,
        false_vf: count_false(&vf_pairs, &vf_truth, &|p| vf_got.contains(&vf_key(p))),
        false_ee: count_false(&ee_pairs, &ee_truth, &|p| ee_got.contains(&ee_key(p))),
        near_false,
        other_vf: vf_got.iter().filter(|k| !vf_known.contains(*k)).count(),
        other_ee: ee_got.iter().filter(|k| !ee_known.contains(*k)).count(),
        other_near: vf_got
            .iter()
            .filter(|k| !vf_known.contains(*k))
            .filter(|&&(v, f)| {
                let t = tris[f as usize];
                near([v, t[0], t[1], t[2]], true)
            })
            .count()
            + ee_got
                .iter()
                .filter(|k| !ee_known.contains(*k))
                .filter(|k| near(**k, false))
                .count(),
    };
    eprintln!(
        "{dir}: true VF {} EE {}; false negatives {}; false positives VF {} EE {} ({} of them \
         within sqrt(3) delta in f64); reported outside the ground truth's queries VF {} EE {} \
         ({} of them within sqrt(3) delta in f64)",
        out.true_vf,
        out.true_ee,
        out.missed,
        out.false_vf,
        out.false_ee,
        out.near_false,
        out.other_vf,
        out.other_ee,
        out.other_near
    );
    assert_eq!(out.missed, 0, "{dir}: false negatives");
    assert!(
        out.true_vf + out.true_ee > 0,
        "{dir}: no collisions to test"
    );
    assert_eq!(
        out.near_false,
        out.false_vf + out.false_ee,
        "{dir}: a false positive farther than the margin"
    );
    out
}

#[test]
fn cloth_funnel_no_false_negatives() {
    scene("cloth-funnel", "227.ply", "228.ply", "227");
}

#[test]
fn armadillo_rollers_no_false_negatives() {
    scene("armadillo-rollers", "326.ply", "327.ply", "326");
}

#[test]
#[ignore = "large: run by .ci/run with --ignored"]
fn rod_twist_no_false_negatives() {
    scene("rod-twist", "3036.ply", "3037.ply", "3036");
}

#[test]
#[ignore = "large: run by .ci/run with --ignored"]
fn n_body_no_false_negatives() {
    scene(
        "n-body-simulation",
        "balls16_18.ply",
        "balls16_19.ply",
        "18",
    );
}

#[test]
#[ignore = "large: run by .ci/run with --ignored"]
fn cloth_ball_no_false_negatives() {
    scene("cloth-ball", "cloth_ball92.ply", "cloth_ball93.ply", "92");
}

/// Swept-box overlaps at inflation 0 (pairs sharing a vertex excluded), counted from the
/// triangle-level broad phase: the CPU mirror's tree refitted on swept boxes at h = 0 gives
/// the candidate triangle pairs; each triangle's owned vertices are tested against the other
/// face and its owned edges against the other's owned edges, on exact feature boxes. A
/// vertex's (edge's) box lies inside its owning triangle's, so every overlapping feature pair
/// sits in a candidate pair, and ownership counts it exactly once.
fn feature_overlaps(dir: &str, t0: &str, t1: &str) -> (u64, u64) {
    use selvedge::cpu::{self, CpuPipeline};
    let start = load(&format!("{dir}/frames/{t0}"));
    let end = load(&format!("{dir}/frames/{t1}"));
    let tris = &start.triangles;
    let topo = selvedge::Topology::new(start.num_vertices(), tris).unwrap();
    let pipe = CpuPipeline::new(&topo, &start.positions, true);
    let (nodes, _) = cpu::refit_swept(
        &start.positions,
        Some(&end.positions),
        tris,
        &pipe.tree,
        &pipe.plan,
        0.0,
    );
    let (pairs, _) = cpu::traverse::traverse(&nodes, tris, true);
    type Box3 = ([f32; 3], [f32; 3]);
    let vbox: Vec<Box3> = (0..start.num_vertices())
        .map(|v| {
            let (a, b) = (start.positions[v], end.positions[v]);
            (
                std::array::from_fn(|i| a[i].min(b[i])),
                std::array::from_fn(|i| a[i].max(b[i])),
            )
        })
        .collect();
    let union = |ids: &[u32]| -> Box3 {
        let mut b = vbox[ids[0] as usize];
        for &v in &ids[1..] {
            let c = vbox[v as usize];
            for i in 0..3 {
                b.0[i] = b.0[i].min(c.0[i]);
                b.1[i] = b.1[i].max(c.1[i]);
            }
        }
        b
    };
    let overlap = |a: &Box3, b: &Box3| (0..3).all(|i| a.0[i] <= b.1[i] && b.0[i] <= a.1[i]);
    let (mut vf, mut ee) = (0u64, 0u64);
    for pr in &pairs {
        let (fa, fb) = (
            pr[0] as usize,
            (pr[1] & !selvedge::low_level::types::ADJACENT_BIT) as usize,
        );
        let (ia, ib) = (tris[fa], tris[fb]);
        let (ma, mb) = (pipe.owned[fa], pipe.owned[fb]);
        let (face_a, face_b) = (union(&ia), union(&ib));
        for s in 0..3 {
            if ma & (1 << s) != 0 && !ib.contains(&ia[s]) && overlap(&vbox[ia[s] as usize], &face_b)
            {
                vf += 1;
            }
            if mb & (1 << s) != 0 && !ia.contains(&ib[s]) && overlap(&vbox[ib[s] as usize], &face_a)
            {
                vf += 1;
            }
        }
        for s in 0..3 {
            let ea = [ia[s], ia[(s + 1) % 3]];
            if ma & (8 << s) == 0 {
                continue;
            }
            for u in 0..3 {
                let eb = [ib[u], ib[(u + 1) % 3]];
                if mb & (8 << u) == 0 || ea.iter().any(|v| eb.contains(v)) {
                    continue;
                }
                if overlap(&union(&ea), &union(&eb)) {
                    ee += 1;
                }
            }
        }
    }
    (vf, ee)
}

#[test]
fn cloth_ball_swept_box_overlaps_match_scalable_ccd() {
    let t = std::time::Instant::now();
    let (vf, ee) = feature_overlaps("cloth-ball", "cloth_ball92.ply", "cloth_ball93.ply");
    eprintln!(
        "cloth_ball92 -> 93: {vf} VF, {ee} EE swept-box overlaps ({:.2?})",
        t.elapsed()
    );
    // Scalable-CCD's tests/test_broad_phase.cpp.
    assert_eq!((vf, ee), (1_655_541, 5_197_332));
}
