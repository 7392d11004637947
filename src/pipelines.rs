//! Every entry point compiled for one device: build once, share (`Arc`) between detectors.

use crate::error::{Error, Result};
use crate::stages::{
    Access, Binding, CcdKernels, Entry, Kernels, ObjectCcdKernels, ObjectKernels, CCD_KERNELS,
    KERNELS, OBJECT_CCD_KERNELS, OBJECT_KERNELS,
};

/// One compiled entry point.
#[derive(Debug)]
pub struct Compiled {
    pub entry: &'static Entry,
    pub layout: wgpu::BindGroupLayout,
    pub pipeline: wgpu::ComputePipeline,
}

/// Every stage's pipelines for one device.
#[derive(Debug)]
pub struct Pipelines {
    pub(crate) kernels: Kernels<Compiled>,
    pub(crate) ccd: Option<CcdKernels<Compiled>>,
    pub(crate) object: Option<ObjectKernels<Compiled>>,
    /// With both optional groups: the continuous cloth–object tests.
    pub(crate) object_ccd: Option<ObjectCcdKernels<Compiled>>,
}

/// Which optional stage groups [`Pipelines::with`] compiles beside the self-collision stages
/// (pipeline creation is start-up time, on the web above all: compile only what the detectors
/// will use).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StageSet {
    /// The continuous stages ([`crate::Config::ccd`]).
    pub ccd: bool,
    /// The cloth–object stages ([`crate::Detector::add_obstacle`]).
    pub obstacles: bool,
}

impl StageSet {
    /// Every stage.
    pub const ALL: Self = Self {
        ccd: true,
        obstacles: true,
    };
    /// Self-collision (proximity) only.
    pub const SELF_ONLY: Self = Self {
        ccd: false,
        obstacles: false,
    };
}

fn layout_entry(binding: &Binding) -> wgpu::BindGroupLayoutEntry {
    let ty = match binding.access {
        Access::Uniform | Access::UniformDynamic => wgpu::BufferBindingType::Uniform,
        Access::Read => wgpu::BufferBindingType::Storage { read_only: true },
        Access::ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
    };
    wgpu::BindGroupLayoutEntry {
        binding: binding.binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: binding.access == Access::UniformDynamic,
            min_binding_size: None,
        },
        count: None,
    }
}

impl Pipelines {
    /// Compiles every stage (one shader module per WGSL file): [`Pipelines::with`] and
    /// [`StageSet::ALL`].
    ///
    /// # Errors
    /// [`Error::Wgpu`] naming the stage's file, for a shader or pipeline the device rejects.
    pub async fn new(device: &wgpu::Device) -> Result<Self> {
        Self::with(device, StageSet::ALL).await
    }

    /// Compiles the self-collision stages and the optional groups `stages` names. A detector
    /// that needs a group left out is refused ([`Error::NotCompiled`]).
    ///
    /// # Errors
    /// [`Error::Wgpu`] naming the stage's file, for a shader or pipeline the device rejects.
    pub async fn with(device: &wgpu::Device, stages: StageSet) -> Result<Self> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut modules: Vec<(&str, wgpu::ShaderModule)> = Vec::new();
        let mut build = |entry: &&'static Entry| {
            let entry: &'static Entry = entry;
            let shader = entry.shader;
            let module = match modules.iter().find(|(name, _)| *name == shader.name) {
                Some((_, m)) => m.clone(),
                None => {
                    let m = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some(shader.path),
                        source: wgpu::ShaderSource::Wgsl(shader.source().into()),
                    });
                    modules.push((shader.name, m.clone()));
                    m
                }
            };
            compile(device, entry, &module)
        };
        let kernels = KERNELS.map(&mut build);
        let ccd = stages.ccd.then(|| CCD_KERNELS.map(&mut build));
        let object = stages.obstacles.then(|| OBJECT_KERNELS.map(&mut build));
        let object_ccd =
            (stages.ccd && stages.obstacles).then(|| OBJECT_CCD_KERNELS.map(&mut build));
        if let Some(e) = scope.pop().await {
            return Err(Error::Wgpu {
                context: "compiling the stages' shaders".into(),
                message: e.to_string(),
            });
        }
        Ok(Self {
            kernels,
            ccd,
            object,
            object_ccd,
        })
    }

    /// The optional groups compiled here.
    pub fn stages(&self) -> StageSet {
        StageSet {
            ccd: self.ccd.is_some(),
            obstacles: self.object.is_some(),
        }
    }
}

fn compile(device: &wgpu::Device, entry: &'static Entry, module: &wgpu::ShaderModule) -> Compiled {
    let label = entry.label();
    let entries: Vec<_> = entry.bindings.iter().map(layout_entry).collect();
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(&label),
        entries: &entries,
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(&label),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(&label),
        layout: Some(&pipeline_layout),
        module,
        entry_point: Some(entry.function),
        compilation_options: Default::default(),
        cache: None,
    });
    Compiled {
        entry,
        layout,
        pipeline,
    }
}
