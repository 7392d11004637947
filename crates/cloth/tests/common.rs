//! One device for the test binary, on lavapipe unless SELVEDGE_TEST_ADAPTER names another.
#![allow(dead_code)]

use std::sync::{Arc, OnceLock};

use selvedge::Pipelines;

pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub pipelines: Arc<Pipelines>,
}

pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        let filter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
        let adapter = pollster::block_on(selvedge::gpu::select_adapter(Some(&filter)))
            .unwrap_or_else(|e| panic!("{e}"));
        eprintln!(
            "selvedge-cloth tests on {}",
            selvedge::gpu::describe(&adapter.get_info())
        );
        let (device, queue) = pollster::block_on(selvedge::gpu::request_device(
            &adapter,
            selvedge::gpu::LimitsChoice::Default,
        ))
        .unwrap();
        let pipelines = Arc::new(pollster::block_on(Pipelines::new(&device)).unwrap());
        Gpu {
            device,
            queue,
            pipelines,
        }
    })
}
