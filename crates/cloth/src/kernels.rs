//! The cloth's compute pipelines, one per entry point, compiled once per device. Each stage's
//! source is `wgsl/shared.wgsl` followed by the stage's file; layouts come from the shader.

use crate::Error;

/// The core's record layouts and counter slots (`VertexFace`, `Obstacle*`, `C_*`): the
/// response reads the detector's lists through the same declarations the detector writes.
const CORE_TYPES: &str = include_str!("../../../wgsl/shared/types.wgsl");

/// A stage's WGSL source (shared declarations first; `respond` and `guard` also get the core's
/// types).
pub fn source(stage: &str) -> Result<String, Error> {
    let body = match stage {
        "integrate" => include_str!("../wgsl/integrate.wgsl"),
        "stretch" => include_str!("../wgsl/stretch.wgsl"),
        "shapes" => include_str!("../wgsl/shapes.wgsl"),
        "respond" => include_str!("../wgsl/respond.wgsl"),
        "apply" => include_str!("../wgsl/apply.wgsl"),
        "guard" => include_str!("../wgsl/guard.wgsl"),
        other => return Err(Error::Scene(format!("no stage {other}"))),
    };
    let core = if matches!(stage, "respond" | "guard") {
        CORE_TYPES
    } else {
        ""
    };
    Ok(format!(
        "{core}\n{}\n{body}",
        include_str!("../wgsl/shared.wgsl")
    ))
}

/// (stage file, entry point) of every pipeline.
pub const ENTRIES: [(&str, &str); 12] = [
    ("integrate", "integrate"),
    ("stretch", "stretch"),
    ("shapes", "shapes"),
    ("respond", "respond_vf"),
    ("respond", "respond_ee"),
    ("respond", "respond_ovf"),
    ("respond", "respond_ofv"),
    ("respond", "respond_oee"),
    ("apply", "apply"),
    ("guard", "earliest"),
    ("guard", "earliest_object"),
    ("guard", "stop_short"),
];

pub struct Kernels {
    pub integrate: wgpu::ComputePipeline,
    pub stretch: wgpu::ComputePipeline,
    pub shapes: wgpu::ComputePipeline,
    pub respond_vf: wgpu::ComputePipeline,
    pub respond_ee: wgpu::ComputePipeline,
    pub respond_ovf: wgpu::ComputePipeline,
    pub respond_ofv: wgpu::ComputePipeline,
    pub respond_oee: wgpu::ComputePipeline,
    pub apply: wgpu::ComputePipeline,
    /// `Scene::ccd`'s guard: the earliest impact, then the step stopped short of it.
    pub guard_earliest: wgpu::ComputePipeline,
    pub guard_earliest_object: wgpu::ComputePipeline,
    pub guard_stop_short: wgpu::ComputePipeline,
}

impl Kernels {
    /// # Errors
    /// A shader that does not compile (the message names the stage).
    pub fn new(device: &wgpu::Device) -> Result<Self, Error> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut modules: Vec<(&str, wgpu::ShaderModule)> = Vec::new();
        let mut compiled = Vec::new();
        for (stage, entry) in ENTRIES {
            if !modules.iter().any(|(s, _)| *s == stage) {
                let m = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(stage),
                    source: wgpu::ShaderSource::Wgsl(source(stage)?.into()),
                });
                modules.push((stage, m));
            }
            let module = &modules.iter().find(|(s, _)| *s == stage).expect("module").1;
            compiled.push(
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: None,
                    module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                }),
            );
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(Error::Shader(e.to_string()));
        }
        let mut it = compiled.into_iter();
        let mut next = || it.next().expect("one pipeline per entry");
        Ok(Self {
            integrate: next(),
            stretch: next(),
            shapes: next(),
            respond_vf: next(),
            respond_ee: next(),
            respond_ovf: next(),
            respond_ofv: next(),
            respond_oee: next(),
            apply: next(),
            guard_earliest: next(),
            guard_earliest_object: next(),
            guard_stop_short: next(),
        })
    }
}

/// A bind group over `pipeline`'s layout: (binding, buffer) entries, whole buffers.
pub fn bind(
    device: &wgpu::Device,
    pipeline: &wgpu::ComputePipeline,
    label: &str,
    entries: &[(u32, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry<'_>> = entries
        .iter()
        .map(|&(binding, buffer)| wgpu::BindGroupEntry {
            binding,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    })
}

/// Workgroups of 64 for `n` threads (at least 1, at most 65,535: the shaders grid-stride).
pub fn groups(n: u32) -> u32 {
    n.div_ceil(64).clamp(1, 65_535)
}
