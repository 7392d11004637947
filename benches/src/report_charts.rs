//! The report's SVG charts (plotters): scaling, and speed against accuracy.

use std::path::Path;

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::rows::{Report, ScaleRow};

fn draw_err(e: impl std::fmt::Debug) -> Error {
    Error::Draw(format!("{e:?}"))
}

pub(crate) fn scaling_chart(r: &Report, path: &Path) -> Result<()> {
    let rows = &r.scaling;
    if rows.is_empty() {
        return Ok(());
    }
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let xs: Vec<f64> = rows.iter().map(|x| x.triangles as f64).collect();
    let col = |f: fn(&ScaleRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let series: [(&str, Vec<f64>, RGBColor); 6] = [
        (
            "detect_into() end to end (wall)",
            col(|x| x.frame.detect_wall_ms),
            BLACK,
        ),
        ("GPU build", col(|x| x.gpu_build_ms), BLUE),
        ("GPU refit", col(|x| x.gpu_refit_ms), CYAN),
        (
            "GPU frame (timestamps)",
            col(|x| x.frame.gpu_frame_ms),
            GREEN,
        ),
        ("CPU build", col(|x| x.cpu_build_ms), RED),
        ("CPU frame", col(|x| x.frame.cpu_frame_ms), MAGENTA),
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

pub(crate) fn speed_accuracy_chart(r: &Report, path: &Path) -> Result<()> {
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
        .map(|p| p.recall_swept.min(p.recall.unwrap_or(1.0)))
        .fold(1.0, f64::min)
        .min(0.9)
        - 0.02;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("speed vs accuracy — {} (filled: recall at frame times; hollow: vs sub-steps between frames; brute force: hollow only)", r.adapter.name),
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
                // The brute force has no filled point: it is the truth at the frame times.
                mine.iter()
                    .filter_map(|p| p.recall.map(|r| (p.ms_per_frame, r)))
                    .map(|p| Circle::new(p, 5, color.filled())),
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
