//! The adapter, device and compiled pipelines the CLI and the benchmarks start from.

use std::sync::Arc;

use selvedge::gpu::{request_device, select_adapter, LimitsChoice};
use selvedge::{Pipelines, Result};

/// The adapter matching `filter` (see [`select_adapter`]), a device with its largest buffer
/// limits, and the compiled pipelines.
///
/// # Errors
/// As [`select_adapter`], [`request_device`] and [`Pipelines::new`].
pub async fn open(
    filter: Option<&str>,
) -> Result<(wgpu::Adapter, wgpu::Device, wgpu::Queue, Arc<Pipelines>)> {
    let adapter = select_adapter(filter).await?;
    let (device, queue) = request_device(&adapter, LimitsChoice::LargeBuffers).await?;
    let pipelines = Arc::new(Pipelines::new(&device).await?);
    Ok((adapter, device, queue, pipelines))
}
