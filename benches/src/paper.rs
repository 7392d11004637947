//! The paper's Tables 1-3 (build, refit, traversal), GPU against the CPU path, at the paper's
//! three sizes on the folded cloth.

use crate::error::Result;
use crate::measure::Reference;
use crate::rows::{ms, PaperRow, Report};
use crate::{Ctx, PAPER};
use selvedge_scenes as scene;

/// The paper sizes this run covers (the smallest only in quick mode).
pub(crate) fn sizes(ctx: &Ctx) -> Vec<(usize, [f64; 6])> {
    if ctx.opts.quick {
        PAPER[..1].to_vec()
    } else {
        PAPER.to_vec()
    }
}

/// h for the generated cloth: half the median edge (dense contact, as the paper's scenes).
pub(crate) fn thickness(mesh: &selvedge::Mesh) -> f32 {
    0.5 * scene::median_edge_length(mesh)
}

pub(crate) fn run(ctx: &Ctx, report: &mut Report) -> Result<()> {
    for (paper_k, paper_ms) in sizes(ctx) {
        ctx.step(format!("paper table, {paper_k} triangles"));
        let mesh = scene::folded_cloth(paper_k, 1);
        let h = thickness(&mesh);
        let m = ctx.measure(&mesh, h, Reference::Auto)?;
        let (t, c) = (&m.gpu, &m.cpu.stages);
        report.paper.push(PaperRow {
            paper_triangles: paper_k,
            triangles: mesh.num_triangles(),
            gpu_build_ms: ms(t.build().median),
            cpu_build_ms: ms(m.cpu.build),
            gpu_refit_ms: ms(t.pass("selvedge.refit")),
            cpu_refit_ms: ms(c.refit),
            gpu_traverse_ms: ms(t.pass("selvedge.traverse")),
            cpu_traverse_ms: ms(c.traverse),
            gpu_narrow_ms: ms(t.pass("selvedge.narrow_phase")),
            cpu_narrow_ms: ms(c.narrow_phase),
            paper_ms,
            contacts: m.contacts(),
            accuracy: m.accuracy.clone(),
            fingerprint_gpu: m.found.fingerprint(),
            fingerprint_cpu: m.cpu.contacts.fingerprint(),
        });
        ctx.done();
    }
    Ok(())
}
