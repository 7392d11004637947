//! Soak: its own test binary, so no other test's allocations show in the host-memory figure.

fn soak(frames: u32) {
    // lavapipe unless SELVEDGE_TEST_ADAPTER names another, as in the core's tests.
    let filter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    let (_, device, queue, pipelines) =
        pollster::block_on(selvedge_bench::device::open(Some(&filter))).unwrap();
    let r = selvedge_bench::soak::soak(&device, &queue, pipelines, 1500, frames, 50).unwrap();
    eprintln!("soak: {r:?}");
    assert_eq!(r.mismatches, 0);
    assert!(r.checked_frames > 0);
    // wgpu's counters must be on (the `counters` feature), or the flat-memory checks below
    // compare zeros.
    assert!(
        r.gpu_buffers_first > 0 && r.gpu_bytes_first > 0,
        "wgpu counters read 0: {r:?}"
    );
    assert!(
        r.gpu_buffers_last <= r.gpu_buffers_first,
        "buffers allocated during the soak: {r:?}"
    );
    assert!(
        r.gpu_bytes_last <= r.gpu_bytes_first,
        "GPU memory grew during the soak: {r:?}"
    );
    assert!(
        r.host_bytes_last < r.host_bytes_first + (64 << 20),
        "host memory grew: {r:?}"
    );
    // The detector's own frames, checks aside, keep host memory flat: a leak of a few hundred
    // bytes per frame shows here.
    assert!(
        r.host_bytes_growth_outside_checks < (1 << 20),
        "host memory grew between checks: {r:?}"
    );
}

#[test]
fn soak_short() {
    soak(300);
}

#[test]
#[ignore = "10,000 frames: run with --ignored (or `selvedge soak`)"]
fn soak_10k_frames() {
    soak(10_000);
}
