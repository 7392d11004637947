//! `selvedge`: the main job (the drape scene at the paper's largest size), `scene` (the cloth
//! scenes and their pictures, or a static generated mesh as OBJ), `timings` (per-stage detector
//! timings on a folded cloth, GPU vs CPU), `contacts` on a mesh file, `bench`, `soak`, `adapters`.

mod scene_run;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};
use selvedge::gpu;
use selvedge::{Config, Contacts, Detector, Mesh, PassMode, Topology};
use selvedge_bench::timing::{self, CpuSampling, CpuTimes, GpuTimes, Sampling, Stat};
use selvedge_scenes as scene;

#[derive(Parser)]
#[command(
    name = "selvedge",
    version,
    about = "Cloth self-collision on any GPU (wgpu compute shaders)"
)]
struct Cli {
    /// Adapter for the default job (substring of name, driver or backend).
    #[arg(long, global = true)]
    adapter: Option<String>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Contacts of a mesh file (OBJ or PLY).
    Contacts {
        mesh: PathBuf,
        /// Continuous detection over a step to this mesh (same faces, end-of-step positions):
        /// adds "vertex_face_ccd" [v, f, t] and "edge_edge_ccd" [a, b, c, d, t] to the JSON.
        #[arg(long)]
        to: Option<PathBuf>,
        /// Contact distance h (>= 0), in the mesh's units.
        #[arg(long)]
        thickness: f32,
        /// Write the contacts as JSON here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Use the CPU path instead of a GPU.
        #[arg(long)]
        cpu: bool,
        /// Also run the f64 brute force and report any difference.
        #[arg(long)]
        check: bool,
        /// An obstacle mesh (OBJ or PLY; repeat for more): adds the "cloth_object" lists,
        /// indices into each file, obstacles numbered in the order given.
        #[arg(long = "obstacle")]
        obstacles: Vec<PathBuf>,
    },
    /// Run a cloth scene (drape, fold, crumple, twist) and write its pictures, OBJ frames, a
    /// per-frame CSV and a plot into --out; or write a static generated mesh (folded, crumpled,
    /// pleated, random) as one OBJ file --out.
    Scene {
        /// drape, fold, crumple, twist; or folded, crumpled, pleated, random (static OBJ).
        kind: String,
        /// About this many triangles (default: 2244 for cloth scenes, 36000 for static meshes).
        #[arg(long)]
        triangles: Option<usize>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder (cloth scenes; default scene-out/KIND) or OBJ file (static meshes).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Frames to run (cloth scenes), each a few steps.
        #[arg(long, default_value_t = 60)]
        frames: u32,
        /// PNG + OBJ frames to write, evenly spaced (cloth scenes).
        #[arg(long, default_value_t = 6)]
        pictures: u32,
        /// Picture width in pixels (a multiple of 32; height 3/4 of it).
        #[arg(long, default_value_t = 512)]
        width: u32,
        /// Also print GPU time per stage and check the last state's contacts against the CPU path.
        #[arg(long)]
        report: bool,
    },
    /// Per-stage timings of the detector on a folded cloth of about 36k triangles, GPU and CPU
    /// path, and whether their contact sets agree.
    Timings,
    /// The benchmark suite: Markdown report, JSON and SVG charts into --out.
    Bench {
        /// Scaling sizes in triangles (default: from the adapter).
        #[arg(long, value_delimiter = ',')]
        sizes: Vec<usize>,
        #[arg(long, default_value = "bench-out")]
        out: PathBuf,
        /// Timed runs per measurement.
        #[arg(long, default_value_t = 20)]
        runs: usize,
        /// Largest mesh checked against the f64 brute force.
        #[arg(long, default_value_t = 300_000)]
        max_oracle: usize,
        /// Smoke mode: smallest sizes, few runs.
        #[arg(long)]
        quick: bool,
        /// Folder of real frames (*.ply) to include.
        #[arg(long)]
        data: Option<PathBuf>,
        /// Wall-time budget in seconds: sections (and sizes) left when it is spent are
        /// skipped with a note in the report.
        #[arg(long)]
        budget_s: Option<f64>,
    },
    /// Soak: many frames of refit + detect on a moving scene; memory must stay flat and every
    /// checked frame equal the CPU path.
    Soak {
        #[arg(long, default_value_t = 10_000)]
        frames: u32,
        #[arg(long, default_value_t = 4_000)]
        triangles: usize,
        #[arg(long, default_value_t = 100)]
        check_every: u32,
    },
    /// List the adapters wgpu sees.
    Adapters,
}

fn main() {
    env_logger::init();
    let cli = Cli::parse();
    let result = match cli.command {
        None => pollster::block_on(main_job(cli.adapter.clone())),
        Some(Command::Timings) => pollster::block_on(default_job(cli.adapter.as_deref())),
        Some(Command::Contacts {
            to: Some(_),
            obstacles,
            ..
        }) if !obstacles.is_empty() => {
            Err("--to (CCD) does not take --obstacle yet: cloth–obstacle CCD is not built".into())
        }
        Some(Command::Contacts {
            mesh,
            to: Some(to),
            thickness,
            json,
            cpu,
            check,
            ..
        }) => pollster::block_on(ccd_contacts(
            &mesh,
            &to,
            thickness,
            json,
            cpu,
            check,
            cli.adapter.as_deref(),
        )),
        Some(Command::Contacts {
            mesh,
            to: None,
            thickness,
            json,
            cpu,
            check,
            obstacles,
        }) => pollster::block_on(contacts(
            &mesh,
            &obstacles,
            thickness,
            json,
            cpu,
            check,
            cli.adapter.as_deref(),
        )),
        Some(Command::Scene {
            kind,
            triangles,
            seed,
            out,
            frames,
            pictures,
            width,
            report,
        }) if selvedge_cloth::SCENES.contains(&kind.as_str()) => {
            let out = out.unwrap_or_else(|| PathBuf::from("scene-out").join(&kind));
            let o = scene_run::Options {
                name: kind,
                triangles: triangles.unwrap_or(2_244),
                seed,
                frames,
                pictures,
                width,
                out,
                adapter: cli.adapter.clone(),
                report,
            };
            pollster::block_on(scene_run::run(&o)).map(|_| ())
        }
        Some(Command::Scene {
            kind,
            triangles,
            seed,
            out,
            ..
        }) => match out {
            Some(out) => write_scene(&kind, triangles.unwrap_or(36_000), seed, &out),
            None => Err("--out FILE is needed for a static mesh".into()),
        },
        Some(Command::Bench {
            sizes,
            out,
            runs,
            max_oracle,
            quick,
            data,
            budget_s,
        }) => {
            let opts = selvedge_bench::Options {
                adapter: cli.adapter.clone(),
                sizes,
                out: out.clone(),
                runs,
                max_oracle,
                quick,
                data,
                budget: budget_s.map(Duration::from_secs_f64),
            };
            selvedge_bench::run(opts)
                .map(|_| println!("report written to {}", out.join("report.md").display()))
                .map_err(|e| e.into())
        }
        Some(Command::Soak {
            frames,
            triangles,
            check_every,
        }) => pollster::block_on(async {
            let (adapter, device, queue, pipelines) =
                selvedge_bench::device::open(cli.adapter.as_deref()).await?;
            println!("adapter: {}", gpu::describe(&adapter.get_info()));
            let r = selvedge_bench::soak::soak(
                &device,
                &queue,
                pipelines,
                triangles,
                frames,
                check_every,
            )?;
            println!("{}", serde_json::to_string_pretty(&r)?);
            if r.mismatches > 0
                || r.gpu_buffers_last > r.gpu_buffers_first
                || r.gpu_bytes_last > r.gpu_bytes_first
            {
                return Err("soak failed: mismatching frames or GPU memory growth".into());
            }
            Ok(())
        }),
        Some(Command::Adapters) => pollster::block_on(async {
            for a in gpu::adapters().await {
                println!("{}", gpu::describe(&a.get_info()));
            }
            Ok(())
        }),
    };
    if let Err(e) = result {
        eprintln!("selvedge: {e}");
        std::process::exit(1);
    }
}

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn ms(d: Duration) -> String {
    format!("{:9.3} ms", d.as_secs_f64() * 1e3)
}

/// "median (min) over N runs".
fn stat(s: &Stat) -> String {
    format!(
        "{} (min {}, {} runs)",
        ms(s.median).trim_start(),
        ms(s.min).trim_start(),
        s.runs
    )
}

fn counts(c: &Contacts) -> String {
    format!(
        "{} triangle pairs ({} adjacent), {} vertex-face, {} edge-edge",
        c.triangle_pairs.len(),
        c.triangle_pairs.iter().filter(|p| p.adjacent).count(),
        c.vertex_face.len(),
        c.edge_edge.len()
    ) + &if c.cloth_object.is_empty() {
        String::new()
    } else {
        let o = &c.cloth_object;
        format!(
            "; cloth-object {} vertex-face, {} face-vertex, {} edge-edge",
            o.vertex_face.len(),
            o.face_vertex.len(),
            o.edge_edge.len()
        )
    }
}

/// The main job: the drape scene at the paper's largest size (about 36k triangles), a short run
/// with per-stage GPU times, contacts, penetrations and pictures in selvedge-out/drape.
async fn main_job(adapter: Option<String>) -> Res<()> {
    let o = scene_run::Options {
        name: "drape".into(),
        triangles: 36_000,
        seed: 1,
        frames: 8,
        pictures: 2,
        width: 512,
        out: PathBuf::from("selvedge-out/drape"),
        adapter,
        report: true,
    };
    let rows = scene_run::run(&o).await?;
    let pen: usize = rows
        .iter()
        .map(|r| r.penetrations + r.obstacle_penetrations)
        .sum();
    if pen > 0 {
        return Err(format!("{pen} penetrating triangle pairs over the run").into());
    }
    Ok(())
}

async fn default_job(filter: Option<&str>) -> Res<()> {
    let mesh = scene::folded_cloth(36_000, 1);
    let h = 0.5 * scene::median_edge_length(&mesh);
    println!(
        "scene: folded cloth, {} triangles, {} vertices, h = {h:.5} (half the median edge)",
        mesh.num_triangles(),
        mesh.num_vertices()
    );
    let (adapter, device, queue, pipelines) = selvedge_bench::device::open(filter).await?;
    let info = adapter.get_info();
    println!("adapter: {}", gpu::describe(&info));
    let sampling = Sampling::for_adapter(&info, 21);
    let mut det = Detector::new(&device, &queue, pipelines, &mesh, Config::new(h))?;
    let detect = timing::time_detect(&mut det, &device, &queue, sampling).await?;
    let gpu_contacts =
        selvedge_bench::measure::with_pairs(&mut det, &device, &queue, detect.contacts.clone())
            .await?;
    let fused = timing::time_gpu(&mut det, &device, &queue, PassMode::Fused, sampling).await?;
    let split = timing::time_gpu(
        &mut det,
        &device,
        &queue,
        PassMode::PerStage,
        sampling.with_runs(9),
    )
    .await?;

    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles)?;
    let cpu = timing::time_cpu(
        &topo,
        &mesh.positions,
        h,
        CpuSampling {
            builds: 5,
            frames: 21,
            max: Duration::from_secs(10),
        },
    );
    print_table(&fused, &split, &cpu.stages);
    println!(
        "{:<34}{}   {}",
        "build (host wall / CPU)",
        ms(fused.build_wall.median),
        ms(cpu.build)
    );
    println!(
        "{:<34}{}   {}",
        "frame (host wall / CPU)",
        ms(fused.frame_wall.median),
        ms(cpu.frame.median)
    );
    println!(
        "\nend to end, what a caller pays per frame:\n  detect() wall (contacts only):  {}, {:.2} round trips per call\n  GPU frame (timestamps):         {}\n  CPU path frame:                 {}",
        stat(&detect.wall),
        detect.round_trips,
        stat(fused.frame()),
        stat(&cpu.frame)
    );
    println!(
        "  warm-up: {} frames in {} ({}); GPU frame median per round: {}",
        fused.warmup.frames,
        ms(fused.warmup.elapsed).trim_start(),
        if fused.warmup.settled {
            "settled"
        } else {
            "not settled"
        },
        round_medians(fused.frame())
    );
    let cpu_contacts = cpu.contacts;
    println!("GPU: {}", counts(&gpu_contacts));
    println!("CPU: {}", counts(&cpu_contacts));
    if gpu_contacts.same_sets(&cpu_contacts) {
        println!("GPU and CPU agree: identical pair, vertex-face and edge-edge sets");
        Ok(())
    } else {
        Err("GPU and CPU contact sets differ".into())
    }
}

fn round_medians(s: &Stat) -> String {
    let m: Vec<String> = s
        .round_medians
        .iter()
        .map(|d| format!("{:.3}", d.as_secs_f64() * 1e3))
        .collect();
    format!("[{}] ms", m.join(", "))
}

fn print_table(fused: &GpuTimes, split: &GpuTimes, c: &CpuTimes) {
    let src = if fused.has_timestamps {
        "GPU timestamps"
    } else {
        "no timestamps on this adapter"
    };
    println!(
        "\nmedians of {} runs in {} round(s) after warm-up ({src}; build stages from a pass-per-stage run)",
        fused.frame_gpu.runs, fused.rounds
    );
    println!("{:<34}{:>12}   {:>12}", "stage", "GPU", "CPU path");
    let rows: [(&str, Duration, Option<Duration>); 10] = [
        (
            "  centroid_aabb",
            split.pass("selvedge.centroid_aabb"),
            None,
        ),
        ("  longest_axis", split.pass("selvedge.longest_axis"), None),
        ("  bitonic_sort", split.pass("selvedge.bitonic_sort"), None),
        ("  subdivide", split.pass("selvedge.subdivide"), None),
        ("  subtree", split.pass("selvedge.subtree"), None),
        (
            "  r_triangle",
            fused.pass("selvedge.r_triangle"),
            Some(c.r_triangle),
        ),
        (
            "build (one fused pass for levels)",
            fused.build_gpu.median,
            Some(c.build + c.r_triangle),
        ),
        ("refit", fused.pass("selvedge.refit"), Some(c.refit)),
        (
            "traverse",
            fused.pass("selvedge.traverse"),
            Some(c.traverse),
        ),
        (
            "narrow_phase",
            fused.pass("selvedge.narrow_phase"),
            Some(c.narrow_phase),
        ),
    ];
    for (name, g, cpu) in rows {
        println!("{name:<34}{}   {}", ms(g), cpu.map(ms).unwrap_or_default());
    }
    println!(
        "{:<34}{}   {}",
        "frame (refit+traverse+narrow+order)",
        ms(fused.frame_gpu.median),
        ms(c.refit + c.traverse + c.narrow_phase)
    );
}

async fn contacts(
    path: &std::path::Path,
    obstacle_paths: &[PathBuf],
    h: f32,
    json: Option<PathBuf>,
    use_cpu: bool,
    check: bool,
    filter: Option<&str>,
) -> Res<()> {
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
        let mut det = Detector::new(&device, &queue, pipelines, mesh, Config::new(h))?;
        for o in &obstacles {
            det.add_obstacle(&queue, o)?;
        }
        let d = timing::time_detect(&mut det, &device, &queue, sampling).await?;
        // The pairs of the last `detect` (before `time_gpu` records frames of its own).
        let c = selvedge_bench::measure::with_pairs(&mut det, &device, &queue, d.contacts.clone())
            .await?;
        let t = timing::time_gpu(&mut det, &device, &queue, PassMode::Fused, sampling).await?;
        println!(
            "GPU: build {} frame {} (GPU time{}); host wall build {} frame {}",
            ms(t.build_gpu.median),
            ms(t.frame_gpu.median),
            if t.has_timestamps { "" } else { " unavailable" },
            ms(t.build_wall.median),
            ms(t.frame_wall.median)
        );
        println!(
            "GPU frame {}; detect() end to end {}, {:.2} round trips per call; GPU frame median per round {}",
            stat(t.frame()),
            stat(&d.wall),
            d.round_trips,
            round_medians(t.frame())
        );
        (info.name, c)
    };
    println!("{} in {} total", counts(&found), ms(t0.elapsed()));
    if check {
        let band = selvedge::validate::band(&mesh.positions, h);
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

/// `contacts MESH_T0 --to MESH_T1`: contacts within h at the start of the step and the
/// earliest impacts over it (CCD), on a GPU or the CPU mirror; `--check` compares the GPU's
/// impact sets with the CPU mirror's.
async fn ccd_contacts(
    path: &std::path::Path,
    to: &std::path::Path,
    h: f32,
    json: Option<PathBuf>,
    use_cpu: bool,
    check: bool,
    filter: Option<&str>,
) -> Res<()> {
    let loaded = selvedge_scenes::mesh_io::load_mesh(path)?;
    let end = selvedge_scenes::mesh_io::load_mesh(to)?.mesh;
    let mesh = &loaded.mesh;
    if end.triangles != mesh.triangles {
        return Err(format!(
            "{} and {} have different faces",
            path.display(),
            to.display()
        )
        .into());
    }
    selvedge::check_thickness(h)?;
    selvedge::check_positions(&mesh.positions)?;
    selvedge::check_positions(&end.positions)?;
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles)?;
    println!(
        "{} -> {}: {} vertices, {} triangles",
        path.display(),
        to.display(),
        mesh.num_vertices(),
        mesh.num_triangles()
    );
    let on_cpu = || {
        let mut cpu = selvedge::cpu::CpuPipeline::new(&topo, &mesh.positions, true);
        cpu.frame_ccd(&topo, &mesh.positions, &end.positions, h)
            .0
            .into_contacts()
    };
    let (adapter_name, found) = if use_cpu {
        let t = Instant::now();
        let c = on_cpu();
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
        det.write_end_positions(&queue, &end.positions)?;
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
    println!(
        "{}; {} vertex-face and {} edge-edge impacts over the step",
        counts(&found),
        found.vertex_face_ccd.len(),
        found.edge_edge_ccd.len()
    );
    if check && !use_cpu {
        let cpu = on_cpu();
        let same =
            cpu.vf_ccd_keys() == found.vf_ccd_keys() && cpu.ee_ccd_keys() == found.ee_ccd_keys();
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
    Ok(cpu.cloth_object(topo, &mesh.positions, &with, h))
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
    let mut all = mesh.positions.clone();
    obstacles
        .iter()
        .for_each(|o| all.extend_from_slice(&o.positions));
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

fn write_scene(kind: &str, triangles: usize, seed: u64, out: &std::path::Path) -> Res<()> {
    let mesh = match kind {
        "folded" => scene::folded_cloth(triangles, seed),
        "crumpled" => scene::crumpled_cloth(triangles, seed),
        "pleated" => scene::pleated_cloth(triangles, seed),
        "random" => scene::random_triangles(triangles, 0.02, seed),
        other => {
            return Err(format!(
                "unknown scene {other:?} (drape, fold, crumple, twist; static: folded, crumpled, pleated, random)"
            )
            .into())
        }
    };
    let mut w = std::io::BufWriter::new(std::fs::File::create(out)?);
    selvedge_scenes::mesh_io::write_obj(&mesh, &mut w)?;
    println!(
        "wrote {}: {kind}, {} triangles, {} vertices, median edge {}",
        out.display(),
        mesh.num_triangles(),
        mesh.num_vertices(),
        scene::median_edge_length(&mesh)
    );
    Ok(())
}
