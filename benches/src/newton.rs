//! The peers' scenes. Newton's two-sheet scenes (Newton 1.8's `TriMeshCollisionDetector`
//! benchmark): two 256 × 256-vertex sheets at 0.01 spacing, 0.006 apart, h = 0.012 (260,100
//! triangles), and 1024 copies of the 16 × 16 version side by side (921,600 triangles), checked
//! against Newton's counts; and the pleated cloth of the Warp comparison at 36k, 250k and 1M
//! triangles, h = half the median edge, checked against the f64 brute force or the CPU path.
//! Each row: the GPU frame per pass, end-to-end `detect`, the CPU path, and the counts.

use crate::error::Result;
use crate::measure::Reference;
use crate::rows::{ms, PeerSceneRow, Published, Report};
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
            card: "NVIDIA H100".into(),
            date: "2026-12-15".into(),
            figures: "0.51 ms (250k pleat), 1.04 ms (~1M), 0.28 ms (~36k)".into(),
        },
        Published {
            what: "Warp 1.19 BVH refit + vertex-face + edge-edge queries, pleated cloth, h = half edge"
                .into(),
            card: "NVIDIA H100".into(),
            date: "2026-12-15".into(),
            figures: "0.93 ms (35,912 triangles: 124,395 VF, 360,425 EE), 2.10 ms (249,924 \
                      triangles: 909k VF, 2.65M EE)"
                .into(),
        },
    ]
}

/// One of the peers' scenes.
pub(crate) struct Scene {
    pub name: &'static str,
    pub make: fn() -> Mesh,
    /// The thickness for the mesh.
    pub h: fn(&Mesh) -> f32,
    /// The peer's counts (vertex-face, edge-edge) where it published them.
    pub check: Option<(usize, usize)>,
    /// The peer and its time per detection (NVIDIA H100, see `published`).
    pub peer: &'static str,
    pub peer_ms: Option<f64>,
}

fn newton_h(_: &Mesh) -> f32 {
    H
}

fn half_edge(mesh: &Mesh) -> f32 {
    0.5 * scene::median_edge_length(mesh)
}

fn two_sheets() -> Mesh {
    scene::two_sheets(256, SPACING, GAP)
}

fn copies() -> Mesh {
    scene::sheet_copies(16, 1024, SPACING, GAP)
}

fn pleat_36k() -> Mesh {
    scene::pleated_cloth(36_000, 1)
}

fn pleat_250k() -> Mesh {
    scene::pleated_cloth(250_000, 1)
}

fn pleat_1m() -> Mesh {
    scene::pleated_cloth(1_000_000, 1)
}

/// Every scene on a hardware adapter; on a software one the 260k sheets and the 36k pleat (the
/// copies' 52 M contacts and the larger pleats take minutes there); none in quick mode.
pub(crate) fn scenes(ctx: &Ctx) -> Vec<Scene> {
    let newton = |name, make, check, ms| Scene {
        name,
        make,
        h: newton_h,
        check: Some(check),
        peer: "Newton",
        peer_ms: Some(ms),
    };
    let pleat = |name, make, ms| Scene {
        name,
        make,
        h: half_edge,
        check: None,
        peer: "Warp BVH",
        peer_ms: ms,
    };
    let all = [
        newton("two sheets, 256 x 256 each", two_sheets, CHECK_260K, 5.88),
        pleat("pleated cloth 36k", pleat_36k, Some(0.93)),
        newton(
            "1024 copies of two 16 x 16 sheets",
            copies,
            CHECK_COPIES,
            17.9,
        ),
        pleat("pleated cloth 250k", pleat_250k, Some(2.10)),
        pleat("pleated cloth 1M", pleat_1m, None),
    ];
    let keep = match (ctx.opts.quick, ctx.software) {
        (true, _) => 0,
        (false, true) => 2,
        (false, false) => all.len(),
    };
    all.into_iter().take(keep).collect()
}

pub(crate) fn run(ctx: &Ctx, report: &mut Report) -> Result<()> {
    if ctx.opts.quick {
        report
            .notes
            .push("Peers' scenes: skipped in quick mode (16 M contacts and more)".into());
    } else if ctx.software {
        report.notes.push(
            "Peers' scenes: the 921,600-triangle copies and the 250k and 1M pleats skipped on a \
             software adapter"
                .into(),
        );
    }
    for s in scenes(ctx) {
        if ctx.over_budget() {
            report.notes.push(format!(
                "Peers' scenes: {} skipped (time budget spent)",
                s.name
            ));
            continue;
        }
        ctx.step(format!("Peers' scenes: {}", s.name));
        let mesh = (s.make)();
        let h = (s.h)(&mesh);
        // Newton's counts check its scenes; the pleats take the brute force where it fits.
        let reference = match s.check {
            Some(_) => Reference::CpuPath,
            None => Reference::Auto,
        };
        let g = match ctx.measure_gpu(&mesh, h) {
            Ok(g) => g,
            Err(e) => {
                // The GPU can't hold it (lavapipe binds 128 MiB at most): the CPU path's
                // counts still check the scene.
                let cpu = ctx.time_cpu(&mesh, h);
                let c = &cpu.contacts;
                let got = (c.vertex_face.len(), c.edge_edge.len());
                let check = match s.check {
                    Some(want) => format!(
                        " ({} {}'s {} / {})",
                        if got == want {
                            "equal to"
                        } else {
                            "NOT equal to"
                        },
                        s.peer,
                        want.0,
                        want.1
                    ),
                    None => String::new(),
                };
                report.notes.push(format!(
                    "Peers' scenes: {} ({} triangles) skipped on the GPU: {e}. CPU path: {} \
                     vertex-face, {} edge-edge{check}, frame {:.1} ms (median of {})",
                    s.name,
                    mesh.num_triangles(),
                    got.0,
                    got.1,
                    ms(cpu.frame.median),
                    cpu.frame.runs
                ));
                ctx.done();
                continue;
            }
        };
        // The unordered frame while the clock is up, then the host half. A second detector of
        // the scene's size may not fit where the first did: a note, not the end of the bench.
        let engine_frame = match crate::engine_frame::measure(ctx, &mesh, h, &g) {
            Ok(e) => Some(e),
            Err(e) => {
                report.notes.push(format!(
                    "Peers' scenes: {} without the GPU ordering not measured: {e}",
                    s.name
                ));
                None
            }
        };
        let mut m = ctx.finish(&mesh, h, g, reference);
        let count = |c: &selvedge::Contacts| (c.vertex_face.len(), c.edge_edge.len());
        let (vf, ee) = count(&m.found);
        let frame_passes = [
            "selvedge.refit",
            "selvedge.traverse",
            "selvedge.narrow_phase",
            "selvedge.canonical_order",
        ];
        report.peer_scenes.push(PeerSceneRow {
            scene: s.name.into(),
            triangles: mesh.num_triangles(),
            h: h as f64,
            gpu_build_ms: ms(m.gpu.build().median),
            passes: frame_passes
                .iter()
                .map(|l| (l.to_string(), ms(m.gpu.pass(l))))
                .collect(),
            vertex_face: vf,
            edge_edge: ee,
            check: s.check,
            matches_check: s.check.map(|c| (vf, ee) == c),
            cpu_matches_check: s.check.map(|c| count(&m.cpu.contacts) == c),
            accuracy: m.accuracy.clone(),
            peer: s.peer.into(),
            peer_ms: s.peer_ms,
            frame: m.frame(),
            engine_frame,
        });
        // The dense scenes' per-stage and per-level profile, beside the folded cloth's.
        report
            .stages
            .push(crate::scaling::stage_row(ctx, s.name, &mesh, h, &mut m)?);
        ctx.done();
    }
    Ok(())
}
