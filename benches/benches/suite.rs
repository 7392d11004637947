//! `cargo bench`: the same suite as `selvedge bench`, written to target/bench-report.
//! SELVEDGE_BENCH_ADAPTER picks the adapter; SELVEDGE_BENCH_QUICK=1 runs the smoke version.

fn main() {
    let quick = std::env::var("SELVEDGE_BENCH_QUICK").is_ok_and(|v| v == "1");
    let out = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench-report");
    let opts = selvedge_bench::Options {
        adapter: std::env::var("SELVEDGE_BENCH_ADAPTER").ok(),
        out: out.clone(),
        quick,
        data: Some(
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/external"),
        ),
        ..Default::default()
    };
    match selvedge_bench::run(opts) {
        Ok(_) => println!("report written to {}", out.join("report.md").display()),
        Err(e) => {
            eprintln!("selvedge bench: {e}");
            std::process::exit(1);
        }
    }
}
