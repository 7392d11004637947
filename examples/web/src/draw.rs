//! The cloth and its contacts on a 2D canvas: flat-shaded translucent triangles (painter's
//! order) in a perspective view, the stacking axis (z) stretched so the layers separate, and
//! every contact as a segment between its closest points (vertex–face red, edge–edge orange on
//! top), and each vertex–face contact's vertex as a red dot.

use selvedge::{Contacts, Mesh};
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn normalize(a: V3) -> V3 {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        [a[0] / l, a[1] / l, a[2] / l]
    } else {
        [0.0, 0.0, 1.0]
    }
}
fn lerp(a: V3, b: V3, t: f64) -> V3 {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

/// World (z stretched) to screen.
struct View {
    centre: V3,
    z_scale: f64,
    right: V3,
    up: V3,
    forward: V3,
    distance: f64,
    scale: f64,
    offset: [f64; 2],
}

impl View {
    /// Looks at the mesh from 28 degrees above its xy plane and fits it into `w` x `h`.
    fn fit(positions: &[[f32; 3]], w: f64, h: f64) -> Self {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k] as f64);
                hi[k] = hi[k].max(p[k] as f64);
            }
        }
        let xy = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
        let z_range = (hi[2] - lo[2]).max(1e-9);
        // Stacked layers lie a fraction of a cell apart: stretch z to a fifth of the width.
        let z_scale = (0.2 * xy / z_range).max(1.0);
        let centre = [
            0.5 * (lo[0] + hi[0]),
            0.5 * (lo[1] + hi[1]),
            0.5 * (lo[2] + hi[2]) * z_scale,
        ];
        let (az, el) = (-65f64.to_radians(), 28f64.to_radians());
        let eye_dir = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
        let forward = normalize([-eye_dir[0], -eye_dir[1], -eye_dir[2]]);
        let right = normalize(cross(forward, [0.0, 0.0, 1.0]));
        let up = cross(right, forward);
        let mut view = Self {
            centre,
            z_scale,
            right,
            up,
            forward,
            distance: 2.5 * xy,
            scale: 1.0,
            offset: [0.0, 0.0],
        };
        let (mut smin, mut smax) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in positions {
            let s = view.project(view.world(*p));
            for k in 0..2 {
                smin[k] = smin[k].min(s[k]);
                smax[k] = smax[k].max(s[k]);
            }
        }
        let scale =
            0.92 * (w / (smax[0] - smin[0]).max(1e-9)).min(h / (smax[1] - smin[1]).max(1e-9));
        view.scale = scale;
        view.offset = [
            0.5 * w - scale * 0.5 * (smin[0] + smax[0]),
            0.5 * h - scale * 0.5 * (smin[1] + smax[1]),
        ];
        view
    }

    fn world(&self, p: [f32; 3]) -> V3 {
        [p[0] as f64, p[1] as f64, p[2] as f64 * self.z_scale]
    }

    /// Screen x, y (y down) and depth (larger is farther).
    fn project(&self, w: V3) -> V3 {
        let r = sub(w, self.centre);
        let depth = dot(r, self.forward);
        let f = self.distance / (self.distance + depth).max(1e-9);
        [
            self.offset[0] + self.scale * dot(r, self.right) * f,
            self.offset[1] - self.scale * dot(r, self.up) * f,
            depth,
        ]
    }
}

fn context(canvas: &HtmlCanvasElement) -> Result<CanvasRenderingContext2d, String> {
    canvas
        .get_context("2d")
        .map_err(|e| format!("canvas.getContext('2d') failed: {e:?}"))?
        .ok_or("the canvas has no 2D context")?
        .dyn_into::<CanvasRenderingContext2d>()
        .map_err(|_| "getContext('2d') returned something else".into())
}

/// Draws `mesh` and `contacts` onto `canvas` (its backing size).
///
/// # Errors
/// No 2D context.
pub fn draw(canvas: &HtmlCanvasElement, mesh: &Mesh, contacts: &Contacts) -> Result<(), String> {
    let ctx = context(canvas)?;
    let (w, h) = (canvas.width() as f64, canvas.height() as f64);
    ctx.set_fill_style_str("#f6f5f0");
    ctx.fill_rect(0.0, 0.0, w, h);
    if mesh.triangles.is_empty() {
        return Ok(());
    }
    let view = View::fit(&mesh.positions, w, h);
    let world: Vec<V3> = mesh.positions.iter().map(|&p| view.world(p)).collect();
    let screen: Vec<V3> = world.iter().map(|&p| view.project(p)).collect();
    let (zlo, zhi) = world
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[2]), b.max(p[2]))
        });
    let light = normalize([0.3, -0.5, 1.0]);

    // Far triangles first.
    let mut order: Vec<(f64, usize)> = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(i, t)| (t.iter().map(|&v| screen[v as usize][2]).sum::<f64>(), i))
        .collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0));
    let outline = mesh.triangles.len() <= 20_000;
    ctx.set_line_width(0.4);
    for (_, i) in order {
        let [a, b, c] = mesh.triangles[i].map(|v| v as usize);
        let n = normalize(cross(sub(world[b], world[a]), sub(world[c], world[a])));
        let shade = 0.4 + 0.6 * dot(n, light).abs();
        // Colour by height in the stack: low layers blue, high layers green.
        let zc = (world[a][2] + world[b][2] + world[c][2]) / 3.0;
        let t = ((zc - zlo) / (zhi - zlo).max(1e-12)).clamp(0.0, 1.0);
        let base = lerp([70.0, 110.0, 200.0], [70.0, 170.0, 120.0], t);
        let [r, g, bl] = base.map(|x| (x * shade).round() as u32);
        ctx.set_fill_style_str(&format!("rgba({r},{g},{bl},0.55)"));
        ctx.begin_path();
        ctx.move_to(screen[a][0], screen[a][1]);
        ctx.line_to(screen[b][0], screen[b][1]);
        ctx.line_to(screen[c][0], screen[c][1]);
        ctx.close_path();
        ctx.fill();
        if outline {
            ctx.set_stroke_style_str(&format!("rgba({},{},{},0.5)", r / 2, g / 2, bl / 2));
            ctx.stroke();
        }
    }

    let at = |v: u32| world[v as usize];
    let segment = |p: V3, q: V3| {
        let (p, q) = (view.project(p), view.project(q));
        ctx.move_to(p[0], p[1]);
        ctx.line_to(q[0], q[1]);
    };
    // Vertex–face: the vertex to its closest point on the face, and the vertex itself.
    ctx.begin_path();
    let tris = &mesh.triangles;
    for c in &contacts.vertex_face {
        let f = tris[c.face as usize];
        let mut q = [0.0; 3];
        for (k, &v) in f.iter().enumerate() {
            let p = at(v);
            for (qi, pi) in q.iter_mut().zip(p) {
                *qi += c.barycentric[k] as f64 * pi;
            }
        }
        segment(at(c.vertex), q);
    }
    ctx.set_stroke_style_str("rgba(200,20,40,0.85)");
    ctx.set_line_width(1.0);
    ctx.stroke();
    // Edge–edge: closest point on edge a to closest point on edge b.
    ctx.begin_path();
    for c in &contacts.edge_edge {
        segment(
            lerp(at(c.a[0]), at(c.a[1]), c.s as f64),
            lerp(at(c.b[0]), at(c.b[1]), c.t as f64),
        );
    }
    ctx.set_stroke_style_str("rgba(235,140,20,0.8)");
    ctx.set_line_width(1.0);
    ctx.stroke();
    let mut seen = vec![false; mesh.positions.len()];
    ctx.set_fill_style_str("rgb(200,20,40)");
    for c in &contacts.vertex_face {
        let v = c.vertex as usize;
        if !std::mem::replace(&mut seen[v], true) {
            let s = screen[v];
            ctx.fill_rect(s[0] - 1.5, s[1] - 1.5, 3.0, 3.0);
        }
    }
    Ok(())
}
