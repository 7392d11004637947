//! An engine's per-frame use of selvedge: positions live in the engine's own interleaved vertex
//! buffer, every frame is recorded into the engine's encoder, two frames stay in flight, the
//! counters come back without stalling the device, outputs grow on overflow (and the engine
//! learns, through the generation number, that its bind groups over them are stale), and the
//! rebuild policy runs from the same counters. Contacts stay on the GPU; at the end one
//! `detect` reads them and the CPU path checks them.
//!
//! `cargo run --release --example engine_frame [-- ADAPTER_SUBSTRING]`

use std::collections::VecDeque;
use std::sync::Arc;

use selvedge::{
    gpu, Config, Detector, FrameId, PassMode, Pipelines, StageSet, Topology, VertexBuffer,
};
use selvedge_scenes::{median_edge_length, Animation, Crumpling};
use wgpu::util::DeviceExt;

/// The engine's vertex: position, then a normal selvedge never reads.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct EngineVertex {
    position: [f32; 3],
    normal: [f32; 3],
}

const FRAMES: u32 = 40;
const IN_FLIGHT: usize = 2;

fn vertices(positions: &[[f32; 3]]) -> Vec<EngineVertex> {
    positions
        .iter()
        .map(|&position| EngineVertex {
            position,
            normal: [0.0, 0.0, 1.0],
        })
        .collect()
}

fn main() -> selvedge::Result<()> {
    pollster::block_on(run(std::env::args().nth(1)))
}

async fn run(adapter: Option<String>) -> selvedge::Result<()> {
    let adapter = gpu::select_adapter(adapter.as_deref()).await?;
    println!("adapter: {}", gpu::describe(&adapter.get_info()));
    let (device, queue) = gpu::request_device(&adapter, gpu::LimitsChoice::Default).await?;
    // Self-collision only: the CCD and cloth–object stages are not compiled.
    let pipelines = Arc::new(Pipelines::with(&device, StageSet::SELF_ONLY).await?);

    let anim = Crumpling::new(4_000, FRAMES, 7);
    let mesh = anim.mesh().clone();
    let h = 0.5 * median_edge_length(&mesh);
    let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("engine.vertices"),
        contents: bytemuck::cast_slice(&vertices(&mesh.positions)),
        usage: wgpu::BufferUsages::VERTEX
            | wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST,
    });
    let layout = VertexBuffer {
        buffer: &vertex_buffer,
        offset_bytes: 0,
        stride_bytes: std::mem::size_of::<EngineVertex>() as u64,
        num_vertices: mesh.num_vertices(),
    };
    // Small starting capacities, so the run shows a grow.
    let config = Config {
        capacities: Some(selvedge::Capacities {
            pairs: 1_000,
            vertex_face: 100,
            edge_edge: 100,
            ..Default::default()
        }),
        ..Config::new(h)
    };
    let mut det =
        Detector::with_vertex_buffer(&device, &queue, pipelines, layout, &mesh.triangles, config)?;
    let mut generation = det.generation();
    let mut in_flight: VecDeque<FrameId> = VecDeque::new();
    let mut positions = Vec::new();
    for f in 0..FRAMES {
        // The engine moves its cloth (here: a crumpling animation uploaded into its own buffer).
        anim.positions(f, &mut positions);
        queue.write_buffer(
            &vertex_buffer,
            0,
            bytemuck::cast_slice(&vertices(&positions)),
        );
        let mut encoder = device.create_command_encoder(&Default::default());
        if det.needs_build() {
            det.record_build(&mut encoder, PassMode::Fused, None);
        }
        let frame = det.record_frame(&mut encoder, None);
        // ... the engine's own passes would read det.outputs() here, in the same encoder ...
        queue.submit([encoder.finish()]);
        det.map_counts(frame);
        in_flight.push_back(frame);
        // Keep IN_FLIGHT frames on the GPU; take whatever counters have arrived.
        while let Some(&oldest) = in_flight.front() {
            let counts = if in_flight.len() > IN_FLIGHT {
                Some(det.wait_counts(&device, oldest).await?)
            } else {
                det.try_counts(&device, oldest)?
            };
            let Some(c) = counts else { break };
            in_flight.pop_front();
            if c.overflowed() {
                // Grow for the next frames; this frame's results were incomplete.
                det.grow(&device, &queue, &c)?;
            } else if det.observe_visits(c.visits()) {
                println!("frame {}: tree stale, rebuilding", oldest.0);
            }
            println!(
                "frame {:>3}: {:>6} pairs {:>5} VF {:>5} EE{}",
                oldest.0,
                c.pairs,
                c.vertex_face,
                c.edge_edge,
                if c.overflowed() {
                    " (overflowed: grown)"
                } else {
                    ""
                }
            );
        }
        if det.generation() != generation {
            generation = det.generation();
            println!("outputs replaced (generation {generation}): remake bind groups over them");
        }
    }
    for frame in in_flight {
        det.wait_counts(&device, frame).await?;
    }
    // One last frame read back in full, checked against the CPU path.
    let found = det.detect(&device, &queue).await?;
    let topo = Topology::new(mesh.num_vertices(), &mesh.triangles)?;
    let mut cpu = selvedge::cpu::CpuPipeline::new(&topo, &positions, true);
    let raw = cpu.frame(&topo, &positions, h)?;
    let expected = raw.into_contacts();
    let same = found.vf_keys() == expected.vf_keys() && found.ee_keys() == expected.ee_keys();
    println!(
        "last frame: {} VF, {} EE; CPU path {} VF, {} EE; rebuilds {}; same: {same}",
        found.vertex_face.len(),
        found.edge_edge.len(),
        expected.vertex_face.len(),
        expected.edge_edge.len(),
        det.rebuilds_requested(),
    );
    if !same {
        eprintln!("GPU and CPU path disagree");
        std::process::exit(1);
    }
    Ok(())
}
