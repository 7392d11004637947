//! WGSL sources. Each stage module owns its [`Shader`]; `wgsl/shared/types.wgsl`,
//! `wgsl/shared/geometry.wgsl` and `wgsl/shared/impact.wgsl` are prepended to every one, so errors name the stage's file.

pub const SHARED_PATH: &str = "wgsl/shared/types.wgsl";
const SHARED: &str = include_str!("../wgsl/shared/types.wgsl");
pub const GEOMETRY_PATH: &str = "wgsl/shared/geometry.wgsl";
const GEOMETRY: &str = include_str!("../wgsl/shared/geometry.wgsl");
pub const IMPACT_PATH: &str = "wgsl/shared/impact.wgsl";
const IMPACT: &str = include_str!("../wgsl/shared/impact.wgsl");

/// One stage's WGSL file.
#[derive(Debug)]
pub struct Shader {
    /// The stage's snake_case name (also its pass label suffix).
    pub name: &'static str,
    pub path: &'static str,
    /// The file as written, without the shared prelude.
    pub body: &'static str,
}

impl Shader {
    /// The source wgpu compiles: the shared prelude, then the stage's file.
    pub fn source(&self) -> String {
        format!("{SHARED}\n{GEOMETRY}\n{IMPACT}\n{}", self.body)
    }
}

/// Declares a stage's shader from `wgsl/<name>.wgsl`.
macro_rules! stage_shader {
    ($name:literal) => {
        $crate::shaders::Shader {
            name: $name,
            path: concat!("wgsl/", $name, ".wgsl"),
            body: include_str!(concat!("../../wgsl/", $name, ".wgsl")),
        }
    };
}
pub(crate) use stage_shader;
