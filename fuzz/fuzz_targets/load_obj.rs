//! Any bytes as an OBJ file: an error or a mesh whose indices are in range, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = selvedge_scenes::mesh_io::load_obj_from_reader(&mut std::io::Cursor::new(data), "fuzz.obj") {
        let n = m.mesh.num_vertices() as u32;
        assert!(m.mesh.triangles.iter().flatten().all(|&i| i < n));
    }
});
