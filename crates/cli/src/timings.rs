//! `selvedge timings`: the detector's per-stage timings on a 36k folded cloth, GPU (fused and
//! pass-per-stage) against the CPU path.

use std::time::{Duration, Instant};

use selvedge::gpu;
use selvedge::{Config, Detector, PassMode, Pipelines, StageSet, Topology};
use selvedge_bench::timing::{self, CpuSampling, CpuTimes, GpuTimes, Sampling};
use selvedge_scenes as scene;

use crate::{counts, ms, phases, round_medians, stat, Res};

pub async fn run(filter: Option<&str>) -> Res<()> {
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
    let (all, lean) = compile_times(&device).await?;
    println!(
        "pipelines compiled (median of {COMPILES}, alternating): every stage {}, StageSet::SELF_ONLY {}",
        ms(all).trim_start(),
        ms(lean).trim_start()
    );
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
        "\nend to end, what a caller pays per frame:\n  detect_into() wall (contacts only): {}, {:.2} round trips per call\n  detect_into() by phase (medians):   {} ({} readback chunks)\n  detect_into() in one submission:    {}\n    by phase (medians):               {}\n  detect() wall (new lists):          {}\n  detect_view() wall (in place):      {}\n  detect_view() + reading every rec.: {}\n  GPU frame (timestamps):             {}\n  CPU path frame:                     {}",
        stat(&detect.wall),
        detect.round_trips,
        phases(&detect.phases),
        detect.readback_chunks,
        stat(&detect.whole),
        phases(&detect.whole_phases),
        stat(&detect.fresh),
        stat(&detect.view),
        stat(&detect.view_read),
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

const COMPILES: usize = 5;

/// Pipeline creation, every stage against self-collision only, alternating so that both meet
/// the driver's shader cache alike.
async fn compile_times(device: &wgpu::Device) -> Res<(Duration, Duration)> {
    let (mut all, mut lean) = (Vec::new(), Vec::new());
    for _ in 0..COMPILES {
        for (stages, times) in [(StageSet::ALL, &mut all), (StageSet::SELF_ONLY, &mut lean)] {
            let t = Instant::now();
            Pipelines::with(device, stages).await?;
            times.push(t.elapsed());
        }
    }
    Ok((timing::median(all), timing::median(lean)))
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
