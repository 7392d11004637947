//! Arbitrary meshes and thickness through the public validation and the CPU path: a typed error
//! or contacts equal to the brute force, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use selvedge::{Mesh, Topology};

fuzz_target!(|data: &[u8]| {
    if data.len() < 8 {
        return;
    }
    let h = f32::from_le_bytes([data[0], data[1], data[2], data[3]]);
    let nv = (data[4] as usize % 24) + 1;
    let floats: Vec<f32> = data[5..]
        .chunks_exact(4)
        .take(3 * nv)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    let positions: Vec<[f32; 3]> = floats.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let rest = &data[(5 + 12 * nv).min(data.len())..];
    let triangles: Vec<[u32; 3]> = rest.chunks_exact(3).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32]).collect();
    let Ok(()) = selvedge::check_thickness(h) else { return };
    let Ok(()) = selvedge::check_positions(&positions) else { return };
    let Ok(topo) = Topology::new(positions.len(), &triangles) else { return };
    // Keep magnitudes where f32 is meaningful for the oracle comparison: squared distances
    // underflow below ~1e-19 (the README's resolution limit), and the band is unit-scaled.
    let tiny = |x: f32| x != 0.0 && x.abs() < 1e-15;
    if h > 1e6 || tiny(h) || positions.iter().flatten().any(|&x| x.abs() > 1e6 || tiny(x)) {
        return;
    }
    let mesh = Mesh::new(positions.clone(), triangles);
    let mut cpu = selvedge::cpu::CpuPipeline::new(&topo, &positions, true);
    let (raw, finite) = cpu.frame(&topo, &positions, h);
    assert!(finite);
    assert_eq!(raw.duplicates(), 0);
    let found = raw.into_contacts();
    let band = selvedge::validate::band(&[&mesh], h);
    let oracle = selvedge::cpu::brute_force::contacts(&mesh, &topo, h as f64, band);
    let cmp = selvedge::validate::compare_with_oracle(&found, &oracle, band);
    assert!(cmp.is_exact(), "{:?} {:?}", cmp.missing.first(), cmp.extra.first());
});
