//! Property tests (proptest): random meshes, random h — GPU == CPU path == f64 brute force,
//! and the tree validators hold on GPU output.

mod common;

use common::*;
use proptest::prelude::*;
use selvedge::{Config, Mesh};

/// Meshes with shared vertices, quantized coordinates (ties in every sort key) and optional
/// coincident points.
fn mesh_strategy() -> impl Strategy<Value = Mesh> {
    (3usize..60, 1usize..150, 1u32..64).prop_flat_map(|(v, t, grid)| {
        let positions = proptest::collection::vec(proptest::array::uniform3(0u32..=grid), v)
            .prop_map(move |ps| {
                ps.into_iter()
                    .map(|p| p.map(|c| c as f32 / grid as f32))
                    .collect::<Vec<[f32; 3]>>()
            });
        let tris = proptest::collection::vec((0..v as u32, 1..v as u32, 1..v as u32), t).prop_map(
            move |ts| {
                ts.into_iter()
                    .filter_map(|(a, db, dc)| {
                        let b = (a + db) % v as u32;
                        let c = (a + dc) % v as u32;
                        (b != c).then_some([a, b, c])
                    })
                    .collect::<Vec<_>>()
            },
        );
        (positions, tris).prop_map(|(p, t)| Mesh::new(p, t))
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn gpu_equals_cpu_equals_brute_force(mesh in mesh_strategy(), h in prop_oneof![Just(0.0f32), 0.0f32..0.3]) {
        check_against_oracle_with("proptest", &mesh, h, false);
    }

    #[test]
    fn ownership_changes_nothing_but_duplicates(mesh in mesh_strategy(), h in 0.0f32..0.3) {
        let (raw, owned) = gpu_contacts(&mesh, Config::new(h));
        let (_, all) = gpu_contacts(&mesh, Config { ownership: false, ..Config::new(h) });
        prop_assert_eq!(raw.duplicates(), 0);
        prop_assert!(owned.same_sets(&dedup(all)));
    }
}
