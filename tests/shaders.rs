//! No-GPU checks of the Rust <-> WGSL contract: every shader parses and validates with naga; each
//! entry point's workgroup size and bindings match the stage's binding list; shared struct sizes
//! match the Rust twins; every entry point fits WebGPU's default limits.

use std::collections::BTreeMap;

use naga::valid::GlobalUse;
use naga::{AddressSpace, StorageAccess};
use selvedge::low_level::shaders::Shader;
use selvedge::low_level::stages::{
    self, Access, Entry, CCD_KERNELS, KERNELS, OBJECT_CCD_KERNELS, OBJECT_KERNELS,
};
use selvedge::low_level::types::{
    GpuEdgeEdge, GpuObstacleEdgeEdge, GpuObstacleEdgeEdgeCcd, GpuObstacleFaceVertex,
    GpuObstacleFaceVertexCcd, GpuObstacleVertexFace, GpuObstacleVertexFaceCcd, GpuVertexFace, Node,
    ObjectPair, ObjectParams, Params, PassParams,
};

/// Parses and validates a stage with naga, as wgpu will; errors name the stage's file.
fn validate(shader: &Shader) -> (naga::Module, naga::valid::ModuleInfo) {
    let (path, src) = (shader.path, shader.source());
    let module = naga::front::wgsl::parse_str(&src)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string_with_path(&src, path)));
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{}", e.emit_to_string_with_path(&src, path)));
    (module, info)
}

// WebGPU default limits.
const MAX_STORAGE_BUFFERS_PER_STAGE: usize = 8;
const MAX_UNIFORM_BUFFERS_PER_STAGE: usize = 12;
const MAX_DYNAMIC_UNIFORM_BUFFERS: usize = 8;
const MAX_WORKGROUP_STORAGE: u32 = 16_384;
const MAX_INVOCATIONS: u32 = 256;

/// Every entry point: the one-mesh stages, the continuous ones, then the two-mesh ones.
fn entries() -> impl Iterator<Item = &'static Entry> {
    KERNELS
        .iter()
        .copied()
        .chain(CCD_KERNELS.iter().copied())
        .chain(OBJECT_KERNELS.iter().copied())
        .chain(OBJECT_CCD_KERNELS.iter().copied())
        .collect::<Vec<_>>()
        .into_iter()
}

/// Each stage's shader once, in pipeline order.
fn shaders() -> Vec<&'static Shader> {
    let mut out: Vec<&'static Shader> = Vec::new();
    for e in entries() {
        if !out.iter().any(|s| s.name == e.shader.name) {
            out.push(e.shader);
        }
    }
    out
}

#[test]
fn every_shader_validates() {
    for shader in shaders() {
        validate(shader);
    }
}

#[test]
fn every_stage_file_is_named_after_its_stage() {
    let names: Vec<_> = shaders().iter().map(|s| s.name).collect();
    assert_eq!(
        names,
        [
            "centroid_aabb",
            "r_triangle",
            "longest_axis",
            "bitonic_sort",
            "radix_sort",
            "axis_split",
            "subdivide",
            "subtree",
            "refit",
            "traverse",
            "narrow_phase",
            "canonical_order",
            "ccd",
            "cloth_object",
            "cloth_object_order",
            "cloth_object_ccd"
        ]
    );
    for shader in shaders() {
        assert_eq!(shader.path, format!("wgsl/{}.wgsl", shader.name));
        let on_disk =
            std::fs::read_to_string(format!("{}/{}", env!("CARGO_MANIFEST_DIR"), shader.path))
                .unwrap();
        assert_eq!(on_disk, shader.body, "{}", shader.path);
    }
}

#[test]
fn struct_sizes_match_rust() {
    let (module, _) = validate(&stages::narrow_phase::SHADER);
    let gctx = module.to_ctx();
    let size_of = |name: &str| {
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no {name}"));
        ty.inner.size(gctx)
    };
    assert_eq!(size_of("Params") as usize, std::mem::size_of::<Params>());
    assert_eq!(
        size_of("PassParams") as usize,
        std::mem::size_of::<PassParams>()
    );
    assert_eq!(size_of("Node") as usize, std::mem::size_of::<Node>());
    assert_eq!(
        size_of("VertexFace") as usize,
        std::mem::size_of::<GpuVertexFace>()
    );
    assert_eq!(
        size_of("EdgeEdge") as usize,
        std::mem::size_of::<GpuEdgeEdge>()
    );
    for (name, size) in [
        ("ObjectParams", std::mem::size_of::<ObjectParams>()),
        ("ObjectPair", std::mem::size_of::<ObjectPair>()),
        (
            "ObstacleVertexFace",
            std::mem::size_of::<GpuObstacleVertexFace>(),
        ),
        (
            "ObstacleFaceVertex",
            std::mem::size_of::<GpuObstacleFaceVertex>(),
        ),
        (
            "ObstacleEdgeEdge",
            std::mem::size_of::<GpuObstacleEdgeEdge>(),
        ),
        (
            "ObstacleVertexFaceCcd",
            std::mem::size_of::<GpuObstacleVertexFaceCcd>(),
        ),
        (
            "ObstacleFaceVertexCcd",
            std::mem::size_of::<GpuObstacleFaceVertexCcd>(),
        ),
        (
            "ObstacleEdgeEdgeCcd",
            std::mem::size_of::<GpuObstacleEdgeEdgeCcd>(),
        ),
    ] {
        assert_eq!(size_of(name) as usize, size, "{name}");
    }
}

#[test]
fn bindings_workgroups_and_limits_match() {
    for entry in entries() {
        let desc = entry.shader;
        let (module, info) = validate(desc);
        {
            let (ep_index, ep) = module
                .entry_points
                .iter()
                .enumerate()
                .find(|(_, e)| e.name == entry.function)
                .unwrap_or_else(|| panic!("{}: no entry point {}", desc.name, entry.function));
            let where_ = format!("{}::{}", desc.name, entry.function);
            assert_eq!(
                ep.workgroup_size,
                [entry.workgroup_size, 1, 1],
                "{where_}: workgroup size"
            );
            assert!(
                ep.workgroup_size.iter().product::<u32>() <= MAX_INVOCATIONS,
                "{where_}: invocations"
            );

            let ep_info = info.get_entry_point(ep_index);
            let mut used = BTreeMap::new();
            let mut wg_bytes = 0;
            for (handle, var) in module.global_variables.iter() {
                if ep_info[handle].is_empty() {
                    continue;
                }
                match var.space {
                    AddressSpace::WorkGroup => {
                        wg_bytes += module.types[var.ty].inner.size(module.to_ctx())
                    }
                    AddressSpace::Uniform => {
                        used.insert(var.binding.as_ref().unwrap().binding, (true, false));
                    }
                    AddressSpace::Storage { access } => {
                        let writes = access.contains(StorageAccess::STORE)
                            || ep_info[handle].contains(GlobalUse::WRITE);
                        used.insert(var.binding.as_ref().unwrap().binding, (false, writes));
                    }
                    _ => {}
                }
                if let Some(rb) = &var.binding {
                    assert_eq!(rb.group, 0, "{where_}: everything lives in group 0");
                }
            }
            assert!(
                wg_bytes <= MAX_WORKGROUP_STORAGE,
                "{where_}: {wg_bytes} bytes of workgroup memory"
            );
            let declared: BTreeMap<u32, (bool, bool)> = entry
                .bindings
                .iter()
                .map(|b| {
                    (
                        b.binding,
                        (
                            matches!(b.access, Access::Uniform | Access::UniformDynamic),
                            b.access == Access::ReadWrite,
                        ),
                    )
                })
                .collect();
            assert_eq!(
                used, declared,
                "{where_}: bindings used by the shader vs the stage's list"
            );
            let storage = entry
                .bindings
                .iter()
                .filter(|b| matches!(b.access, Access::Read | Access::ReadWrite))
                .count();
            let uniform = entry.bindings.len() - storage;
            let dynamic = entry
                .bindings
                .iter()
                .filter(|b| b.access == Access::UniformDynamic)
                .count();
            assert!(
                storage <= MAX_STORAGE_BUFFERS_PER_STAGE,
                "{where_}: {storage} storage buffers"
            );
            assert!(
                uniform <= MAX_UNIFORM_BUFFERS_PER_STAGE && dynamic <= MAX_DYNAMIC_UNIFORM_BUFFERS,
                "{where_}: uniforms"
            );
        }
    }
}

#[test]
fn shader_constants_match_rust() {
    let body = |name: &str| shaders().into_iter().find(|s| s.name == name).unwrap().body;
    assert!(body("bitonic_sort").contains(&format!(
        "const TILE: u32 = {}u;",
        selvedge::low_level::sizes::SORT_TILE
    )));
    assert!(body("bitonic_sort").contains(&format!(
        "const MERGE_SLOTS: u32 = {}u;",
        1u32 << selvedge::low_level::sizes::MERGE_STEPS
    )));
    assert!(body("radix_sort").contains(&format!(
        "const TILE: u32 = {}u;",
        selvedge::low_level::sizes::RADIX_TILE
    )));
    // 4-bit digits: RADIX_DIGITS of them, RADIX_PASSES passes over a 32-bit key.
    let (digits, passes) = (
        selvedge::low_level::sizes::RADIX_DIGITS,
        selvedge::low_level::sizes::RADIX_PASSES,
    );
    assert!(body("radix_sort").contains(&format!("const DIGITS: u32 = {digits}u;")));
    assert_eq!(digits.trailing_zeros() * passes, 32);
    assert!(body("axis_split").contains(&format!(
        "const SPLIT_BLOCK: u32 = {}u;",
        selvedge::low_level::sizes::SPLIT_BLOCK
    )));
    // A scatter block lies in at most two segments: nodes above subtree own more slots.
    const {
        assert!(
            selvedge::low_level::sizes::SPLIT_BLOCK <= selvedge::low_level::sizes::SUBTREE_SLOTS
        )
    };
    assert!(body("subtree").contains(&format!(
        "const ST: u32 = {}u;",
        selvedge::low_level::sizes::SUBTREE_SLOTS
    )));
    assert!(body("traverse").contains(&format!(
        "const STACK: u32 = {}u;",
        selvedge::low_level::sizes::TRAVERSE_STACK_ENTRIES
    )));
    assert!(body("cloth_object").contains(&format!(
        "const STACK: u32 = {}u;",
        selvedge::low_level::sizes::TRAVERSE_STACK
    )));
    let impact = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/wgsl/shared/impact.wgsl"
    ))
    .unwrap();
    use selvedge::cpu::ccd::{CCD_DEPTH, CCD_EVALS};
    assert!(impact.contains(&format!("const CCD_DEPTH: u32 = {CCD_DEPTH}u;")));
    assert!(impact.contains(&format!("const CCD_EVALS: u32 = {CCD_EVALS}u;")));
    let f32_const = |name: &str| -> f32 {
        let line = impact
            .lines()
            .find(|l| l.starts_with(&format!("const {name}: f32 = ")))
            .unwrap_or_else(|| panic!("impact.wgsl: no {name}"));
        line.split('=')
            .nth(1)
            .unwrap()
            .trim()
            .trim_end_matches(';')
            .parse()
            .unwrap()
    };
    assert_eq!(f32_const("CCD_REL"), selvedge::low_level::types::CCD_REL);
    let shared = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/wgsl/shared/types.wgsl"
    ))
    .unwrap();
    assert!(shared.contains(&format!(
        "const ADJACENT_BIT: u32 = 0x{:08x}u;",
        selvedge::low_level::types::ADJACENT_BIT
    )));
    // Every counter slot at the same index on both sides.
    use selvedge::low_level::types as t;
    for (name, slot) in [
        ("C_PAIRS", t::C_PAIRS),
        ("C_VF", t::C_VF),
        ("C_EE", t::C_EE),
        ("C_FLAGS", t::C_FLAGS),
        ("C_VISITS", t::C_VISITS),
        ("C_OVF", t::C_OVF),
        ("C_OFV", t::C_OFV),
        ("C_OEE", t::C_OEE),
        ("C_VF_CCD", t::C_VF_CCD),
        ("C_EE_CCD", t::C_EE_CCD),
        ("C_OPAIRS", t::C_OPAIRS),
        ("C_OVF_CCD", t::C_OVF_CCD),
        ("C_OFV_CCD", t::C_OFV_CCD),
        ("C_OEE_CCD", t::C_OEE_CCD),
    ] {
        assert!(slot < t::NUM_COUNTERS, "{name}");
        assert!(
            shared.contains(&format!("const {name}: u32 = {slot}u;")),
            "types.wgsl: {name} is not slot {slot}"
        );
    }
}
