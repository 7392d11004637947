//! `selvedge contacts MESH [--to MESH] [--obstacle MESH]`: contacts (and CCD impacts) on a mesh
//! file, on a GPU or the CPU path, with `--check` against the f64 brute force and `--json`.

use std::path::PathBuf;
use std::time::Instant;

use selvedge::gpu;
use selvedge::{Config, Contacts, Detector, Mesh, PassMode, Topology};
use selvedge_bench::timing::{self, Sampling};

use crate::{counts, ms, phases, round_medians, stat, Res};

/// What `contacts` does beside finding them: write JSON, use the CPU path, check against the
/// brute force, print a pass-per-stage profile; `unordered`: without the GPU ordering.
pub struct Outputs {
    pub json: Option<PathBuf>,
    pub cpu: bool,
    pub check: bool,
    pub profile: bool,
    pub unordered: bool,
    /// `Config::chunked_readback` (None: the default).
    pub chunked_readback_above: Option<u64>,
}

pub async fn run(
    path: &std::path::Path,
    obstacle_paths: &[PathBuf],
    h: f32,
    out: Outputs,
    filter: Option<&str>,
) -> Res<()> {
    let Outputs {
        json,
        cpu: use_cpu,
        check,
        profile,
        unordered,
        chunked_readback_above,
    } = out;
    let loaded = selvedge_scenes::mesh_io::load_mesh(path)?;
    let mesh: &Mesh = &loaded.mesh;
    selvedge::check_thickness(h)?;
    selvedge::check_positions(&mesh.positions)?;
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles)?;
    println!(
        "{}: {} vertices, {} triangles{}",
        path.display(),
        mesh.num_vertices(),
        mesh.num_triangles(),
        if loaded.fan_triangulated {
            format!(" (from {} faces, fan-triangulated)", loaded.source_faces)
        } else {
            String::new()
        }
    );
    let mut obstacles = Vec::new();
    for p in obstacle_paths {
        let o = selvedge_scenes::mesh_io::load_mesh(p)?.mesh;
        selvedge::check_positions(&o.positions)?;
        println!(
            "obstacle {}: {}: {} vertices, {} triangles",
            obstacles.len(),
            p.display(),
            o.num_vertices(),
            o.num_triangles()
        );
        obstacles.push(o);
    }
    let obstacles: Vec<&Mesh> = obstacles.iter().collect();
    let t0 = Instant::now();
    let (adapter_name, found) = if use_cpu {
        let (mut contacts, t) = timing::run_cpu(&topo, &mesh.positions, h);
        if !obstacles.is_empty() {
            contacts.cloth_object = cpu_cloth_object(&topo, mesh, &obstacles, h)?;
        }
        println!(
            "CPU path: build {} frame {}",
            ms(t.build + t.r_triangle),
            ms(t.refit + t.traverse + t.narrow_phase)
        );
        ("cpu".to_string(), contacts)
    } else {
        let (adapter, device, queue, pipelines) = selvedge_bench::device::open(filter).await?;
        let info = adapter.get_info();
        println!("adapter: {}", gpu::describe(&info));
        let sampling = Sampling::for_adapter(&info, 6);
        let defaults = Config::new(h);
        let config = Config {
            order_on_gpu: !unordered,
            chunked_readback: chunked_readback_above.or(defaults.chunked_readback),
            ..defaults
        };
        if unordered {
            println!("GPU ordering off (Config::order_on_gpu): detect sorts on the host");
        }
        let mut det = Detector::new(&device, &queue, pipelines, mesh, config)?;
        for o in &obstacles {
            det.add_obstacle(&queue, o)?;
        }
        // GPU timings first: the detect calls' host work (with --unordered a host sort of every
        // record, seconds on dense scenes) idles the GPU, and its clock drops for the timings
        // that follow (../shared/GPU.md; benches/results/nvidia-h100/ab_radix_sort.txt).
        let t = timing::time_gpu(&mut det, &device, &queue, PassMode::Fused, sampling).await?;
        let per_stage = match profile {
            true => Some(
                timing::time_gpu(&mut det, &device, &queue, PassMode::PerStage, sampling).await?,
            ),
            false => None,
        };
        println!(
            "GPU: build {} frame {} (GPU time{}); host wall build {} frame {}",
            ms(t.build_gpu.median),
            ms(t.frame_gpu.median),
            if t.has_timestamps { "" } else { " unavailable" },
            ms(t.build_wall.median),
            ms(t.frame_wall.median)
        );
        if let Some(p) = per_stage {
            let passes: Vec<String> = p
                .passes
                .iter()
                .map(|(l, d)| format!("{} {}", l.trim_start_matches("selvedge."), ms(*d)))
                .collect();
            println!(
                "pass-per-stage profile (GPU medians, pass overhead included): {}",
                passes.join(", ")
            );
        }
        let d = timing::time_detect(&mut det, &device, &queue, sampling).await?;
        // The pairs of the last `detect`.
        let c = selvedge_bench::measure::with_pairs(&mut det, &device, &queue, d.contacts.clone())
            .await?;
        println!(
            "GPU frame {}; detect_into() end to end {} ({}; {} readback chunks), in one submission {} ({}), detect() (new lists) {}, detect_view() (in place) {}, detect_view() reading every record {}, {:.2} round trips per call; GPU frame median per round {}",
            stat(t.frame()),
            stat(&d.wall),
            phases(&d.phases),
            d.readback_chunks,
            stat(&d.whole),
            phases(&d.whole_phases),
            stat(&d.fresh),
            stat(&d.view),
            stat(&d.view_read),
            d.round_trips,
            round_medians(t.frame())
        );
        (info.name, c)
    };
    println!("{} in {} total", counts(&found), ms(t0.elapsed()));
    if check {
        let band = selvedge::validate::band(&[mesh], h);
        let t = Instant::now();
        let oracle = selvedge::cpu::brute_force::contacts(mesh, &topo, h as f64, band);
        let cmp = selvedge::validate::compare_with_oracle(&found, &oracle, band);
        println!(
            "brute force (f64, {}): {} missing, {} extra, {} borderline within {band:.2e} of h ({} of them reported)",
            ms(t.elapsed()),
            cmp.missing.len(),
            cmp.extra.len(),
            cmp.borderline,
            cmp.borderline_found
        );
        if !cmp.is_exact() {
            return Err(format!(
                "differs from brute force: {:?} {:?}",
                cmp.missing.first(),
                cmp.extra.first()
            )
            .into());
        }
        if !obstacles.is_empty() {
            check_cloth_object(&topo, mesh, &obstacles, &found, h)?;
        }
    }
    if let Some(out) = json {
        let mut doc = json_doc(&loaded, h, &adapter_name, &found);
        if !obstacles.is_empty() {
            let o = &found.cloth_object;
            doc["cloth_object"] = serde_json::json!({
                "vertex_face": o.vf_keys(),
                "face_vertex": o.fv_keys(),
                "edge_edge": o.ee_keys(),
            });
        }
        std::fs::write(&out, serde_json::to_string(&doc)?)?;
        println!("wrote {}", out.display());
    }
    Ok(())
}

/// The `contacts --json` document (the CCD lists only when found has any or `ccd`).
fn json_doc(
    loaded: &selvedge_scenes::mesh_io::LoadedMesh,
    h: f32,
    adapter: &str,
    found: &Contacts,
) -> serde_json::Value {
    let mesh = &loaded.mesh;
    serde_json::json!({
        "triangles": mesh.num_triangles(),
        "vertices": mesh.num_vertices(),
        "thickness": h,
        "adapter": adapter,
        "source_faces": loaded.source_faces,
        "triangulation": if loaded.fan_triangulated { "fan (polygons split in file order)" } else { "none (all faces are triangles)" },
        "triangle_pairs": found.pair_keys().iter().map(|p| [p.0, p.1]).collect::<Vec<_>>(),
        "vertex_face": found.vf_keys().iter().map(|p| [p.0, p.1]).collect::<Vec<_>>(),
        "edge_edge": found.ee_keys(),
    })
}

/// What `contacts --to` reads: the cloth at both ends of the step and its obstacles (each
/// static, or with its end in `obstacles_to`).
pub struct Step<'a> {
    pub path: &'a std::path::Path,
    pub to: &'a std::path::Path,
    pub obstacles: &'a [PathBuf],
    pub obstacles_to: &'a [PathBuf],
}

/// The end-of-step positions in `to` of `start` (read from `path`): the same faces.
fn end_of(start: &Mesh, path: &std::path::Path, to: &std::path::Path) -> Res<Vec<[f32; 3]>> {
    let end = selvedge_scenes::mesh_io::load_mesh(to)?.mesh;
    if end.triangles != start.triangles {
        return Err(format!(
            "{} and {} have different faces",
            path.display(),
            to.display()
        )
        .into());
    }
    selvedge::check_positions(&start.positions)?;
    selvedge::check_positions(&end.positions)?;
    Ok(end.positions)
}

/// `contacts MESH_T0 --to MESH_T1 [--obstacle O [--obstacle-to O1]]`: contacts within h at the
/// start of the step and the earliest impacts over it (CCD), cloth–object ones too, on a GPU or
/// the CPU mirror; `--check` compares the GPU's impact sets with the CPU mirror's.
pub async fn ccd(
    step: Step<'_>,
    h: f32,
    json: Option<PathBuf>,
    use_cpu: bool,
    check: bool,
    filter: Option<&str>,
) -> Res<()> {
    let (path, to) = (step.path, step.to);
    let loaded = selvedge_scenes::mesh_io::load_mesh(path)?;
    let mesh = &loaded.mesh;
    let end = end_of(mesh, path, to)?;
    selvedge::check_thickness(h)?;
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles)?;
    println!(
        "{} -> {}: {} vertices, {} triangles",
        path.display(),
        to.display(),
        mesh.num_vertices(),
        mesh.num_triangles()
    );
    if !step.obstacles_to.is_empty() && step.obstacles_to.len() != step.obstacles.len() {
        return Err("give one --obstacle-to per --obstacle, or none".into());
    }
    let mut obstacles = Vec::new();
    for (i, p) in step.obstacles.iter().enumerate() {
        let o = selvedge_scenes::mesh_io::load_mesh(p)?.mesh;
        let o_end = match step.obstacles_to.get(i) {
            Some(q) => end_of(&o, p, q)?,
            None => {
                selvedge::check_positions(&o.positions)?;
                o.positions.clone()
            }
        };
        println!(
            "obstacle {i}: {}: {} vertices, {} triangles{}",
            p.display(),
            o.num_vertices(),
            o.num_triangles(),
            if step.obstacles_to.is_empty() {
                ", static"
            } else {
                ", moving"
            }
        );
        obstacles.push((o, o_end));
    }
    let on_cpu = || -> Res<Contacts> {
        let mut cpu = selvedge::cpu::CpuPipeline::new(&topo, &mesh.positions, true);
        let mut c = cpu
            .frame_ccd(&topo, &mesh.positions, &end, h)?
            .into_contacts();
        if !obstacles.is_empty() {
            use selvedge::cpu::cloth_object::CpuObstacle;
            let mut built = Vec::new();
            for (o, _) in &obstacles {
                let t = Topology::new(o.num_vertices(), &o.triangles)?;
                built.push(CpuObstacle::new(t, &o.positions, true));
            }
            let with: Vec<_> = built
                .iter()
                .zip(&obstacles)
                .map(|(b, (o, e))| (b, &o.positions[..], &e[..]))
                .collect();
            c.cloth_object = cpu.cloth_object_ccd(&topo, (&mesh.positions, &end), &with, h)?;
        }
        Ok(c)
    };
    let (adapter_name, found) = if use_cpu {
        let t = Instant::now();
        let c = on_cpu()?;
        println!("CPU path: {} (build and frame)", ms(t.elapsed()));
        ("cpu".to_string(), c)
    } else {
        let (adapter, device, queue, pipelines) = selvedge_bench::device::open(filter).await?;
        let info = adapter.get_info();
        println!("adapter: {}", gpu::describe(&info));
        let config = Config {
            ccd: true,
            read_pairs: true,
            ..Config::new(h)
        };
        let mut det = Detector::new(&device, &queue, pipelines, mesh, config)?;
        det.write_end_positions(&queue, &end)?;
        for (o, o_end) in &obstacles {
            let id = det.add_obstacle(&queue, o)?;
            det.write_obstacle_end_positions(&queue, id, o_end)?;
        }
        let t = Instant::now();
        det.detect(&device, &queue).await?;
        let first = t.elapsed();
        let t = Instant::now();
        let c = det.detect(&device, &queue).await?;
        println!(
            "GPU detect() with CCD: first call (build, regrow) {}, next {}",
            ms(first),
            ms(t.elapsed())
        );
        (info.name, c)
    };
    let o = &found.cloth_object;
    println!(
        "{}; {} vertex-face and {} edge-edge impacts over the step{}",
        counts(&found),
        found.vertex_face_ccd.len(),
        found.edge_edge_ccd.len(),
        if obstacles.is_empty() {
            String::new()
        } else {
            format!(
                "; cloth-object: {} vertex-face, {} face-vertex, {} edge-edge impacts",
                o.vertex_face_ccd.len(),
                o.face_vertex_ccd.len(),
                o.edge_edge_ccd.len()
            )
        }
    );
    if check && !use_cpu {
        let cpu = on_cpu()?;
        let (a, b) = (&cpu.cloth_object, &found.cloth_object);
        let same = cpu.vf_ccd_keys() == found.vf_ccd_keys()
            && cpu.ee_ccd_keys() == found.ee_ccd_keys()
            && a.vf_ccd_keys() == b.vf_ccd_keys()
            && a.fv_ccd_keys() == b.fv_ccd_keys()
            && a.ee_ccd_keys() == b.ee_ccd_keys();
        println!(
            "CPU mirror: {} the GPU's impacts",
            if same { "same as" } else { "differs from" }
        );
        if !same {
            return Err("GPU and CPU mirror impacts differ".into());
        }
    }
    if let Some(out) = json {
        let mut doc = json_doc(&loaded, h, &adapter_name, &found);
        doc["to"] = serde_json::json!(to.display().to_string());
        doc["vertex_face_ccd"] = found
            .vertex_face_ccd
            .iter()
            .map(|c| serde_json::json!([c.vertex, c.face, c.t]))
            .collect();
        doc["edge_edge_ccd"] = found
            .edge_edge_ccd
            .iter()
            .map(|c| serde_json::json!([c.a[0], c.a[1], c.b[0], c.b[1], c.t]))
            .collect();
        if !obstacles.is_empty() {
            doc["cloth_object"] = serde_json::json!({
                "vertex_face": o.vf_keys(),
                "face_vertex": o.fv_keys(),
                "edge_edge": o.ee_keys(),
                "vertex_face_ccd": o.vertex_face_ccd.iter()
                    .map(|c| serde_json::json!([c.vertex, c.obstacle, c.face, c.t]))
                    .collect::<Vec<_>>(),
                "face_vertex_ccd": o.face_vertex_ccd.iter()
                    .map(|c| serde_json::json!([c.face, c.obstacle, c.vertex, c.t]))
                    .collect::<Vec<_>>(),
                "edge_edge_ccd": o.edge_edge_ccd.iter()
                    .map(|c| serde_json::json!([c.a[0], c.a[1], c.obstacle, c.b[0], c.b[1], c.t]))
                    .collect::<Vec<_>>(),
            });
        }
        std::fs::write(&out, serde_json::to_string(&doc)?)?;
        println!("wrote {}", out.display());
    }
    Ok(())
}

/// The cloth–object lists on the CPU path (mirror of the GPU stages).
fn cpu_cloth_object(
    topo: &Topology,
    mesh: &Mesh,
    obstacles: &[&Mesh],
    h: f32,
) -> Res<selvedge::ClothObjectContacts> {
    use selvedge::cpu::cloth_object::CpuObstacle;
    let cpu = selvedge::cpu::CpuPipeline::new(topo, &mesh.positions, true);
    let mut built = Vec::new();
    for o in obstacles {
        let t = Topology::new(o.num_vertices(), &o.triangles)?;
        built.push(CpuObstacle::new(t, &o.positions, true));
    }
    let with: Vec<_> = built
        .iter()
        .zip(obstacles)
        .map(|(b, o)| (b, &o.positions[..]))
        .collect();
    Ok(cpu.cloth_object(topo, &mesh.positions, &with, h)?)
}

/// `--check` for the cloth–object lists: the found ones and the CPU mirror's, each exact against
/// the f64 brute force outside the band.
fn check_cloth_object(
    topo: &Topology,
    mesh: &Mesh,
    obstacles: &[&Mesh],
    found: &Contacts,
    h: f32,
) -> Res<()> {
    let all: Vec<&Mesh> = std::iter::once(mesh)
        .chain(obstacles.iter().copied())
        .collect();
    let band = selvedge::validate::band(&all, h);
    let oracle = selvedge::cpu::brute_force::cloth_object(mesh, obstacles, h as f64, band);
    let mirror = cpu_cloth_object(topo, mesh, obstacles, h)?;
    for (who, lists) in [("found", &found.cloth_object), ("CPU mirror", &mirror)] {
        let cmp = selvedge::validate::compare_cloth_object(lists, &oracle, band);
        println!(
            "cloth-object, {who} vs brute force (f64): {} missing, {} extra, {} borderline within {band:.2e} of h ({} of them reported)",
            cmp.missing.len(),
            cmp.extra.len(),
            cmp.borderline,
            cmp.borderline_found
        );
        if !cmp.is_exact() || !lists.is_canonical() {
            return Err(format!(
                "cloth-object lists ({who}) differ from brute force or are not canonical: {:?} {:?}",
                cmp.missing.first(),
                cmp.extra.first()
            )
            .into());
        }
    }
    Ok(())
}
