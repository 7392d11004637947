//! `selvedge`: the main job (the drape scene at the paper's largest size), `scene` (the cloth
//! scenes and their pictures, or a static generated mesh as OBJ), `timings` (per-stage detector
//! timings on a folded cloth, GPU vs CPU), `contacts` on a mesh file, `bench`, `soak`, `adapters`.

mod contacts;
mod scene_run;
mod timings;

use std::path::PathBuf;
use std::time::Duration;

use clap::{Parser, Subcommand};
use selvedge::gpu;
use selvedge::Contacts;
use selvedge_bench::timing::Stat;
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
        /// indices into each file, obstacles numbered in the order given. With --to, static
        /// over the step unless --obstacle-to gives its end.
        #[arg(long = "obstacle")]
        obstacles: Vec<PathBuf>,
        /// With --to: the end of the step of each obstacle, in --obstacle's order (give one
        /// per obstacle, or none): adds "vertex_face_ccd" [v, o, f, t], "face_vertex_ccd"
        /// [f, o, v, t] and "edge_edge_ccd" [a, b, o, c, d, t] to "cloth_object".
        #[arg(long = "obstacle-to", requires = "to")]
        obstacles_to: Vec<PathBuf>,
        /// Also time a pass-per-stage recording (each build level and each step of the
        /// canonical ordering in a timestamped pass of its own) and print each pass's median.
        #[arg(long, conflicts_with_all = ["to", "cpu"])]
        profile: bool,
        /// Skip the GPU ordering (`Config::order_on_gpu` off): frames without it, `detect`
        /// sorting on the host.
        #[arg(long, conflicts_with_all = ["to", "cpu"])]
        unordered: bool,
        /// `Config::chunked_readback`: records past this many bytes come back in chunks (the
        /// timing interleaves `detect_into` so against one submission).
        #[arg(long, conflicts_with_all = ["to", "cpu"])]
        chunked_readback_above: Option<u64>,
    },
    /// Run a cloth scene (drape, fold, crumple, twist) and write its pictures, OBJ frames, a
    /// per-frame CSV and a plot into --out; or write a static generated mesh (folded, crumpled,
    /// pleated, random, newton, newton-copies) as one OBJ file --out.
    Scene {
        /// drape, fold, crumple, twist; or folded, crumpled, pleated, random, newton, newton-copies
        /// (static OBJ).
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
        /// Cloth scenes: stop each step short of its earliest self impact (CCD after the
        /// response, a guard against tunneling).
        #[arg(long)]
        ccd: bool,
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
        /// Only these sections (paper, peers, scaling, real, speed; default: all), e.g. to
        /// split the suite over two calls of a time-limited machine.
        #[arg(long, value_delimiter = ',', value_parser = clap::builder::PossibleValuesParser::new(selvedge_bench::SECTIONS.map(|s| s.0)))]
        sections: Vec<String>,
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
        Some(Command::Timings) => pollster::block_on(timings::run(cli.adapter.as_deref())),
        Some(Command::Contacts {
            mesh,
            to: Some(to),
            thickness,
            json,
            cpu,
            check,
            obstacles,
            obstacles_to,
            ..
        }) => pollster::block_on(contacts::ccd(
            contacts::Step {
                path: &mesh,
                to: &to,
                obstacles: &obstacles,
                obstacles_to: &obstacles_to,
            },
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
            profile,
            unordered,
            chunked_readback_above,
            ..
        }) => pollster::block_on(contacts::run(
            &mesh,
            &obstacles,
            thickness,
            contacts::Outputs {
                json,
                cpu,
                check,
                profile,
                unordered,
                chunked_readback_above,
            },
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
            ccd,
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
                ccd,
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
            sections,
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
                sections,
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

/// `detect_into`'s phases, medians: "record X, wait Y, convert Z".
fn phases(p: &[Stat; 3]) -> String {
    let [record, wait, convert] = p.each_ref().map(|p| ms(p.median));
    format!(
        "record {}, wait {}, convert {}",
        record.trim_start(),
        wait.trim_start(),
        convert.trim_start()
    )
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
        ccd: false,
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

fn round_medians(s: &Stat) -> String {
    let m: Vec<String> = s
        .round_medians
        .iter()
        .map(|d| format!("{:.3}", d.as_secs_f64() * 1e3))
        .collect();
    format!("[{}] ms", m.join(", "))
}

fn write_scene(kind: &str, triangles: usize, seed: u64, out: &std::path::Path) -> Res<()> {
    let mesh = match kind {
        "folded" => scene::folded_cloth(triangles, seed),
        "crumpled" => scene::crumpled_cloth(triangles, seed),
        "pleated" => scene::pleated_cloth(triangles, seed),
        "random" => scene::random_triangles(triangles, 0.02, seed),
        // Newton's benchmark: two sheets 0.006 apart, cell 0.01 (h = 0.012 there); 260,100
        // triangles (256 x 256 vertices a sheet) for --triangles 260100.
        "newton" => {
            let n = ((triangles as f64 / 4.0).sqrt().round() as usize + 1).max(2);
            selvedge_scenes::newton::two_sheets(n, 0.01, 0.006)
        }
        // Its second scene: copies of the 16 x 16 two-sheet version laid apart (900 triangles
        // each; 921,600 triangles for --triangles 921600).
        "newton-copies" => {
            selvedge_scenes::newton::sheet_copies(16, triangles.div_ceil(900).max(1), 0.01, 0.006)
        }
        other => {
            return Err(format!(
                "unknown scene {other:?} (drape, fold, crumple, twist; static: folded, crumpled, pleated, random, newton, newton-copies)"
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
