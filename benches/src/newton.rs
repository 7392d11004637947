//! Newton's two-sheet scenes (Newton 1.8's `TriMeshCollisionDetector` benchmark): two
//! 256 × 256-vertex sheets at 0.01 spacing, 0.006 apart, h = 0.012 (260,100 triangles), and
//! 1024 copies of the 16 × 16 version side by side (921,600 triangles). Each row: the GPU
//! frame per pass, end-to-end `detect`, the CPU path, and the counts against Newton's.

use crate::error::Result;
use crate::measure::Reference;
use crate::rows::{ms, NewtonRow, Published, Report};
use crate::Ctx;
use selvedge::Mesh;
use selvedge_scenes as scene;

/// Cell size, gap between the sheets and h of Newton's scenes.
pub const SPACING: f32 = 0.01;
pub const GAP: f32 = 0.006;
pub const H: f32 = 0.012;
/// Newton's counts (vertex-face, edge-edge) on the 260,100-triangle scene; selvedge's CPU path
/// finds the same with either diagonal.
pub const CHECK_260K: (usize, usize) = (4_409_460, 11_459_969);
/// Newton's counts on the 1024 copies (NVIDIA H100).
pub const CHECK_COPIES: (usize, usize) = (14_929_920, 37_815_296);

/// The figures Newton and Warp published for these scenes (not measured here).
pub fn published() -> Vec<Published> {
    vec![
        Published {
            what: "Newton 1.8 TriMeshCollisionDetector (vertex-triangle + edge-edge)".into(),
            card: "NVIDIA H100".into(),
            date: "2026-12-15".into(),
            figures: "5.88 ms per detection (260,100 triangles), 17.9 ms (921,600 triangles)"
                .into(),
        },
        Published {
            what: "Warp 1.19 LBVH build".into(),
            card: "card not stated with these figures".into(),
            date: "quoted beside Newton's H100 figures of 2026-12-15".into(),
            figures: "0.51 ms (250k), 1.04 ms (1M), 0.28 ms (36k)".into(),
        },
    ]
}

/// One of Newton's scenes.
pub(crate) struct Scene {
    pub name: &'static str,
    pub make: fn() -> Mesh,
    pub check: (usize, usize),
    /// Newton's time per detection (H100).
    pub newton_ms: f64,
}

fn two_sheets() -> Mesh {
    scene::two_sheets(256, SPACING, GAP)
}

fn copies() -> Mesh {
    scene::sheet_copies(16, 1024, SPACING, GAP)
}

/// Both scenes on a hardware adapter; on a software one the 260k scene only (the copies' 52 M
/// contacts take minutes there); none in quick mode.
pub(crate) fn scenes(ctx: &Ctx) -> Vec<Scene> {
    let all = [
        Scene {
            name: "two sheets, 256 x 256 each",
            make: two_sheets,
            check: CHECK_260K,
            newton_ms: 5.88,
        },
        Scene {
            name: "1024 copies of two 16 x 16 sheets",
            make: copies,
            check: CHECK_COPIES,
            newton_ms: 17.9,
        },
    ];
    let keep = match (ctx.opts.quick, ctx.software) {
        (true, _) => 0,
        (false, true) => 1,
        (false, false) => 2,
    };
    all.into_iter().take(keep).collect()
}

pub(crate) fn run(ctx: &Ctx, report: &mut Report) -> Result<()> {
    if ctx.opts.quick {
        report
            .notes
            .push("Newton's scenes: skipped in quick mode (16 M contacts and more)".into());
    } else if ctx.software {
        report.notes.push(
            "Newton's scenes: the 921,600-triangle copies skipped on a software adapter".into(),
        );
    }
    for s in scenes(ctx) {
        if ctx.over_budget() {
            report
                .notes
                .push(format!("Newton: {} skipped (time budget spent)", s.name));
            continue;
        }
        ctx.step(format!("Newton: {}", s.name));
        let mesh = (s.make)();
        let m =
            match ctx.measure(&mesh, H, Reference::CpuPath) {
                Ok(m) => m,
                Err(e) => {
                    // The GPU can't hold it (lavapipe binds 128 MiB at most): the CPU path's
                    // counts still check the scene.
                    let cpu = ctx.time_cpu(&mesh, H);
                    let c = &cpu.contacts;
                    let got = (c.vertex_face.len(), c.edge_edge.len());
                    report.notes.push(format!(
                    "Newton: {} ({} triangles) skipped on the GPU: {e}. CPU path: {} vertex-face, \
                     {} edge-edge ({} Newton's {} / {}), frame {:.1} ms (median of {})",
                    s.name,
                    mesh.num_triangles(),
                    got.0,
                    got.1,
                    if got == s.check { "equal to" } else { "NOT equal to" },
                    s.check.0,
                    s.check.1,
                    ms(cpu.frame.median),
                    cpu.frame.runs
                ));
                    ctx.done();
                    continue;
                }
            };
        let count = |c: &selvedge::Contacts| (c.vertex_face.len(), c.edge_edge.len());
        let (vf, ee) = count(&m.found);
        let frame_passes = [
            "selvedge.refit",
            "selvedge.traverse",
            "selvedge.narrow_phase",
            "selvedge.canonical_order",
        ];
        report.newton.push(NewtonRow {
            scene: s.name.into(),
            triangles: mesh.num_triangles(),
            h: H as f64,
            gpu_build_ms: ms(m.gpu.build().median),
            passes: frame_passes
                .iter()
                .map(|l| (l.to_string(), ms(m.gpu.pass(l))))
                .collect(),
            vertex_face: vf,
            edge_edge: ee,
            check_vertex_face: s.check.0,
            check_edge_edge: s.check.1,
            matches_check: (vf, ee) == s.check,
            cpu_matches_check: count(&m.cpu.contacts) == s.check,
            accuracy: m.accuracy.clone(),
            newton_ms: s.newton_ms,
            frame: m.frame(),
        });
        ctx.done();
    }
    Ok(())
}
