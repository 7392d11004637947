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

/// `contacts CLOTH --obstacle A --obstacle B`: the "cloth_object" lists, GPU == `--cpu`, passing
/// `--check`, each sorted without duplicates, obstacles numbered in the order given.
#[test]
fn contacts_with_obstacles_json() {
    let dir = std::env::temp_dir().join(format!("selvedge-cli-obst-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, mesh: &selvedge::Mesh| {
        let path = dir.join(name);
        let mut f = std::fs::File::create(&path).unwrap();
        selvedge_scenes::mesh_io::write_obj(mesh, &mut f).unwrap();
        path.to_str().unwrap().to_string()
    };
    let cloth = selvedge_scenes::grid_sheet(12, 12, 1.0 / 12.0);
    // A tilted plane through the cloth, and a small sheet just above it.
    let mut tilted = selvedge_scenes::grid_sheet(6, 6, 0.2);
    for p in &mut tilted.positions {
        *p = [p[0] - 0.1, p[1] - 0.07, 0.3 * p[0] - 0.1];
    }
    let mut above = selvedge_scenes::grid_sheet(4, 4, 0.11);
    for p in &mut above.positions {
        *p = [p[0] + 0.413, p[1] + 0.37, 0.021];
    }
    let (c, a, b) = (
        write("cloth.obj", &cloth),
        write("tilted.obj", &tilted),
        write("above.obj", &above),
    );
    let (gpu, cpu) = (dir.join("gpu.json"), dir.join("cpu.json"));
    let adapter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    let common = [
        "contacts",
        &c,
        "--obstacle",
        &a,
        "--obstacle",
        &b,
        "--thickness",
        "0.03",
    ];
    let out = selvedge(
        &[
            &common[..],
            &[
                "--json",
                gpu.to_str().unwrap(),
                "--check",
                "--adapter",
                &adapter,
            ],
        ]
        .concat(),
    );
    assert!(out.contains("cloth-object, found vs brute force (f64): 0 missing, 0 extra"));
    selvedge(&[&common[..], &["--json", cpu.to_str().unwrap(), "--cpu"]].concat());
    let read = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let (g, c) = (read(&gpu), read(&cpu));
    assert_eq!(g["cloth_object"], c["cloth_object"]);
    let list = |key: &str| -> Vec<Vec<u64>> {
        g["cloth_object"][key]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_u64().unwrap())
                    .collect()
            })
            .collect()
    };
    for key in ["vertex_face", "face_vertex", "edge_edge"] {
        let l = list(key);
        assert!(!l.is_empty(), "{key}");
        assert!(l.windows(2).all(|w| w[0] < w[1]), "{key}: sorted, unique");
    }
    let ee = list("edge_edge");
    assert!(ee
        .iter()
        .all(|e| e.len() == 5 && e[0] < e[1] && e[3] < e[4]));
    // Obstacle ids: both obstacles have contacts.
    for id in [0, 1] {
        assert!(
            list("vertex_face").iter().any(|r| r[1] == id),
            "obstacle {id}"
        );
    }
}

#[test]
fn contacts_to_with_a_moving_obstacle_json() {
    let dir = std::env::temp_dir().join(format!("selvedge-cli-occd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, mesh: &selvedge::Mesh| {
        let path = dir.join(name);
        let mut f = std::fs::File::create(&path).unwrap();
        selvedge_scenes::mesh_io::write_obj(mesh, &mut f).unwrap();
        path.to_str().unwrap().to_string()
    };
    // A resting cloth, and a small sheet shot down through it within the step: discrete
    // detection sees nothing at either end, CCD every crossing.
    let cloth = selvedge_scenes::grid_sheet(8, 8, 1.0 / 8.0);
    let mut through = selvedge_scenes::grid_sheet(3, 3, 0.1);
    for p in &mut through.positions {
        *p = [p[0] + 0.413, p[1] + 0.371, 0.4];
    }
    let mut below = through.clone();
    for p in &mut below.positions {
        p[2] = -0.4;
    }
    let (c, o0, o1) = (
        write("cloth.obj", &cloth),
        write("through0.obj", &through),
        write("through1.obj", &below),
    );
    let (gpu, cpu) = (dir.join("gpu.json"), dir.join("cpu.json"));
    let adapter = std::env::var("SELVEDGE_TEST_ADAPTER").unwrap_or_else(|_| "llvmpipe".into());
    let common = [
        "contacts",
        &c,
        "--to",
        &c,
        "--obstacle",
        &o0,
        "--obstacle-to",
        &o1,
        "--thickness",
        "0.01",
    ];
    let gpu_args = [
        "--json",
        gpu.to_str().unwrap(),
        "--check",
        "--adapter",
        &adapter,
    ];
    let out = selvedge(&[&common[..], &gpu_args].concat());
    assert!(
        out.contains("CPU mirror: same as the GPU's impacts"),
        "{out}"
    );
    selvedge(&[&common[..], &["--json", cpu.to_str().unwrap(), "--cpu"]].concat());
    let read = |p: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let (g, c) = (read(&gpu), read(&cpu));
    let o = &g["cloth_object"];
    let keys = |key: &str, n: usize| -> Vec<Vec<u64>> {
        o[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array().unwrap()[..n]
                    .iter()
                    .map(|x| x.as_u64().unwrap())
                    .collect()
            })
            .collect()
    };
    for key in ["vertex_face", "face_vertex", "edge_edge"] {
        assert!(
            o[key].as_array().unwrap().is_empty(),
            "{key}: no contact at the start"
        );
    }
    for (key, n) in [("face_vertex_ccd", 3), ("edge_edge_ccd", 5)] {
        let l = keys(key, n);
        assert!(!l.is_empty(), "{key}");
        assert!(l.windows(2).all(|w| w[0] < w[1]), "{key}: sorted, unique");
        assert_eq!(o[key], c["cloth_object"][key], "{key}: GPU == CPU");
        // The obstacle passes the cloth's plane at t = 0.5, earlier by h / 0.8 at most.
        for r in o[key].as_array().unwrap() {
            let t = r.as_array().unwrap()[n].as_f64().unwrap();
            assert!((0.48..=0.5).contains(&t), "{key}: t {t}");
        }
    }
    // The obstacle's vertices lie inside the cloth's square: each meets a cloth face (two or
    // more when it passes within h of a cloth edge).
    let mut hit: Vec<u64> = keys("face_vertex_ccd", 3).iter().map(|r| r[2]).collect();
    hit.sort();
    hit.dedup();
    assert_eq!(hit.len(), through.positions.len());
}
