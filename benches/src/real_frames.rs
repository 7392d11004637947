//! Real frames from public CCD test suites (static proximity at a tenth of their median edge).

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::measure::Reference;
use crate::rows::{ms, RealRow, Report};
use crate::Ctx;
use selvedge_scenes as scene;

/// One frame per scene: the second frame of each t/t+1 pair and the tiny cases are left out.
const KEEP: [&str; 6] = [
    "cloth_ball92.ply",
    "227.ply",
    "3036.ply",
    "326.ply",
    "balls16_18.ply",
    "bunny.ply",
];

/// The `*.ply` files under `dir` (recursively), sorted.
fn ply_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "ply") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

pub(crate) fn run(ctx: &Ctx, report: &mut Report) -> Result<()> {
    let Some(dir) = &ctx.opts.data else {
        return Ok(());
    };
    for path in ply_files(dir)
        .into_iter()
        .filter(|p| KEEP.iter().any(|k| p.ends_with(k)))
    {
        if ctx.over_budget() {
            report
                .notes
                .push("real frames: the rest skipped (time budget spent)".into());
            break;
        }
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        ctx.step(format!("real frame {name}"));
        let mesh = match scene::mesh_io::load_mesh(&path) {
            Ok(m) => m.mesh,
            Err(e) => {
                report.notes.push(format!("{name}: {e}"));
                continue;
            }
        };
        let h = 0.1 * scene::median_edge_length(&mesh);
        let m = match ctx.measure(&mesh, h, Reference::Auto) {
            Ok(m) => m,
            Err(e) => {
                report.notes.push(format!("{name}: {e}"));
                continue;
            }
        };
        report.real.push(RealRow {
            name,
            triangles: mesh.num_triangles(),
            h: h as f64,
            gpu_build_ms: ms(m.gpu.build().median),
            cpu_build_ms: ms(m.cpu.build),
            pairs: m.found.triangle_pairs.len(),
            contacts: m.contacts(),
            accuracy: m.accuracy.clone(),
            frame: m.frame(),
        });
    }
    ctx.done();
    Ok(())
}
