//! The path an engine takes: contacts only by default, ordered on the GPU, frames in flight
//! with counters read without stalling, explicit growth with a generation number, and typed
//! errors at WebGPU's default limits. (The rebuild policy from recorded frames:
//! tests/gpu.rs `rebuild_policy_for_callers_who_record_frames`.)

mod common;

use common::*;
use selvedge::low_level::types::{FLAG_WRAPPED, NONE};
use selvedge::{Capacities, Config, Counts, Error, OverflowPolicy, PassMode};
use selvedge_scenes as scene;

fn fold(triangles: usize) -> (selvedge::Mesh, f32) {
    let mesh = scene::folded_cloth(triangles, 5);
    let h = 0.5 * scene::median_edge_length(&mesh);
    (mesh, h)
}

/// A detector on the contacts-only default config (common::detector reads pairs too).
fn default_detector(mesh: &selvedge::Mesh, config: Config) -> selvedge::Detector {
    let g = gpu();
    selvedge::Detector::new(&g.device, &g.queue, g.pipelines.clone(), mesh, config).unwrap()
}

#[test]
fn contacts_only_by_default_in_canonical_order_in_one_trip() {
    let g = gpu();
    let (mesh, h) = fold(3_000);
    let mut det = default_detector(&mesh, Config::new(h));
    let (_, cpu) = cpu_contacts(&mesh, h, true);
    for frame in 0..3 {
        let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        assert!(
            got.triangle_pairs.is_empty(),
            "pairs are read only on request"
        );
        assert!(got.is_canonical(), "frame {frame}: not in canonical order");
        assert_eq!(got.vf_keys(), cpu.vf_keys(), "frame {frame}");
        assert_eq!(got.ee_keys(), cpu.ee_keys(), "frame {frame}");
        assert!(!got.vertex_face.is_empty() && !got.edge_edge.is_empty());
    }
    // The first frame guesses one record per triangle; the scene has more edge-edge contacts
    // than that, so only the first frame takes a second trip.
    assert!(cpu.edge_edge.len() > mesh.num_triangles());
    assert_eq!(det.second_trips(), 1, "steady frames take one round trip");
    // Canonical because the GPU ordered it, not because the host fell back to sorting.
    assert_eq!(det.host_sorts(), 0, "the GPU ordering was cut short");
}

#[test]
fn without_the_gpu_ordering_the_same_contacts_arrive_flagged_unordered() {
    let g = gpu();
    let (mesh, h) = fold(3_000);
    let mut ordered = default_detector(&mesh, Config::new(h));
    let want = pollster::block_on(ordered.detect(&g.device, &g.queue)).unwrap();
    let config = Config {
        order_on_gpu: false,
        ..Config::new(h)
    };
    let mut det = default_detector(&mesh, config);
    for _ in 0..2 {
        let view = pollster::block_on(det.detect_view(&g.device, &g.queue)).unwrap();
        assert!(
            !view.in_canonical_order(),
            "the frame must say it is unordered"
        );
        // As the narrow phase wrote them: thousands of records, not ascending.
        let keys: Vec<_> = view.vertex_face().iter().map(|c| (c.v, c.f)).collect();
        assert!(keys.windows(2).any(|w| w[0] > w[1]), "ordered all the same");
        let got = view.to_contacts();
        assert!(got.is_canonical());
        assert_eq!(got.vf_keys(), want.vf_keys());
        assert_eq!(got.ee_keys(), want.ee_keys());
    }
    // detect sorts on the host (and counts it); the GPU-ordered detector never does.
    let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(got.is_canonical());
    assert_eq!(got.vf_keys(), want.vf_keys());
    assert_eq!(got.ee_keys(), want.ee_keys());
    assert_eq!((det.host_sorts(), ordered.host_sorts()), (1, 0));
}

#[test]
fn detect_into_refills_every_list_in_place() {
    let g = gpu();
    let (mesh, h) = fold(3_000);
    let mut det = default_detector(&mesh, Config::new(h));
    let fresh = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    // Stale entries in every list, the ones this detector never fills included: all replaced.
    let mut reused = fresh.clone();
    reused.triangle_pairs = vec![
        selvedge::TrianglePair {
            a: 1,
            b: 2,
            adjacent: false
        };
        7
    ];
    reused.vertex_face_ccd = vec![
        selvedge::VertexFaceCcd {
            vertex: 3,
            face: 4,
            t: 0.5,
            barycentric: [1.0, 0.0, 0.0]
        };
        5
    ];
    reused.cloth_object.vertex_face = vec![
        selvedge::ObstacleVertexFace {
            vertex: 5,
            obstacle: 0,
            face: 6,
            distance: 0.0,
            barycentric: [1.0, 0.0, 0.0]
        };
        3
    ];
    reused.vertex_face.truncate(10);
    reused.edge_edge.extend_from_slice(&fresh.edge_edge[..20]);
    pollster::block_on(det.detect_into(&g.device, &g.queue, &mut reused)).unwrap();
    assert!(reused == fresh, "detect_into differs from detect");
    // A steady frame keeps the lists' allocations.
    let (vf, ee) = (reused.vertex_face.as_ptr(), reused.edge_edge.as_ptr());
    let t0 = std::time::Instant::now();
    pollster::block_on(det.detect_into(&g.device, &g.queue, &mut reused)).unwrap();
    // Its phases: each measured, together within the call's own wall time.
    let p = det.last_detect_phases();
    assert!(
        p.record > std::time::Duration::ZERO && p.wait > std::time::Duration::ZERO,
        "{p:?}"
    );
    assert!(p.convert > std::time::Duration::ZERO, "{p:?}");
    assert!(p.total() <= t0.elapsed(), "{p:?}");
    assert!(reused == fresh, "a second frame differs");
    assert_eq!(
        reused.vertex_face.as_ptr(),
        vf,
        "vertex-face list reallocated"
    );
    assert_eq!(reused.edge_edge.as_ptr(), ee, "edge-edge list reallocated");
}

#[test]
fn frames_in_flight_are_read_without_stalling() {
    let g = gpu();
    let (mesh, h) = fold(2_000);
    let mut det = default_detector(&mesh, Config::new(h));
    let expect = {
        pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
        pollster::block_on(det.counts(&g.device)).unwrap()
    };
    // Five frames recorded and submitted back to back, none read in between (the ring holds
    // three to start with and grows for the rest).
    let frames: Vec<_> = (0..5)
        .map(|_| {
            let mut encoder = g.device.create_command_encoder(&Default::default());
            let f = det.record_frame(&mut encoder, None);
            g.queue.submit([encoder.finish()]);
            det.map_counts(f);
            f
        })
        .collect();
    let mut got = vec![None; frames.len()];
    for _ in 0..10_000 {
        for (i, &f) in frames.iter().enumerate() {
            if got[i].is_none() {
                got[i] = det.try_counts(&g.device, f).unwrap();
            }
        }
        if got.iter().all(Option::is_some) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    for (i, c) in got.iter().enumerate() {
        let c = c.expect("counters never arrived");
        assert_eq!(c, expect, "frame {i}");
    }
    // A frame read once is gone: asking again is an error, not stale data.
    assert!(det.try_counts(&g.device, frames[0]).is_err());
}

#[test]
fn the_engine_grows_outputs_and_sees_a_new_generation() {
    let g = gpu();
    let (mesh, h) = fold(3_000);
    let tiny = Capacities {
        pairs: 100,
        vertex_face: 10,
        edge_edge: 10,
        ..Default::default()
    };
    let config = Config {
        capacities: Some(tiny),
        overflow: OverflowPolicy::Error,
        ..Config::new(h)
    };
    let mut det = default_detector(&mesh, config);
    let mut encoder = g.device.create_command_encoder(&Default::default());
    det.record_build(&mut encoder, PassMode::Fused, None);
    g.queue.submit([encoder.finish()]);
    let generation = det.generation();
    let mut grows = 0;
    let last = loop {
        let mut encoder = g.device.create_command_encoder(&Default::default());
        let f = det.record_frame(&mut encoder, None);
        g.queue.submit([encoder.finish()]);
        let c = pollster::block_on(det.wait_counts(&g.device, f)).unwrap();
        if !c.overflowed() {
            break c;
        }
        if c.pairs > c.capacities.pairs {
            assert!(
                !c.contacts_exact(),
                "after a pair overflow contacts are lower bounds"
            );
            assert!(matches!(
                det.check(&c),
                Err(Error::Overflow {
                    what: "triangle pairs",
                    ..
                })
            ));
        }
        assert!(det.grow(&g.device, &g.queue, &c).unwrap());
        grows += 1;
        assert!(grows <= 3, "growing never converged");
    };
    assert!(last.contacts_exact());
    assert!(
        det.generation() > generation,
        "outputs replaced: generation bumped"
    );
    assert_eq!(det.outputs().generation, det.generation());
    // The grown outputs hold what detect finds (same counts, nothing lost).
    let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert_eq!(found.vertex_face.len() as u32, last.vertex_face);
    assert_eq!(found.edge_edge.len() as u32, last.edge_edge);
    // Nothing left to grow.
    assert!(!det.grow(&g.device, &g.queue, &last).unwrap());
}

#[test]
fn wrapped_counters_are_an_error_never_a_small_count() {
    let (mesh, h) = fold(500);
    let det = default_detector(&mesh, Config::new(h));
    let c = Counts {
        vertex_face: 3,
        flags: FLAG_WRAPPED,
        capacities: Capacities::for_triangles(500),
        ..Default::default()
    };
    assert!(c.wrapped() && !c.contacts_exact());
    assert!(matches!(det.check(&c), Err(Error::CountOverflow)));
}

/// An engine vertex buffer bigger than a binding may be: selvedge binds only the positions'
/// range; a range past `max_storage_buffer_binding_size` (WebGPU default: 128 MiB) is a typed
/// error naming the limit, not a wgpu panic.
#[test]
fn engine_buffers_past_the_binding_limit() {
    let g = gpu();
    // A device with WebGPU's default limits, like a browser's.
    let adapter = pollster::block_on(selvedge::gpu::select_adapter(Some("llvmpipe"))).unwrap();
    let (device, queue) = pollster::block_on(selvedge::gpu::request_device(
        &adapter,
        selvedge::gpu::LimitsChoice::Default,
    ))
    .unwrap();
    let limit = device.limits().max_storage_buffer_binding_size;
    assert_eq!(limit, 128 << 20);
    let pipelines =
        std::sync::Arc::new(pollster::block_on(selvedge::Pipelines::new(&device)).unwrap());
    let (mesh, h) = fold(400);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("engine.big"),
        size: limit + (8 << 20),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    // Positions near the end of the big buffer: works, only their range is bound.
    let offset = limit;
    queue.write_buffer(&buffer, offset, bytemuck::cast_slice(&mesh.positions));
    let vb = |offset_bytes, stride_bytes| selvedge::VertexBuffer {
        buffer: &buffer,
        offset_bytes,
        stride_bytes,
        num_vertices: mesh.num_vertices(),
    };
    let mut det = selvedge::Detector::with_vertex_buffer(
        &device,
        &queue,
        pipelines.clone(),
        vb(offset, 12),
        &mesh.triangles,
        Config::new(h),
    )
    .unwrap();
    let found = pollster::block_on(det.detect(&device, &queue)).unwrap();
    let (_, cpu) = cpu_contacts(&mesh, h, true);
    assert_eq!(found.vf_keys(), cpu.vf_keys());
    assert_eq!(found.ee_keys(), cpu.ee_keys());
    // A stride that spreads the positions over more than the limit: a typed error.
    let stride = ((limit + (4 << 20)) / (mesh.num_vertices() as u64 - 1)).next_multiple_of(4);
    let e = selvedge::Detector::with_vertex_buffer(
        &device,
        &queue,
        pipelines,
        vb(0, stride),
        &mesh.triangles,
        Config::new(h),
    )
    .err()
    .expect("past the binding limit");
    assert!(
        matches!(
            e,
            Error::DeviceLimit {
                limit: "max_storage_buffer_binding_size",
                ..
            }
        ),
        "{e}"
    );
    let _ = (g, NONE);
}

/// One edge within h of 8,400 others (`needle`): its edge-edge segment is past the longest one
/// `canonical_order::rank` orders (RANK_MAX, 8,192). The GPU copies it unordered,
/// `rank` flags it and the host sorts: the result is canonical either way, never
/// silently out of order.
#[test]
fn a_bucket_too_long_for_the_adapter_is_ordered_on_the_host() {
    let g = gpu();
    let h = 0.01;
    let mesh = needle(2_800, h);
    let mut det = default_detector(&mesh, Config::new(h));
    let found = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let (_, cpu) = cpu_contacts(&mesh, h, true);
    let segment = cpu.edge_edge.iter().filter(|c| c.a == [0, 1]).count();
    assert!(segment > 8_192, "{segment} EE on edge (0, 1)");
    assert!(found.is_canonical());
    assert_eq!(found.vf_keys(), cpu.vf_keys());
    assert_eq!(found.ee_keys(), cpu.ee_keys());
    eprintln!(
        "needle: {segment} EE in one bucket; host sorts on {}: {}",
        g.info.name,
        det.host_sorts()
    );
    assert_eq!(
        det.host_sorts(),
        1,
        "a segment past RANK_MAX is unordered: the fallback must fire"
    );
    // A view cannot sort in place: it says so, and its conversion sorts.
    let view = pollster::block_on(det.detect_view(&g.device, &g.queue)).unwrap();
    assert!(!view.in_canonical_order());
    assert_eq!(view.to_contacts(), found);
}

/// `detect_view` reads in place what `detect` converts: the same lists, in canonical order in
/// the mapped buffers themselves, each edge-edge record's `edge` naming its edge a; and the
/// readback buffers are free again once the view drops (the next calls map them again).
#[test]
fn detect_view_reads_what_detect_returns_and_unmaps_on_drop() {
    let g = gpu();
    let (mesh, h) = fold(2_000);
    let mut det = default_detector(&mesh, Config::new(h));
    let want = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    assert!(!want.vertex_face.is_empty() && !want.edge_edge.is_empty());
    let edges = det.topology().edges.clone();
    for _ in 0..2 {
        let view = pollster::block_on(det.detect_view(&g.device, &g.queue)).unwrap();
        assert!(view.in_canonical_order());
        let (vf, ee) = (view.vertex_face(), view.edge_edge());
        assert_eq!(
            (vf.len(), ee.len()),
            (want.vertex_face.len(), want.edge_edge.len())
        );
        assert!(vf.windows(2).all(|w| (w[0].v, w[0].f) < (w[1].v, w[1].f)));
        assert!(ee.windows(2).all(|w| (w[0].a, w[0].b) < (w[1].a, w[1].b)));
        assert!(ee.iter().all(|r| edges[r.edge as usize] == r.a));
        assert!(view.pairs().is_empty() && view.cloth_object_vertex_face().is_empty());
        assert_eq!(view.to_contacts(), want);
    }
    assert_eq!(
        pollster::block_on(det.detect(&g.device, &g.queue)).unwrap(),
        want
    );
}

#[test]
fn self_only_pipelines_detect_the_same_and_refuse_what_they_lack() {
    let g = gpu();
    let lean = std::sync::Arc::new(
        pollster::block_on(selvedge::Pipelines::with(
            &g.device,
            selvedge::StageSet::SELF_ONLY,
        ))
        .unwrap(),
    );
    assert_eq!(lean.stages(), selvedge::StageSet::SELF_ONLY);
    assert_eq!(g.pipelines.stages(), selvedge::StageSet::ALL);
    let (mesh, h) = fold(2_000);
    let mut det =
        selvedge::Detector::new(&g.device, &g.queue, lean.clone(), &mesh, Config::new(h)).unwrap();
    let got = pollster::block_on(det.detect(&g.device, &g.queue)).unwrap();
    let (_, cpu) = cpu_contacts(&mesh, h, true);
    assert_eq!(got.vf_keys(), cpu.vf_keys());
    assert_eq!(got.ee_keys(), cpu.ee_keys());
    assert!(!got.vertex_face.is_empty());
    // A group left out is a typed error when a detector needs it, not a panic at record time.
    let ccd = Config {
        ccd: true,
        ..Config::new(h)
    };
    let refused = selvedge::Detector::new(&g.device, &g.queue, lean.clone(), &mesh, ccd);
    assert!(matches!(refused, Err(Error::NotCompiled("ccd"))));
    let ball = scene::folded_cloth(200, 2);
    assert!(matches!(
        det.add_obstacle(&g.queue, &ball),
        Err(Error::NotCompiled("cloth-object"))
    ));
}

#[test]
fn records_read_back_in_chunks_equal_one_readback() {
    // Split past 4 KiB: the fold's records (hundreds of KiB) come back in chunks, each
    // converted while the GPU copies the next. The same lists, each record once, in order, on
    // the GPU ordering and on the host's fallback sort alike, frame after frame.
    let g = gpu();
    let (mesh, h) = fold(3_000);
    for order_on_gpu in [true, false] {
        let config = |chunked_readback| Config {
            chunked_readback,
            order_on_gpu,
            ..Config::new(h)
        };
        let mut whole = default_detector(&mesh, config(None));
        let mut split = default_detector(&mesh, config(Some(4096)));
        let want = pollster::block_on(whole.detect(&g.device, &g.queue)).unwrap();
        assert!(want.is_canonical() && want.edge_edge.len() > 2_000);
        let mut got = selvedge::Contacts::default();
        for frame in 0..3 {
            pollster::block_on(split.detect_into(&g.device, &g.queue, &mut got)).unwrap();
            assert_eq!(got, want, "frame {frame}, order_on_gpu {order_on_gpu}");
            // The first frame's second trip reads the whole lists in one.
            let chunks = split.last_detect_phases().readback_chunks as usize;
            let want_chunks = if frame == 0 {
                1
            } else {
                selvedge::READBACK_CHUNKS
            };
            assert_eq!(chunks, want_chunks, "frame {frame}");
        }
        // Only the first frame's guess (one record per triangle) is short.
        assert_eq!(split.second_trips(), 1);
        assert_eq!(split.host_sorts(), if order_on_gpu { 0 } else { 3 });
    }
}
