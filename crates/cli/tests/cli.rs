//! The command-line contract: `selvedge contacts` JSON on the GPU (lavapipe) equals `--cpu`'s
//! and passes `--check` (brute force), on an exported scene with quads appended (fan).

use std::process::Command;

fn selvedge(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_selvedge"))
        .args(args)
        .output()
        .expect("run selvedge");
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "selvedge {args:?} failed:\n{text}");
    text
}

#[test]
fn contacts_json_gpu_equals_cpu_equals_brute_force() {
    let dir = std::env::temp_dir().join(format!("selvedge-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = dir.join("fold.obj");
    selvedge(&[
        "scene",
        "folded",
        "--triangles",
        "3000",
        "--seed",
        "3",
        "--out",
        obj.to_str().unwrap(),
    ]);
    // Append a quad near the cloth: it must be fan-triangulated and reported as such.
    let mut text = std::fs::read_to_string(&obj).unwrap();
    let nv = text.lines().filter(|l| l.starts_with("v ")).count();
    text += "v 0.5 0.5 0.001\nv 0.52 0.5 0.001\nv 0.52 0.52 0.001\nv 0.5 0.52 0.001\n";
    text += &format!("f {} {} {} {}\n", nv + 1, nv + 2, nv + 3, nv + 4);
    std::fs::write(&obj, text).unwrap();
    let (gpu, cpu) = (dir.join("gpu.json"), dir.join("cpu.json"));
    let o = obj.to_str().unwrap();
    let adapter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    selvedge(&[
        "contacts",
        o,
        "--thickness",
        "0.01",
        "--json",
        gpu.to_str().unwrap(),
        "--check",
        "--adapter",
        &adapter,
    ]);
    selvedge(&[
        "contacts",
        o,
        "--thickness",
        "0.01",
        "--json",
        cpu.to_str().unwrap(),
        "--cpu",
    ]);
    let g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gpu).unwrap()).unwrap();
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&cpu).unwrap()).unwrap();
    for key in [
        "triangles",
        "vertices",
        "triangle_pairs",
        "vertex_face",
        "edge_edge",
        "triangulation",
    ] {
        assert_eq!(g[key], c[key], "{key}");
    }
    let k = selvedge_scenes::folded_cloth(3000, 3).num_triangles();
    assert_eq!(g["triangles"], k + 2, "the quad becomes two triangles");
    assert!(g["triangulation"].as_str().unwrap().starts_with("fan"));
    assert!(g["vertex_face"].as_array().unwrap().len() > 10);
    // Canonical: sorted, unique, edges (a < b), (a, b) < (c, d).
    let ee = g["edge_edge"].as_array().unwrap();
    let ee: Vec<[u64; 4]> = ee
        .iter()
        .map(|e| std::array::from_fn(|i| e[i].as_u64().unwrap()))
        .collect();
    assert!(ee.windows(2).all(|w| w[0] < w[1]));
    assert!(ee
        .iter()
        .all(|e| e[0] < e[1] && e[2] < e[3] && (e[0], e[1]) < (e[2], e[3])));
}

#[test]
fn scene_writes_pictures_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("selvedge-cli-scene-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let text = selvedge(&[
        "--adapter",
        "llvmpipe",
        "scene",
        "twist",
        "--triangles",
        "200",
        "--frames",
        "3",
        "--pictures",
        "2",
        "--width",
        "128",
        "--out",
        out,
    ]);
    assert!(text.contains("penetrations"), "{text}");
    for f in [
        "frames.csv",
        "plot.svg",
        "strip.png",
        "frame_0003.png",
        "frame_0003.obj",
        "frame_0002.png",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing:\n{text}");
    }
    let csv = std::fs::read_to_string(dir.join("frames.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in ["frame", "contacts", "penetrations", "step_ms"] {
        assert!(header.contains(&col), "{col} not in {header:?}");
    }
    assert_eq!(lines.count(), 3);
    std::fs::remove_dir_all(&dir).unwrap();
}
