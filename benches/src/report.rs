//! Writes a benchmark [`Report`] as Markdown, JSON and SVG charts (`report_charts`).

use std::fmt::Write as _;
use std::path::Path;

use crate::error::Result;
use crate::report_charts::{scaling_chart, speed_accuracy_chart};
use crate::rows::{Accuracy, FrameFigures, Report};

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

fn acc(a: &Accuracy) -> String {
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

/// "median (min)" of a figure.
fn mm(median: f64, min: f64) -> String {
    format!("{} ({})", f(median), f(min))
}

/// The headline cells: detect wall, its runs and trips, GPU frame, its runs, CPU frame, ratio.
fn lead(x: &FrameFigures) -> String {
    format!(
        "{} | {} | {} | {:.2} | {} | {}×{} | {} ({}) | {:.1}×",
        mm(x.detect_wall_ms, x.detect_wall_min_ms),
        mm(x.detect_fresh_ms, x.detect_fresh_min_ms),
        x.detect_runs,
        x.round_trips,
        mm(x.gpu_frame_ms, x.gpu_frame_min_ms),
        x.gpu_rounds,
        x.gpu_runs / x.gpu_rounds.max(1),
        f(x.cpu_frame_ms),
        x.cpu_frame_runs,
        x.cpu_frame_ms / x.detect_wall_ms.max(1e-9),
    )
}

const LEAD_HEAD: &str = "detect_into() wall, median (min) | detect() new lists, median (min) | detect runs | trips/detect | GPU frame, median (min) | GPU rounds×runs | CPU frame (runs) | CPU frame / detect";

fn header(s: &mut String, r: &Report) {
    let a = &r.adapter;
    let _ = writeln!(s, "# selvedge benchmark — {}\n", a.name);
    let _ = writeln!(
        s,
        "- adapter: **{}** ({}, {}), driver {} {}\n- date: {}\n- GPU times: {}\n- CPU path: rayon, {} threads on the same machine\n- scene: {}\n- sampling: warm-up {}; {} round(s), {} timed runs per measurement{} (fewer above 1M triangles: each row states its counts)",
        a.name,
        a.backend,
        a.device_type,
        a.driver,
        a.driver_info,
        r.date,
        if a.timestamps { "timestamp queries (per compute pass)" } else { "host wall time (no timestamp queries)" },
        r.cpu_threads,
        r.scene,
        r.sampling.warmup,
        r.sampling.rounds,
        r.sampling.runs,
        r.sampling
            .max_s
            .map_or(String::new(), |m| format!(", or as many as fit in {m:.0} s (at least 3)")),
    );
    for n in &r.notes {
        let _ = writeln!(s, "- note: {n}");
    }
    if !r.sections.is_empty() {
        let t: Vec<String> = r
            .sections
            .iter()
            .map(|x| format!("{} {:.1} s", x.section, x.seconds))
            .collect();
        let _ = writeln!(s, "- sections: {}", t.join(", "));
    }
}

/// What a caller pays: end-to-end `detect` beside the GPU frame, every scaling and Newton row.
fn headline(s: &mut String, r: &Report) {
    let _ = writeln!(s, "\n## Headline: what a caller pays per frame\n");
    let _ = writeln!(s, "`detect_into()` end to end on a contacts-only detector (`Config::new(h)`: refit, traverse, narrow phase, canonical order, record copy and readback; one submission and one wait unless trips/detect > 1), refilling one `Contacts` call after call as a per-frame caller does, host wall time of warm calls, beside the GPU time of the same frame from timestamps. Beside it `detect()`, which returns new lists each call (their page faults, and the drop of the last call's, are in its time), interleaved call for call with `detect_into()` (the same runs each). Medians with the minimum in brackets; runs stated per row. All times in ms.\n");
    let _ = writeln!(
        s,
        "| scene | triangles | {LEAD_HEAD} | contacts | accuracy |\n|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---|"
    );
    for x in &r.peer_scenes {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            x.scene,
            x.triangles,
            lead(&x.frame),
            x.vertex_face + x.edge_edge,
            acc(&x.accuracy)
        );
    }
    for x in &r.scaling {
        let _ = writeln!(
            s,
            "| folded cloth | {} | {} | {} | {} |",
            x.triangles,
            lead(&x.frame),
            x.contacts,
            acc(&x.accuracy)
        );
    }
    let _ = writeln!(s, "\nWhere `detect_into()`'s host time goes (`Detector::last_detect_phases`, medians of the same calls): record = recording and submitting the frame and the records' copy; wait = until the GPU has run both and the counters and records are mapped; convert = the mapped records into the caller's lists. Frame wall = the frame alone submitted and waited for (no records copied), so wait − frame wall ≈ the records' copy and mapping. Beside them `detect_view()` (the same frame, its records read in place in the mapped buffers: no conversion; reading them is the caller's), and `detect_view()` reading one word of every record before it drops the view (what a caller that walks them once pays: against convert, reading the mapping against converting it), interleaved call for call with the same calls, median (min). Last, `detect_into()` with its records read back in one submission (`Config::chunked_readback` = None) against the default, which past 256 MiB of records copies them in 8 chunks, each in its own submission, and converts one while the GPU copies the next: the same calls interleaved, median (min), with the one-submission calls' wait and convert. All times in ms.\n");
    let _ = writeln!(
        s,
        "| scene | triangles | contacts | record | wait | convert | frame wall | GPU frame | detect_view() | detect_view() + read | chunks | detect_into() | one submission | its wait | its convert |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    let rows = r
        .peer_scenes
        .iter()
        .map(|x| {
            (
                x.scene.as_str(),
                x.triangles,
                x.vertex_face + x.edge_edge,
                &x.frame,
            )
        })
        .chain(
            r.scaling
                .iter()
                .map(|x| ("folded cloth", x.triangles, x.contacts, &x.frame)),
        );
    for (scene, triangles, contacts, fig) in rows {
        let [record, wait, convert] = fig.detect_phases_ms;
        let _ = writeln!(
            s,
            "| {scene} | {triangles} | {contacts} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f(record),
            f(wait),
            f(convert),
            f(fig.gpu_frame_wall_ms),
            f(fig.gpu_frame_ms),
            mm(fig.detect_view_ms, fig.detect_view_min_ms),
            mm(fig.detect_view_read_ms, fig.detect_view_read_min_ms),
            fig.readback_chunks,
            mm(fig.detect_wall_ms, fig.detect_wall_min_ms),
            mm(fig.detect_whole_ms, fig.detect_whole_min_ms),
            f(fig.detect_whole_phases_ms[1]),
            f(fig.detect_whole_phases_ms[2]),
        );
    }
}

fn newton(s: &mut String, r: &Report) {
    if r.peer_scenes.is_empty() && r.published.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n## The peers' scenes: Newton's two sheets, Warp's pleated cloth\n"
    );
    let _ = writeln!(s, "Newton: two 256 × 256-vertex sheets at 0.01 spacing, 0.006 apart, h = 0.012 (`scene::two_sheets(256, 0.01, 0.006)`, every cell split along its (i, j)–(i+1, j+1) diagonal; the other diagonal gives the same counts), and 1024 copies of the 16 × 16 version a sheet's width apart (`scene::sheet_copies(16, 1024, 0.01, 0.006)`), checked against Newton's counts. Pleated cloth: `scene::pleated_cloth(n, 1)`, an accordion of walls 0.4 cells apart (about 0.8 h), h = half the median edge, checked against the f64 brute force where it fits, else the CPU path (the peer's own pleat generator is not ours: its counts are not comparable one to one). Frame passes are GPU medians (timestamps).\n");
    let _ = writeln!(s, "| scene | triangles | h | {LEAD_HEAD} | refit | traverse | narrow | canonical order | build GPU | vertex-face | edge-edge | peer's counts | GPU = peer | CPU path = peer | accuracy | peer | peer's ms (H100) |\n|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|---|---:|");
    let yes = |b: Option<bool>| match b {
        Some(true) => "yes",
        Some(false) => "**no**",
        None => "–",
    };
    for x in &r.peer_scenes {
        let p = |l: &str| {
            x.passes
                .iter()
                .find(|(n, _)| n == l)
                .map_or(0.0, |(_, t)| *t)
        };
        let check = x
            .check
            .map_or("–".to_string(), |(vf, ee)| format!("{vf} / {ee}"));
        let _ = writeln!(
            s,
            "| {} | {} | {:.5} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            x.scene,
            x.triangles,
            x.h,
            lead(&x.frame),
            f(p("selvedge.refit")),
            f(p("selvedge.traverse")),
            f(p("selvedge.narrow_phase")),
            f(p("selvedge.canonical_order")),
            f(x.gpu_build_ms),
            x.vertex_face,
            x.edge_edge,
            check,
            yes(x.matches_check),
            yes(x.cpu_matches_check),
            acc(&x.accuracy),
            x.peer,
            x.peer_ms.map_or("–".to_string(), f)
        );
    }
    engine_frames(s, r);
    let _ = writeln!(s, "\nPeers' own figures (quoted, not measured here; another card and date — compare with care):\n");
    for p in &r.published {
        let _ = writeln!(s, "- {}: {} — {}, {}", p.what, p.figures, p.card, p.date);
    }
}

/// The peers' scenes' frames without the GPU ordering, beside the ordered ones.
fn engine_frames(s: &mut String, r: &Report) {
    let _ = writeln!(s, "\nThe same scenes without the GPU ordering (`Config::order_on_gpu` off): the engine path's frame, refit + traverse + narrow phase, contacts left in the narrow phase's order, as an engine that reads them on the GPU records it. That is the work the peers' figures time (Newton's detector writes vertex-face and edge-edge contacts into unordered per-element slots; Warp's queries report in traversal order); `detect`'s frame above adds the canonical order. Measured in the same process right after the ordered frame's GPU timing (before the CPU path and the accuracy check, whose seconds of host work idle the GPU and drop its clock), same warm-up and sampling, capacities taken from the ordered detector; the counts are one frame's. GPU ms; the ratio to the peer's time only on an H100, the peers' card.\n");
    let _ = writeln!(s, "| scene | triangles | engine frame GPU, median (min) | GPU rounds×runs | refit | traverse | narrow | frame wall | ordered frame GPU | vertex-face | edge-edge | exact | = ordered counts | peer | peer's ms (H100) | engine frame / peer's |\n|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---|---|---|---:|---:|");
    let yes = |b: bool| if b { "yes" } else { "**no**" };
    // The peers' figures are the H100's: a ratio only where this ran on one (like with like).
    let same_card = r.adapter.name.contains("H100");
    for x in &r.peer_scenes {
        let Some(e) = &x.engine_frame else {
            continue;
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}×{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            x.scene,
            x.triangles,
            mm(e.gpu_frame_ms, e.gpu_frame_min_ms),
            e.gpu_rounds,
            e.gpu_runs / e.gpu_rounds.max(1),
            f(e.refit_ms),
            f(e.traverse_ms),
            f(e.narrow_ms),
            f(e.gpu_frame_wall_ms),
            f(x.frame.gpu_frame_ms),
            e.vertex_face,
            e.edge_edge,
            yes(e.exact),
            yes(e.same_counts),
            x.peer,
            x.peer_ms.map_or("–".to_string(), f),
            x.peer_ms
                .filter(|_| same_card)
                .map_or("–".to_string(), |p| format!("{:.2}", e.gpu_frame_ms / p)),
        );
    }
}

fn paper(s: &mut String, r: &Report) {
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
}

fn scaling(s: &mut String, r: &Report) {
    let _ = writeln!(s, "\n## Scaling\n\n![scaling](scaling.svg)\n");
    let _ = writeln!(s, "GPU frame = refit + traverse + narrow phase + canonical order (timestamps); frame wall = the same frame submitted and waited for, without reading records back.\n");
    let _ = writeln!(s, "| triangles | {LEAD_HEAD} | frame wall | build GPU | build wall | refit GPU | CPU build | bytes/triangle | pairs | contacts | accuracy |");
    let _ = writeln!(
        s,
        "|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for x in &r.scaling {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {:.0} | {} | {} | {} |",
            x.triangles,
            lead(&x.frame),
            f(x.frame.gpu_frame_wall_ms),
            f(x.gpu_build_ms),
            f(x.gpu_build_wall_ms),
            f(x.gpu_refit_ms),
            f(x.cpu_build_ms),
            x.gpu_bytes_per_triangle,
            x.pairs,
            x.contacts,
            acc(&x.accuracy)
        );
    }
    let rounds: Vec<String> = r
        .scaling
        .iter()
        .filter(|x| x.frame.gpu_rounds > 1)
        .map(|x| {
            let m: Vec<String> = x.frame.gpu_round_medians_ms.iter().map(|t| f(*t)).collect();
            format!(
                "{}: [{}] (warm-up {} frames, {:.0} ms, {})",
                x.triangles,
                m.join(", "),
                x.frame.warmup_frames,
                x.frame.warmup_ms,
                if x.frame.warmup_settled {
                    "settled"
                } else {
                    "**not settled**"
                }
            )
        })
        .collect();
    if !rounds.is_empty() {
        let _ = writeln!(
            s,
            "\nGPU frame median per round (ms): {}",
            rounds.join("; ")
        );
    }
}

fn stages(s: &mut String, r: &Report) {
    let _ = writeln!(s, "\n## Per-stage GPU time\n\nBuild stages from a pass-per-stage recording (each stage of each level in its own timed pass, so pass overhead is included); the real build records all levels in one pass (`fused`).\n");
    for st in &r.stages {
        let _ = writeln!(
            s,
            "**{}, {} triangles** — fused build {} ms GPU / {} ms wall ({} dispatches); frame {} ms GPU / {} ms wall ({} dispatches)\n",
            st.scene,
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
        if !st.levels.is_empty() {
            let _ = writeln!(s, "\nPer level of the pass-per-stage build (top level first; each pass's median, GPU ms):\n");
            for (l, v) in &st.levels {
                let each: Vec<String> = v.iter().map(|&t| f(t)).collect();
                let _ = writeln!(s, "- `{l}`: {}", each.join(", "));
            }
        }
        let _ = writeln!(s);
    }
}

fn real(s: &mut String, r: &Report) {
    if r.real.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "## Real frames (public CCD test suites), h = a tenth of the median edge\n"
    );
    let _ = writeln!(s, "| frame | triangles | h | {LEAD_HEAD} | build GPU | CPU build | pairs | contacts | accuracy |\n|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---|");
    for x in &r.real {
        let _ = writeln!(
            s,
            "| {} | {} | {:.5} | {} | {} | {} | {} | {} | {} |",
            x.name,
            x.triangles,
            x.h,
            lead(&x.frame),
            f(x.gpu_build_ms),
            f(x.cpu_build_ms),
            x.pairs,
            x.contacts,
            acc(&x.accuracy)
        );
    }
    let _ = writeln!(s);
}

fn speed_accuracy(s: &mut String, r: &Report) {
    // The chart is drawn only when the section ran (`--sections`): no link to a missing file.
    let chart = if r.speed_accuracy.is_empty() {
        ""
    } else {
        "![speed vs accuracy](speed_accuracy.svg)\n"
    };
    let _ = writeln!(s, "## Speed against accuracy\n\n{chart}");
    let _ = writeln!(s, "Time per frame end to end: GPU = positions upload + `detect_into()` on a contacts-only detector; CPU path = build + frame + host sort; brute force = the f64 oracle. Recall against the f64 brute force at the frame times, and against the contacts present at any sub-step between frames (sub-steps of at most h/2 of vertex travel) (what a discrete method misses by tunneling). Extra = found contacts farther than h + δ. The brute force is the truth at the frame times, so it is not graded there (—, and no filled point in the chart); its swept recall is graded against the sub-steps. The CCD point reports the impacts over the step that ends at each frame (`vertex_face_ccd`, `edge_edge_ccd`): its recall counts the frame's contacts among them, and its extra counts impacts earlier in the step that are gone by the frame time (as a swept test should).\n");
    let _ = writeln!(s, "| scene | method | h | ms/frame (median of frames) | recall | recall (swept) | extra | true contacts |\n|---|---|---:|---:|---:|---:|---:|---:|");
    for p in &r.speed_accuracy {
        let _ = writeln!(
            s,
            "| {} | {} | {:.4} | {} ({}) | {} | {:.4} | {} | {} |",
            p.scene,
            p.method,
            p.h,
            f(p.ms_per_frame),
            p.frames,
            p.recall.map_or("—".into(), |x| format!("{x:.4}")),
            p.recall_swept,
            p.extra.map_or("—".into(), |x| x.to_string()),
            p.true_contacts
        );
    }
    let _ = writeln!(s, "\n## CCD against discrete on one step (h = half edge)\n\nThe same step detected discrete (positions at its start) and with CCD (swept boxes and the `ccd` stage over the step): frame time (GPU timestamps where the adapter has them, else host wall) and `detect()` end to end, medians.\n\n| scene | triangles | step | frame discrete | frame CCD | CCD / discrete | detect discrete | detect CCD | impacts |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for x in &r.ccd {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}{} | {} | {:.2}× | {} | {} | {} |",
            x.scene,
            x.triangles,
            x.step,
            f(x.discrete_frame_ms),
            if x.frame_gpu_timestamps {
                ""
            } else {
                " (wall)"
            },
            f(x.ccd_frame_ms),
            x.ccd_frame_ms / x.discrete_frame_ms.max(1e-9),
            f(x.discrete_detect_ms),
            f(x.ccd_detect_ms),
            x.impacts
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
}

fn peers(s: &mut String, r: &Report) {
    let _ = writeln!(s, "\n## Peer: parry3d `Bvh` (CPU) on the same boxes\n\nBroad phase only (triangle pairs). parry3d: binned build + parallel self-traversal per frame (median of 4). selvedge CPU: build + refit + traverse. selvedge GPU: refit + traverse per frame, and with a rebuild.\n");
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
}

pub fn markdown(r: &Report) -> String {
    let mut s = String::new();
    header(&mut s, r);
    headline(&mut s, r);
    newton(&mut s, r);
    paper(&mut s, r);
    scaling(&mut s, r);
    stages(&mut s, r);
    real(&mut s, r);
    speed_accuracy(&mut s, r);
    peers(&mut s, r);
    s
}
