//! The reference comparison itself: it must tell a real miss from a borderline case.

use selvedge::cpu::CpuPipeline;
use selvedge::validate::{band, compare_with_reference};
use selvedge::{Topology, VertexFace};

#[test]
fn reference_comparison_tells_misses_from_band_cases() {
    let mesh = selvedge_scenes::folded_cloth(2_000, 1);
    let h = selvedge_scenes::median_edge_length(&mesh) * 0.5;
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles).unwrap();
    let mut cpu = CpuPipeline::new(&topo, &mesh.positions, true);
    let reference = cpu
        .frame(&topo, &mesh.positions, h)
        .unwrap()
        .into_contacts();
    let band = band(&[&mesh], h);
    let same = compare_with_reference(&reference, &reference, &mesh, h as f64, band);
    assert!(same.is_exact() && same.borderline == 0);

    // Drop the closest vertex-face contact (a sure one) and invent a far one.
    let mut found = reference.clone();
    let closest = (0..found.vertex_face.len())
        .min_by(|&a, &b| {
            let d = |i: usize| found.vertex_face[i].distance;
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    found.vertex_face.remove(closest);
    let far = found.vertex_face[0];
    let v = (0..mesh.num_vertices() as u32)
        .find(|&v| {
            let t = mesh.triangles[far.face as usize];
            let q = mesh.positions[v as usize];
            !t.contains(&v)
                && t.iter().all(|&w| {
                    let p = mesh.positions[w as usize];
                    (0..3).any(|i| (p[i] - q[i]).abs() > 10.0 * h)
                })
        })
        .unwrap();
    found.vertex_face.push(VertexFace { vertex: v, ..far });
    let c = compare_with_reference(&found, &reference, &mesh, h as f64, band);
    assert_eq!((c.missing.len(), c.extra.len()), (1, 1), "{c:?}");
}

#[test]
fn band_follows_the_vertices_triangles_use() {
    let mut mesh = selvedge_scenes::folded_cloth(2_000, 1);
    let h = 0.01;
    let scale = mesh
        .positions
        .iter()
        .flatten()
        .fold(0f32, |m, x| m.max(x.abs()));
    let tight = band(&[&mesh], h);
    assert_eq!(
        tight,
        64.0 * f32::EPSILON as f64 * (scale as f64 + h as f64)
    );
    // A vertex no triangle uses, far away: no test reads it, so the band stays.
    mesh.positions.push([1e4, 0.0, 0.0]);
    assert_eq!(band(&[&mesh], h), tight);
    // An obstacle tested with the cloth widens it to its own scale.
    let far = selvedge::Mesh::new(
        vec![[0.0, 0.0, 50.0], [1.0, 0.0, 50.0], [0.0, 1.0, 50.0]],
        vec![[0, 1, 2]],
    );
    assert_eq!(
        band(&[&mesh, &far], h),
        64.0 * f32::EPSILON as f64 * (50.0 + h as f64)
    );
}
