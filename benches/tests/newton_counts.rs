//! Newton's two-sheet scenes on the CPU path: the contact counts Newton 1.8's
//! `TriMeshCollisionDetector` reports (260,100 triangles: 4,409,460 vertex-face, 11,459,969
//! edge-edge; 1024 copies: 14,929,920 and 37,815,296).
//! Seconds in a release build, minutes in a debug one: run with
//! `cargo test --release -p selvedge-bench --test newton_counts -- --ignored --nocapture`.

use selvedge::Topology;
use selvedge_bench::newton::{CHECK_260K, CHECK_COPIES, GAP, H, SPACING};
use selvedge_scenes::newton::{sheet_copies_with, two_sheets_with, Diagonal};

fn counts(mesh: &selvedge::Mesh) -> (usize, usize) {
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let (c, _) = selvedge_bench::timing::run_cpu(&topo, &mesh.positions, H);
    (c.vertex_face.len(), c.edge_edge.len())
}

#[test]
#[ignore = "260,100 triangles, 16 M contacts: run in release with --ignored"]
fn two_sheets_match_newton_both_diagonals() {
    for d in [Diagonal::Main, Diagonal::Anti] {
        let got = counts(&two_sheets_with(256, SPACING, GAP, d));
        eprintln!("{d:?}: {got:?} (Newton {CHECK_260K:?})");
        assert_eq!(got, CHECK_260K, "{d:?}");
    }
}

#[test]
fn small_copies_count_the_same_each() {
    // One copy and four copies of the 16 x 16 pair: contacts scale with the copies.
    let one = counts(&sheet_copies_with(16, 1, SPACING, GAP, Diagonal::Main));
    let four = counts(&sheet_copies_with(16, 4, SPACING, GAP, Diagonal::Main));
    eprintln!("one copy: {one:?}");
    assert_eq!(four, (4 * one.0, 4 * one.1));
}

#[test]
#[ignore = "921,600 triangles, 50 M contacts: run in release with --ignored"]
fn copies_against_newton() {
    // 1024 times one copy's (14,580, 36,929): the copies never touch.
    let got = counts(&selvedge_scenes::sheet_copies(16, 1024, SPACING, GAP));
    eprintln!("1024 copies: {got:?} (Newton {CHECK_COPIES:?})");
    assert_eq!(got, CHECK_COPIES);
}
