//! The timing loops with a hardware adapter's sampling (a settling warm-up, and the keep-warm
//! frames before each timed run and each timed `detect`), run on lavapipe, where the bench
//! itself samples as for a software adapter and so never takes these paths: what they record
//! must leave the detector's contacts as they were.

use std::time::Duration;

use pollster::block_on;
use selvedge::{Config, Detector, PassMode};
use selvedge_bench::timing::{self, Sampling, WarmUp};

#[test]
fn a_hardware_sampling_leaves_the_contacts_as_they_were() {
    let filter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    let (_, device, queue, pipelines) =
        block_on(selvedge_bench::device::open(Some(&filter))).unwrap();
    let mesh = selvedge_scenes::folded_cloth(2000, 1);
    let h = 0.5 * selvedge_scenes::median_edge_length(&mesh);
    let mut det = Detector::new(&device, &queue, pipelines, &mesh, Config::new(h)).unwrap();
    let before = block_on(det.detect(&device, &queue)).unwrap();
    assert!(!before.vertex_face.is_empty() && !before.edge_edge.is_empty());
    let s = Sampling {
        warmup: WarmUp::Settle {
            tolerance: 0.05,
            max: Duration::from_millis(300),
        },
        rounds: 2,
        runs: 4,
        max: None,
    };
    let gpu = block_on(timing::time_gpu(
        &mut det,
        &device,
        &queue,
        PassMode::Fused,
        s,
    ))
    .unwrap();
    // A per-frame time from the warm-up is what sizes the keep-warm batches: they ran.
    assert!(gpu.warmup.last_frame > Duration::ZERO);
    assert_eq!(gpu.frame().runs, 4);
    let timed = block_on(timing::time_detect(&mut det, &device, &queue, s)).unwrap();
    assert_eq!(timed.wall.runs, 4);
    assert!(timed.contacts.same_sets(&before));
    let after = block_on(det.detect(&device, &queue)).unwrap();
    assert!(after.same_sets(&before));
}
