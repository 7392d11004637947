//! Adapter and device helpers for callers that do not bring their own (CLI, tests, benches).

use crate::error::{Error, Result};

/// How an adapter is described in logs and reports.
pub fn describe(info: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {:?}, driver {} {})",
        info.name, info.backend, info.device_type, info.driver, info.driver_info
    )
}

fn rank(t: wgpu::DeviceType) -> u32 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

/// All adapters of an instance over every backend compiled in.
pub async fn adapters() -> Vec<wgpu::Adapter> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    instance.enumerate_adapters(wgpu::Backends::all()).await
}

/// The adapter whose name (or driver, or backend) contains `filter` (case-insensitive), or the
/// best available (discrete before integrated before software) when `filter` is None.
///
/// # Errors
/// [`Error::NoAdapter`] listing what is available.
pub async fn select_adapter(filter: Option<&str>) -> Result<wgpu::Adapter> {
    let mut all = adapters().await;
    let listed: Vec<String> = all.iter().map(|a| describe(&a.get_info())).collect();
    if let Some(f) = filter {
        let f = f.to_lowercase();
        all.retain(|a| {
            let i = a.get_info();
            format!("{} {} {:?}", i.name, i.driver, i.backend)
                .to_lowercase()
                .contains(&f)
        });
    }
    all.sort_by_key(|a| {
        (
            rank(a.get_info().device_type),
            a.get_info().backend != wgpu::Backend::Vulkan,
        )
    });
    all.into_iter().next().ok_or_else(|| {
        Error::NoAdapter(match filter {
            Some(f) => format!(
                " matching {f:?} (available: {})",
                if listed.is_empty() {
                    "none".into()
                } else {
                    listed.join("; ")
                }
            ),
            None => String::new(),
        })
    })
}

/// Limits to ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitsChoice {
    /// WebGPU's defaults: what a browser gives everyone.
    Default,
    /// Defaults, but buffer-size limits raised to what the adapter allows (big meshes).
    LargeBuffers,
}

/// A device with WebGPU's default limits (optionally larger buffers) and, where the adapter has
/// it, TIMESTAMP_QUERY for profiling. Installs a device-lost log.
///
/// # Errors
/// [`Error::RequestDevice`].
pub async fn request_device(
    adapter: &wgpu::Adapter,
    limits: LimitsChoice,
) -> Result<(wgpu::Device, wgpu::Queue)> {
    let mut required_limits = wgpu::Limits::default();
    if limits == LimitsChoice::LargeBuffers {
        let a = adapter.limits();
        required_limits.max_storage_buffer_binding_size = a.max_storage_buffer_binding_size;
        required_limits.max_buffer_size = a.max_buffer_size;
    }
    let required_features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("selvedge"),
            required_features,
            required_limits,
            ..Default::default()
        })
        .await?;
    device.set_device_lost_callback(|reason, msg| {
        log::error!("selvedge: device lost ({reason:?}): {msg}")
    });
    Ok((device, queue))
}

/// Waits for submitted work and runs map callbacks (native); a no-op on the web, where the
/// browser drives callbacks.
pub fn poll_wait(device: &wgpu::Device) -> Result<()> {
    poll_until(device, None)
}

/// Blocks until `submission` (None: the last one) has run and its callbacks have been invoked;
/// on the web a no-op (the browser runs them).
///
/// # Errors
/// [`Error::Poll`] (device lost).
pub fn poll_until(device: &wgpu::Device, submission: Option<wgpu::SubmissionIndex>) -> Result<()> {
    device
        .poll(wgpu::PollType::Wait {
            submission_index: submission,
            timeout: None,
        })
        .map(|_| ())
        .map_err(|e| Error::Poll(e.to_string()))
}

/// Mappings requested by [`request_maps`], one receiver each.
pub type PendingMaps =
    Vec<futures_channel::oneshot::Receiver<std::result::Result<(), wgpu::BufferAsyncError>>>;

/// Requests the mapping of `buffer[..size]` of every part for reading (parts of size 0 are
/// skipped); [`finish_maps`] waits for them.
pub fn request_maps(parts: &[(&wgpu::Buffer, u64)]) -> PendingMaps {
    let mut pending = Vec::new();
    for &(buffer, size) in parts.iter().filter(|p| p.1 > 0) {
        let (tx, rx) = futures_channel::oneshot::channel();
        buffer
            .slice(..size)
            .map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
        pending.push(rx);
    }
    pending
}

/// Waits until `submission` (None: the last one) has run, then for every mapping in `pending`.
///
/// # Errors
/// [`Error::Map`] if a mapping fails (device lost), [`Error::Poll`].
pub async fn finish_maps(
    device: &wgpu::Device,
    submission: Option<wgpu::SubmissionIndex>,
    pending: PendingMaps,
) -> Result<()> {
    poll_until(device, submission)?;
    for rx in pending {
        rx.await
            .map_err(|_| Error::Poll("map callback dropped".into()))??;
    }
    Ok(())
}

/// Maps `buffer[..size]` for reading and copies it out.
///
/// # Errors
/// [`Error::Map`] if mapping fails (device lost), [`Error::Poll`].
pub async fn read_buffer(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>> {
    if size == 0 {
        return Ok(Vec::new());
    }
    let (tx, rx) = futures_channel::oneshot::channel();
    buffer
        .slice(..size)
        .map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
    poll_wait(device)?;
    rx.await
        .map_err(|_| Error::Poll("map callback dropped".into()))??;
    let bytes = buffer
        .slice(..size)
        .get_mapped_range()
        .map_err(|e| Error::Poll(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// Copies `buffer[..size]` (COPY_SRC) into a fresh staging buffer and reads it: for tests,
/// validators and reports, not the per-frame path.
///
/// # Errors
/// As [`read_buffer`].
pub async fn copy_and_read(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>> {
    if size == 0 {
        return Ok(Vec::new());
    }
    let staging = staging(device, "selvedge.copy_and_read", size);
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, size);
    queue.submit([encoder.finish()]);
    read_buffer(device, &staging, size).await
}

/// A MAP_READ | COPY_DST buffer of at least `size` bytes (never 0).
pub fn staging(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}
