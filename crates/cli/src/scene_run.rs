//! `selvedge scene NAME` for the cloth scenes (drape, fold, crumple, twist) and the main job:
//! run the GPU cloth model, write OBJ and PNG frames, a contact-sheet strip, a per-frame CSV
//! and a plot of contacts, penetrations and step time.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;
use selvedge::cpu::brute_force;
use selvedge::gpu;
use selvedge::validate::{self, Comparison};
use selvedge_cloth::render::{Image, Renderer};
use selvedge_cloth::{FrameStats, Iterations, Run, Scene};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// What to run and where the files go.
pub struct Options {
    pub name: String,
    pub triangles: usize,
    pub seed: u64,
    pub frames: u32,
    /// PNG + OBJ frames written (evenly spaced, the last frame included).
    pub pictures: u32,
    pub width: u32,
    pub out: PathBuf,
    pub adapter: Option<String>,
    /// GPU timestamps per stage, and the last frame's contacts checked against the CPU path.
    pub report: bool,
    /// The model's CCD guard (`Scene::ccd`): each step stopped short of its earliest impact.
    pub ccd: bool,
}

/// Whether frame `f` (1-based) of `frames` gets a picture.
fn pictured(f: u32, frames: u32, pictures: u32) -> bool {
    let k = pictures.clamp(1, frames.max(1));
    (1..=k).any(|i| (i * frames).div_ceil(k) == f)
}

fn write_obj(path: &Path, positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> Res<()> {
    let mesh = selvedge::Mesh::new(positions.to_vec(), triangles.to_vec());
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    selvedge_scenes::mesh_io::write_obj(&mesh, &mut w)?;
    w.flush()?;
    Ok(())
}

/// One plotted column of the per-frame rows.
type Column = Box<dyn Fn(&FrameStats) -> f64>;

/// The plot: contacts, penetrations and step time over frames, one panel each.
pub fn plot(path: &Path, title: &str, rows: &[FrameStats]) -> Res<()> {
    let root = SVGBackend::new(path, (720, 720)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.titled(title, ("sans-serif", 18))?.split_evenly((3, 1));
    let n = rows.len().max(2) as u32;
    let self_contacts: Column = Box::new(|r| f64::from(r.vertex_face + r.edge_edge));
    let object_contacts: Column = Box::new(|r| f64::from(r.object_vf + r.object_fv + r.object_ee));
    let penetrations: Column = Box::new(|r| (r.penetrations + r.obstacle_penetrations) as f64);
    let step_ms: Column = Box::new(|r| r.step_ms);
    let panels_of: [(&str, Vec<(Column, RGBColor)>); 3] = [
        (
            "contacts: self (blue), cloth-object (green)",
            vec![(self_contacts, BLUE), (object_contacts, GREEN)],
        ),
        ("penetrations", vec![(penetrations, RED)]),
        ("step ms (wall)", vec![(step_ms, BLACK)]),
    ];
    for (area, (label, lines)) in panels.iter().zip(panels_of) {
        let top = lines
            .iter()
            .flat_map(|(f, _)| rows.iter().map(f))
            .fold(1.0, f64::max)
            * 1.1;
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(60)
            .caption(label, ("sans-serif", 14))
            .build_cartesian_2d(1u32..n, 0f64..top)?;
        chart.configure_mesh().x_desc("frame").draw()?;
        for (f, colour) in lines {
            chart.draw_series(LineSeries::new(
                rows.iter().map(|r| (r.frame, f(r))),
                colour.stroke_width(2),
            ))?;
        }
    }
    root.present()?;
    Ok(())
}

/// Runs a cloth scene and writes its files. Returns the per-frame rows.
pub async fn run(o: &Options) -> Res<Vec<FrameStats>> {
    let scene = Scene {
        ccd: o.ccd,
        ..Scene::new(&o.name, o.triangles, o.seed)?
    };
    std::fs::create_dir_all(&o.out)?;
    let (adapter, device, queue, pipelines) =
        selvedge_bench::device::open(o.adapter.as_deref()).await?;
    println!("adapter: {}", gpu::describe(&adapter.get_info()));
    println!(
        "scene {}: {} triangles, {} vertices, h = {:.5} (0.4 cells), {} frames of {} steps",
        scene.name,
        scene.mesh.num_triangles(),
        scene.mesh.num_vertices(),
        scene.h,
        o.frames,
        scene.steps_per_frame
    );
    let (eye, target) = (scene.eye, scene.target);
    let mut run = Run::new(
        &device,
        &queue,
        pipelines,
        scene,
        Iterations::default(),
        o.report,
    )?;
    let mut renderer = Renderer::new(&device, o.width, o.width * 3 / 4);
    let bar = ProgressBar::new(u64::from(o.frames));
    bar.set_style(
        ProgressStyle::with_template(
            "{msg:>10} [{bar:40}] {pos}/{len} frames, {elapsed} (eta {eta})",
        )?
        .progress_chars("=> "),
    );
    bar.set_message(o.name.clone());
    let mut rows = Vec::new();
    let mut strip: Vec<Image> = Vec::new();
    let mut csv = std::io::BufWriter::new(std::fs::File::create(o.out.join("frames.csv"))?);
    writeln!(csv, "{}", FrameStats::CSV_HEADER)?;
    let t0 = Instant::now();
    for f in 1..=o.frames {
        let stats = run.frame(&device, &queue).await?;
        writeln!(csv, "{}", stats.csv_row())?;
        if pictured(f, o.frames, o.pictures) {
            let positions = run.positions(&device, &queue).await?;
            write_obj(
                &o.out.join(format!("frame_{f:04}.obj")),
                &positions,
                &run.scene.mesh.triangles,
            )?;
            renderer.set_obstacle(&device, &run.scene.obstacle_mesh(run.step));
            let c = &run.cloth;
            let image = renderer
                .render(
                    &device,
                    &queue,
                    &c.positions,
                    &c.touched,
                    &c.triangles,
                    c.num_tris,
                    eye,
                    target,
                )
                .await?;
            selvedge_cloth::png::write(&o.out.join(format!("frame_{f:04}.png")), &image)?;
            strip.push(image.half());
        }
        rows.push(stats);
        bar.inc(1);
    }
    bar.finish_and_clear();
    csv.flush()?;
    let wall = t0.elapsed();
    selvedge_cloth::png::write(&o.out.join("strip.png"), &Image::strip(&strip))?;
    plot(
        &o.out.join("plot.svg"),
        &format!("{} ({} triangles)", o.name, run.scene.mesh.num_triangles()),
        &rows,
    )?;
    summarize(&run, &rows, wall.as_secs_f64());
    if o.ccd {
        println!(
            "CCD guard: {} of {} steps stopped short of an impact",
            run.guard_stops, run.step
        );
    }
    if o.report {
        report(&mut run, &device, &queue).await?;
    }
    println!(
        "pictures, OBJ frames, frames.csv, plot.svg and strip.png in {}",
        o.out.display()
    );
    Ok(rows)
}

fn summarize(run: &Run, rows: &[FrameStats], wall_s: f64) {
    let pen: usize = rows.iter().map(|r| r.penetrations).sum();
    let open: usize = rows.iter().map(|r| r.obstacle_penetrations).sum();
    let mut ms: Vec<f64> = rows.iter().map(|r| r.step_ms).collect();
    ms.sort_by(f64::total_cmp);
    let last = rows.last().cloned().unwrap_or_default();
    println!(
        "{} frames, {} steps in {wall_s:.1} s; step wall time median {:.2} ms (min {:.2}, max {:.2})",
        rows.len(),
        run.step,
        ms.get(ms.len() / 2).copied().unwrap_or(0.0),
        ms.first().copied().unwrap_or(0.0),
        ms.last().copied().unwrap_or(0.0)
    );
    println!(
        "last frame: {} vertex-face + {} edge-edge self contacts, {} + {} + {} cloth-object (VF, FV, EE); penetrations over all frames: {pen} self, {open} cloth-obstacle; tree rebuilds {}",
        last.vertex_face, last.edge_edge, last.object_vf, last.object_fv, last.object_ee, last.rebuilds
    );
}

/// Per-stage GPU times, and the last state's contacts: GPU (`detect`) vs the CPU path.
async fn report(run: &mut Run, device: &wgpu::Device, queue: &wgpu::Queue) -> Res<()> {
    if run.profiled_steps > 0 {
        println!(
            "GPU time per step by stage (timestamps, mean of {} steps):",
            run.profiled_steps
        );
        let total: f64 = run.stage_ms.values().sum();
        for (label, ms) in &run.stage_ms {
            println!(
                "  {label:<28}{:>10.3} ms",
                ms / f64::from(run.profiled_steps)
            );
        }
        println!(
            "  {:<28}{:>10.3} ms",
            "total",
            total / f64::from(run.profiled_steps)
        );
    } else {
        println!("no GPU timestamps on this adapter: per-stage times unavailable");
    }
    let positions = run.positions(device, queue).await?;
    let gpu = run.cloth.detector.detect(device, queue).await?;
    let cpu = run.cpu_contacts(&positions)?;
    let (g, c) = (&gpu.cloth_object, &cpu.cloth_object);
    let same = gpu.vf_keys() == cpu.vf_keys()
        && gpu.ee_keys() == cpu.ee_keys()
        && g.vf_keys() == c.vf_keys()
        && g.fv_keys() == c.fv_keys()
        && g.ee_keys() == c.ee_keys();
    println!(
        "final state: GPU {} vertex-face, {} edge-edge, {} cloth-object; CPU path {} / {} / {}; {}",
        gpu.vertex_face.len(),
        gpu.edge_edge.len(),
        g.vertex_face.len() + g.face_vertex.len() + g.edge_edge.len(),
        cpu.vertex_face.len(),
        cpu.edge_edge.len(),
        c.vertex_face.len() + c.face_vertex.len() + c.edge_edge.len(),
        if same {
            "identical sets"
        } else {
            "the sets differ"
        }
    );
    // Both against the f64 oracle: a resting cloth sits at distance h from what it touches,
    // so contacts inside the rounding band are many, and an adapter that rounds otherwise
    // than the CPU (fused multiply-adds) may take either side of them.
    let obstacle = run
        .cloth
        .obstacle
        .is_some()
        .then(|| run.scene.obstacle_mesh(run.step));
    for (name, found) in [("GPU", &gpu), ("CPU path", &cpu)] {
        let (cmp, band) = against_oracle(run, &positions, obstacle.as_ref(), found);
        println!(
            "{name} against the f64 brute force: {} missing, {} extra, {} inside the band (δ = {band:.1e})",
            cmp.missing.len(),
            cmp.extra.len(),
            cmp.borderline,
        );
        for e in cmp.missing.iter().take(5) {
            println!("  missing {e}");
        }
        for e in cmp.extra.iter().take(5) {
            println!("  extra {e}");
        }
        if !cmp.is_exact() {
            return Err(format!("{name} contacts differ from the f64 brute force").into());
        }
    }
    Ok(())
}

/// `found` (self and cloth–object contacts, in one comparison) against the f64 brute force of
/// the state `positions` (and the obstacle where it stands), with the band.
fn against_oracle(
    run: &Run,
    positions: &[[f32; 3]],
    obstacle: Option<&selvedge::Mesh>,
    found: &selvedge::Contacts,
) -> (Comparison, f64) {
    let cloth = selvedge::Mesh::new(positions.to_vec(), run.scene.mesh.triangles.clone());
    let h = run.scene.h;
    let all: Vec<&selvedge::Mesh> = std::iter::once(&cloth).chain(obstacle).collect();
    let band = validate::band(&all, h);
    let topo =
        selvedge::Topology::new(cloth.num_vertices(), &cloth.triangles).expect("valid cloth");
    let mut oracle = brute_force::contacts(&cloth, &topo, f64::from(h), band);
    // Contacts only: the run's detector reads no triangle pairs.
    oracle.pairs.clear();
    let mut cmp = validate::compare_with_oracle(
        &selvedge::Contacts {
            triangle_pairs: Vec::new(),
            ..found.clone()
        },
        &oracle,
        band,
    );
    if let Some(o) = obstacle {
        let object = validate::compare_cloth_object(
            &found.cloth_object,
            &brute_force::cloth_object(&cloth, &[o], f64::from(h), band),
            band,
        );
        cmp.missing.extend(object.missing);
        cmp.extra.extend(object.extra);
        cmp.borderline += object.borderline;
    }
    (cmp, band)
}
