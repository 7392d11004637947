//! Writes a benchmark [`Report`] as Markdown, JSON and SVG charts (plotters).

use std::fmt::Write as _;
use std::path::Path;

use plotters::prelude::*;

use super::Report;
use crate::error::{Error, Result};

/// `report.md`, `report.json`, `scaling.svg`, `speed_accuracy.svg` into `dir`.
///
/// # Errors
/// I/O and drawing errors.
pub fn write(report: &Report, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(
        dir.join("report.json"),
        serde_json::to_string_pretty(report)?,
    )?;
    std::fs::write(dir.join("report.md"), markdown(report))?;
    scaling_chart(report, &dir.join("scaling.svg"))?;
    speed_accuracy_chart(report, &dir.join("speed_accuracy.svg"))?;
    Ok(())
}

fn f(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x < 0.01 {
        format!("{x:.4}")
    } else if x < 10.0 {
        format!("{x:.3}")
    } else {
        format!("{x:.1}")
    }
}

fn acc(a: &super::Accuracy) -> String {
    if a.missing == 0 && a.extra == 0 {
        format!(
            "exact vs {} ({} borderline, δ={:.1e})",
            a.against, a.borderline, a.band
        )
    } else {
        format!(
            "**{} missing, {} extra** vs {}",
            a.missing, a.extra, a.against
        )
    }
}

pub fn markdown(r: &Report) -> String {
    let mut s = String::new();
    let a = &r.adapter;
    let _ = writeln!(s, "# selvedge benchmark — {}\n", a.name);
    let _ = writeln!(
        s,
        "- adapter: **{}** ({}, {}), driver {} {}\n- date: {}\n- GPU times: {}\n- CPU path: rayon, {} threads on the same machine\n- scene: {}\n- medians of {} runs after warm-up",
        a.name,
        a.backend,
        a.device_type,
        a.driver,
        a.driver_info,
        r.date,
        if a.timestamps { "timestamp queries (per compute pass)" } else { "host wall time (no timestamp queries)" },
        r.cpu_threads,
        r.scene,
        r.runs
    );
    for n in &r.notes {
        let _ = writeln!(s, "- note: {n}");
    }
    let _ = writeln!(
        s,
        "\n## The paper's Tables 1–3 (build, refit, traversal), GPU vs CPU path\n"
    );
    let _ = writeln!(s, "The paper's numbers are another card and year (GTX 1080 Ti, i7-7700K, 2024), shown for reference only.\n");
    let _ = writeln!(s, "| triangles | build GPU | build CPU | refit GPU | refit CPU | traverse GPU | traverse CPU | narrow GPU | narrow CPU | paper build GPU/CPU | paper refit GPU/CPU | paper traversal GPU/CPU | accuracy |");
    let _ = writeln!(
        s,
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|---|"
    );
    for p in &r.paper {
        let m = p.paper_ms;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} / {} | {} / {} | {} |",
            p.triangles,
            f(p.gpu_build_ms),
            f(p.cpu_build_ms),
            f(p.gpu_refit_ms),
            f(p.cpu_refit_ms),
            f(p.gpu_traverse_ms),
            f(p.cpu_traverse_ms),
            f(p.gpu_narrow_ms),
            f(p.cpu_narrow_ms),
            f(m[0]),
            f(m[1]),
            f(m[2]),
            f(m[3]),
            f(m[4]),
            f(m[5]),
            acc(&p.accuracy)
        );
    }
    let _ = writeln!(
        s,
        "\nAll times in ms. Fingerprints of the contact sets (equal across runs and adapters when the sets are):\n"
    );
    for p in &r.paper {
        let _ = writeln!(
            s,
            "- {} triangles: GPU `{}`, CPU path `{}`",
            p.triangles, p.fingerprint_gpu, p.fingerprint_cpu
        );
    }
    let _ = writeln!(s, "\n## Scaling\n\n![scaling](scaling.svg)\n");
    let _ = writeln!(s, "| triangles | build GPU | build wall | refit GPU | frame GPU (refit+traverse+narrow) | frame wall | CPU build | CPU frame | GPU/CPU frame | bytes/triangle | pairs | contacts | accuracy |");
    let _ = writeln!(
        s,
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for x in &r.scaling {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.1}× | {:.0} | {} | {} | {} |",
            x.triangles,
            f(x.gpu_build_ms),
            f(x.gpu_build_wall_ms),
            f(x.gpu_refit_ms),
            f(x.gpu_frame_ms),
            f(x.gpu_frame_wall_ms),
            f(x.cpu_build_ms),
            f(x.cpu_frame_ms),
            x.cpu_frame_ms / x.gpu_frame_ms.max(1e-9),
            x.gpu_bytes_per_triangle,
            x.pairs,
            x.contacts,
            acc(&x.accuracy)
        );
    }
    let _ = writeln!(s, "\n## Per-stage GPU time\n\nBuild stages from a pass-per-stage recording (each stage of each level in its own timed pass, so pass overhead is included); the real build records all levels in one pass (`fused`).\n");
    for st in &r.stages {
        let _ = writeln!(
            s,
            "**{} triangles** — fused build {} ms GPU / {} ms wall ({} dispatches); frame {} ms GPU / {} ms wall ({} dispatches)\n",
            st.triangles,
            f(st.build_fused_gpu_ms),
            f(st.build_fused_wall_ms),
            st.build_dispatches,
            f(st.frame_gpu_ms),
            f(st.frame_wall_ms),
            st.frame_dispatches
        );
        let pl = &st.per_level;
        let _ = writeln!(
            s,
            "One dispatch per level and stage instead (`Schedule::PER_LEVEL`, same run): build {} ms ({} dispatches), refit {} ms, frame {} ms ({} dispatches); contacts {}.\n",
            f(pl.build_gpu_ms),
            pl.build_dispatches,
            f(pl.refit_gpu_ms),
            f(pl.frame_gpu_ms),
            pl.frame_dispatches,
            if pl.same_contacts { "identical" } else { "DIFFER" }
        );
        let _ = writeln!(s, "| pass | GPU ms |\n|---|---:|");
        for (l, t) in &st.passes {
            let _ = writeln!(s, "| `{l}` | {} |", f(*t));
        }
        let _ = writeln!(s);
    }
    if !r.real.is_empty() {
        let _ = writeln!(
            s,
            "## Real frames (public CCD test suites), h = a tenth of the median edge\n"
        );
        let _ = writeln!(s, "| frame | triangles | h | build GPU | frame GPU | frame wall | CPU build | CPU frame | GPU/CPU frame | pairs | contacts | accuracy |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
        for x in &r.real {
            let _ = writeln!(
                s,
                "| {} | {} | {:.5} | {} | {} | {} | {} | {} | {:.1}× | {} | {} | {} |",
                x.name,
                x.triangles,
                x.h,
                f(x.gpu_build_ms),
                f(x.gpu_frame_ms),
                f(x.gpu_frame_wall_ms),
                f(x.cpu_build_ms),
                f(x.cpu_frame_ms),
                x.cpu_frame_ms / x.gpu_frame_ms.max(1e-9),
                x.pairs,
                x.contacts,
                acc(&x.accuracy)
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "## Speed against accuracy\n\n![speed vs accuracy](speed_accuracy.svg)\n"
    );
    let _ = writeln!(s, "Recall against the f64 brute force at the frame times, and against the contacts present at any sub-step between frames (sub-steps of at most h/2 of vertex travel) (what a discrete method misses by tunneling). Extra = found contacts farther than h + δ.\n");
    let _ = writeln!(s, "| scene | method | h | ms/frame | recall | recall (swept) | extra | true contacts |\n|---|---|---:|---:|---:|---:|---:|---:|");
    for p in &r.speed_accuracy {
        let _ = writeln!(
            s,
            "| {} | {} | {:.4} | {} | {:.4} | {:.4} | {} | {} |",
            p.scene,
            p.method,
            p.h,
            f(p.ms_per_frame),
            p.recall,
            p.recall_swept,
            p.extra,
            p.true_contacts
        );
    }
    let _ = writeln!(s, "\n## Refit-only vs rebuild over frames of motion (h = half edge)\n\n| scene | frame | pairs refit | pairs rebuild | ms refit | ms rebuild | box area refit / rebuild |\n|---|---:|---:|---:|---:|---:|---:|");
    for x in &r.stale {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.2} |",
            x.scene,
            x.frame,
            x.refit_pairs,
            x.rebuild_pairs,
            f(x.refit_ms),
            f(x.rebuild_ms),
            x.refit_box_area / x.rebuild_box_area.max(1e-30)
        );
    }
    let _ = writeln!(s, "\n## Peer: parry3d `Bvh` (CPU) on the same boxes\n\nBroad phase only (triangle pairs). parry3d: binned build + parallel self-traversal per frame. selvedge CPU: build + refit + traverse. selvedge GPU: refit + traverse per frame, and with a rebuild.\n");
    let _ = writeln!(s, "| triangles | parry3d | selvedge CPU | selvedge GPU (refit) | selvedge GPU (rebuild) | parry / GPU refit | parry / GPU rebuild | same pairs | pairs |\n|---:|---:|---:|---:|---:|---:|---:|---|---:|");
    for p in &r.peers {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.1}× | {:.1}× | {} | {} |",
            p.triangles,
            f(p.parry_ms),
            f(p.cpu_ms),
            f(p.gpu_ms),
            f(p.gpu_rebuild_ms),
            p.parry_ms / p.gpu_ms.max(1e-9),
            p.parry_ms / p.gpu_rebuild_ms.max(1e-9),
            p.same_pairs,
            p.pairs
        );
    }
    s
}

fn draw_err(e: impl std::fmt::Debug) -> Error {
    Error::Draw(format!("{e:?}"))
}

fn scaling_chart(r: &Report, path: &Path) -> Result<()> {
    let rows = &r.scaling;
    if rows.is_empty() {
        return Ok(());
    }
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let xs: Vec<f64> = rows.iter().map(|x| x.triangles as f64).collect();
    let col = |f: fn(&super::ScaleRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let series: [(&str, Vec<f64>, RGBColor); 5] = [
        ("GPU build", col(|x| x.gpu_build_ms), BLUE),
        ("GPU refit", col(|x| x.gpu_refit_ms), CYAN),
        ("GPU frame (detect)", col(|x| x.gpu_frame_ms), GREEN),
        ("CPU build", col(|x| x.cpu_build_ms), RED),
        ("CPU frame", col(|x| x.cpu_frame_ms), MAGENTA),
    ];
    let all: Vec<f64> = series
        .iter()
        .flat_map(|s| s.1.iter().copied())
        .filter(|v| *v > 0.0)
        .collect();
    let (lo, hi) = (
        all.iter().cloned().fold(f64::MAX, f64::min) * 0.5,
        all.iter().cloned().fold(0.0, f64::max) * 2.0,
    );
    let (x0, x1) = (xs[0] * 0.8, xs[xs.len() - 1] * 1.25);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("selvedge scaling — {} ({})", r.adapter.name, r.date),
            ("sans-serif", 18),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((x0..x1).log_scale(), (lo.max(1e-4)..hi).log_scale())
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("triangles")
        .y_desc("ms (median)")
        .draw()
        .map_err(draw_err)?;
    for (name, ys, color) in series {
        let pts: Vec<(f64, f64)> = xs.iter().copied().zip(ys).filter(|p| p.1 > 0.0).collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
            .map_err(draw_err)?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        chart
            .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))
            .map_err(draw_err)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

fn speed_accuracy_chart(r: &Report, path: &Path) -> Result<()> {
    let pts = &r.speed_accuracy;
    if pts.is_empty() {
        return Ok(());
    }
    let root = SVGBackend::new(path, (1000, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let t_lo = pts
        .iter()
        .map(|p| p.ms_per_frame)
        .fold(f64::MAX, f64::min)
        .max(1e-3)
        * 0.5;
    let t_hi = pts.iter().map(|p| p.ms_per_frame).fold(0.0, f64::max) * 2.0;
    let r_lo = pts
        .iter()
        .map(|p| p.recall_swept.min(p.recall))
        .fold(1.0, f64::min)
        .min(0.9)
        - 0.02;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("speed vs accuracy — {} (filled: recall at frame times; hollow: vs sub-steps between frames)", r.adapter.name),
            ("sans-serif", 16),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((t_lo..t_hi).log_scale(), r_lo..1.01)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("time per frame (ms, median)")
        .y_desc("recall vs f64 brute force")
        .draw()
        .map_err(draw_err)?;
    let methods: Vec<String> = {
        let mut m: Vec<String> = pts.iter().map(|p| p.method.clone()).collect();
        m.dedup();
        m.sort();
        m.dedup();
        m
    };
    for (i, m) in methods.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let mine: Vec<_> = pts.iter().filter(|p| &p.method == m).collect();
        chart
            .draw_series(
                mine.iter()
                    .map(|p| Circle::new((p.ms_per_frame, p.recall), 5, color.filled())),
            )
            .map_err(draw_err)?
            .label(m.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
        chart
            .draw_series(mine.iter().map(|p| {
                TriangleMarker::new(
                    (p.ms_per_frame, p.recall_swept),
                    6,
                    ShapeStyle {
                        color,
                        filled: false,
                        stroke_width: 2,
                    },
                )
            }))
            .map_err(draw_err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}
