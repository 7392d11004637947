//! No GPU: every cloth shader parses and validates with naga, `StepParams` matches the Rust
//! twin's size, and each entry point stays within WebGPU's default 8 storage buffers.

use selvedge_cloth::kernels::{source, ENTRIES};
use selvedge_cloth::params::{Constraint, StepParams};

fn module(stage: &str) -> naga::Module {
    let src = source(stage).unwrap();
    let m = naga::front::wgsl::parse_str(&src)
        .unwrap_or_else(|e| panic!("{stage}: {}", e.emit_to_string(&src)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&m)
    .unwrap_or_else(|e| panic!("{stage}: {e:?}"));
    m
}

fn type_size(m: &naga::Module, name: &str) -> u32 {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(m.to_ctx()).unwrap();
    let (h, _) = m
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .expect(name);
    layouter[h].size
}

#[test]
fn shaders_validate_and_match_the_rust_layouts() {
    for (stage, _) in ENTRIES {
        let m = module(stage);
        assert_eq!(
            type_size(&m, "StepParams") as usize,
            std::mem::size_of::<StepParams>(),
            "{stage}"
        );
    }
    assert_eq!(
        type_size(&module("stretch"), "Constraint") as usize,
        std::mem::size_of::<Constraint>()
    );
    assert_eq!(
        type_size(&module("guard"), "GuardParams") as usize,
        std::mem::size_of::<selvedge_cloth::model::guard::GuardParams>()
    );
    let respond = module("respond");
    for (name, size) in [
        ("VertexFace", 24),
        ("EdgeEdge", 32),
        ("ObstacleVertexFace", 32),
        ("ObstacleFaceVertex", 32),
        ("ObstacleEdgeEdge", 32),
    ] {
        assert_eq!(type_size(&respond, name), size, "{name}");
    }
    assert_eq!(size_of::<selvedge::low_level::types::GpuVertexFace>(), 24);
    assert_eq!(size_of::<selvedge::low_level::types::GpuEdgeEdge>(), 32);
}

#[test]
fn each_entry_point_binds_at_most_eight_storage_buffers() {
    for (stage, entry) in ENTRIES {
        let m = module(stage);
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&m)
        .unwrap();
        let (index, _) = m
            .entry_points
            .iter()
            .enumerate()
            .find(|(_, e)| e.name == entry)
            .expect(entry);
        let ep = info.get_entry_point(index);
        let storage = m
            .global_variables
            .iter()
            .filter(|(h, g)| {
                !ep[*h].is_empty() && matches!(g.space, naga::AddressSpace::Storage { .. })
            })
            .count();
        assert!(storage <= 8, "{entry}: {storage} storage buffers");
    }
}
