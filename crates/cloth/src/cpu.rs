//! A shader-shaped CPU mirror of the step: the same stages, loops and f32 operations as the
//! WGSL files (integrate.wgsl, stretch.wgsl, shapes.wgsl, respond.wgsl, apply.wgsl), on the same
//! state layout (xyz + inverse mass). Its respond takes the contacts as the detector wrote them,
//! so a test can run one step on both sides from the same contacts and compare.

use glam::Vec3;
use selvedge::RawContacts;

use crate::constraints::Coloured;
use crate::params::{StepParams, SHAPE_GROUND, SHAPE_SPHERE, SHAPE_WALLS};

type State = Vec<[f32; 4]>;

pub(crate) fn xyz(p: [f32; 4]) -> Vec3 {
    Vec3::new(p[0], p[1], p[2])
}

fn with_w(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

pub(crate) fn mix(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    a * (1.0 - t) + b * t
}

/// integrate.wgsl; `anchor` is xyz + pin group.
pub fn integrate(p: &StepParams, pos: &mut State, prev: &mut State, anchor: &[[f32; 4]]) {
    for i in 0..p.num_verts as usize {
        let x = pos[i];
        let xp = xyz(prev[i]);
        let group = anchor[i][3] as u32;
        prev[i] = x;
        if group != 0 {
            pos[i] = with_w(pin_target(p, xyz(anchor[i]), group), x[3]);
            continue;
        }
        let mut v = (xyz(x) - xp) * p.damping + Vec3::from_slice(&p.gravity[..3]) * (p.dt * p.dt);
        let len = v.length();
        if len > p.max_step {
            v *= p.max_step / len;
        }
        pos[i] = with_w(xyz(x) + v, x[3]);
    }
}

fn pin_target(p: &StepParams, r: Vec3, group: u32) -> Vec3 {
    if group != 2 {
        return r;
    }
    let a = p.twist[0];
    let (y, z) = (r.y - p.twist[2], r.z - p.twist[3]);
    let (c, s) = (a.cos(), a.sin());
    Vec3::new(
        r.x + p.twist[1],
        p.twist[2] + c * y - s * z,
        p.twist[3] + s * y + c * z,
    )
}

/// stretch.wgsl, every colour in order, `iterations` times.
pub fn stretch(coloured: &Coloured, iterations: u32, pos: &mut State) {
    for _ in 0..iterations {
        for &(first, count) in &coloured.colours {
            for c in &coloured.constraints[first as usize..(first + count) as usize] {
                let (xi, xj) = (pos[c.i as usize], pos[c.j as usize]);
                let wsum = xi[3] + xj[3];
                let d = xyz(xj) - xyz(xi);
                let len = d.length();
                if wsum <= 0.0 || len <= 0.0 {
                    continue;
                }
                let corr = d * (c.stiffness * (len - c.rest) / (wsum * len));
                pos[c.i as usize] = with_w(xyz(xi) + corr * xi[3], xi[3]);
                pos[c.j as usize] = with_w(xyz(xj) - corr * xj[3], xj[3]);
            }
        }
    }
}

fn rub(p: &StepParams, x: Vec3, q: Vec3, n: Vec3) -> Vec3 {
    let step = x - q;
    x - (step - n * step.dot(n)) * p.friction
}

/// shapes.wgsl.
pub fn shapes(p: &StepParams, pos: &mut State, prev: &State) {
    for i in 0..p.num_verts as usize {
        let w = pos[i][3];
        if w <= 0.0 {
            continue;
        }
        let p0 = xyz(prev[i]);
        let mut x = xyz(pos[i]);
        let len0 = (x - p0).length();
        if len0 > p.max_step {
            x = p0 + (x - p0) * (p.max_step / len0);
        }
        let h = p.h;
        if p.shapes & SHAPE_SPHERE != 0 {
            let c = Vec3::from_slice(&p.sphere[..3]);
            let d = x - c;
            let r = p.sphere[3] + h;
            let len = d.length();
            if len < r && len > 0.0 {
                x = rub(p, c + d * (r / len), xyz(prev[i]), d / len);
            }
        }
        if p.shapes & SHAPE_WALLS != 0 {
            x.x = x.x.max(p.wall_lo + h).min(p.wall_hi - h);
        }
        if p.shapes & SHAPE_GROUND != 0 && x.y < p.ground_y + h {
            x = rub(
                p,
                Vec3::new(x.x, p.ground_y + h, x.z),
                xyz(prev[i]),
                Vec3::Y,
            );
        }
        pos[i] = with_w(x, w);
    }
}

/// What a cloth-object correction adds to a vertex's count (respond.wgsl's OBJECT_UNIT).
pub const OBJECT_UNIT: i32 = 65536;

pub(crate) fn add_correction(
    p: &StepParams,
    accum: &mut [i32],
    v: u32,
    w: f32,
    d: Vec3,
    unit: i32,
) {
    if w <= 0.0 {
        return;
    }
    let q = (d * p.fixed_scale)
        .to_array()
        .map(|c| c.round_ties_even() as i32);
    let at = 4 * v as usize;
    for k in 0..3 {
        accum[at + k] = accum[at + k].wrapping_add(q[k]);
    }
    accum[at + 3] += unit;
}

pub(crate) fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let n = (b - a).cross(c - a);
    let len = n.length();
    if len <= 0.0 {
        Vec3::ZERO
    } else {
        n / len
    }
}

pub(crate) fn vf_direction(p: &StepParams, x: Vec3, q: Vec3, px: Vec3, pq: Vec3, nf: Vec3) -> Vec3 {
    let mut side = (px - pq).dot(nf);
    let d = x - q;
    if side == 0.0 {
        side = d.dot(nf);
    }
    let sn = if side >= 0.0 { nf } else { -nf };
    let len = d.length();
    if len > 1e-4 * p.h && d.dot(sn) > 0.0 {
        return d / len;
    }
    sn
}

pub(crate) fn ee_direction(p: &StepParams, d: Vec3, dp: Vec3) -> Vec3 {
    let len = d.length();
    if len > 1e-4 * p.h && d.dot(dp) >= 0.0 {
        return d / len;
    }
    let lp = dp.length();
    if lp > 0.0 {
        dp / lp
    } else {
        Vec3::ZERO
    }
}

/// respond.wgsl's respond_vf and respond_ee over `contacts`, into `accum` (4 i32 per vertex).
pub fn respond(
    p: &StepParams,
    pos: &State,
    prev: &State,
    tris: &[[u32; 3]],
    contacts: &RawContacts,
    accum: &mut [i32],
) {
    let at = |i: u32| pos[i as usize];
    let before = |i: u32| xyz(prev[i as usize]);
    for r in contacts.vertex_face.iter().take(p.cap_vf as usize) {
        let t = tris[r.f as usize];
        let [b0, b1, b2] = r.bary;
        let (x, a, b, c) = (at(r.v), at(t[0]), at(t[1]), at(t[2]));
        let q = xyz(a) * b0 + xyz(b) * b1 + xyz(c) * b2;
        let pq = before(t[0]) * b0 + before(t[1]) * b1 + before(t[2]) * b2;
        let nf = face_normal(xyz(a), xyz(b), xyz(c));
        let n = vf_direction(p, xyz(x), q, before(r.v), pq, nf);
        let cv = p.h - (xyz(x) - q).dot(n);
        let wsum = x[3] + b0 * b0 * a[3] + b1 * b1 * b[3] + b2 * b2 * c[3];
        if cv <= 0.0 || wsum <= 0.0 || n.dot(n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(p, accum, r.v, x[3], n * (lam * x[3]), 1);
        add_correction(p, accum, t[0], a[3], n * (-lam * b0 * a[3]), 1);
        add_correction(p, accum, t[1], b[3], n * (-lam * b1 * b[3]), 1);
        add_correction(p, accum, t[2], c[3], n * (-lam * b2 * c[3]), 1);
    }
    for r in contacts.edge_edge.iter().take(p.cap_ee as usize) {
        let [a0i, a1i] = r.a;
        let [b0i, b1i] = r.b;
        let (a0, a1, b0, b1) = (at(a0i), at(a1i), at(b0i), at(b1i));
        let (s, t) = (r.s, r.t);
        let d = mix(xyz(a0), xyz(a1), s) - mix(xyz(b0), xyz(b1), t);
        let dp = mix(before(a0i), before(a1i), s) - mix(before(b0i), before(b1i), t);
        let n = ee_direction(p, d, dp);
        let cv = p.h - d.dot(n);
        let wsum = (1.0 - s) * (1.0 - s) * a0[3]
            + s * s * a1[3]
            + (1.0 - t) * (1.0 - t) * b0[3]
            + t * t * b1[3];
        if cv <= 0.0 || wsum <= 0.0 || n.dot(n) == 0.0 {
            continue;
        }
        let lam = cv / wsum;
        add_correction(p, accum, a0i, a0[3], n * (lam * (1.0 - s) * a0[3]), 1);
        add_correction(p, accum, a1i, a1[3], n * (lam * s * a1[3]), 1);
        add_correction(p, accum, b0i, b0[3], n * (-lam * (1.0 - t) * b0[3]), 1);
        add_correction(p, accum, b1i, b1[3], n * (-lam * t * b1[3]), 1);
    }
}

/// apply.wgsl.
pub fn apply(p: &StepParams, pos: &mut State, prev: &State, accum: &[i32], touched: &mut [u32]) {
    for i in 0..p.num_verts as usize {
        let raw = accum[4 * i + 3];
        let cnt = (raw & 0xffff) + (raw >> 16);
        let x = pos[i];
        if cnt == 0 || x[3] <= 0.0 {
            continue;
        }
        let sum = Vec3::new(
            accum[4 * i] as f32,
            accum[4 * i + 1] as f32,
            accum[4 * i + 2] as f32,
        );
        let d = sum * (p.relax / (p.fixed_scale * cnt as f32));
        let mut y = xyz(x) + d;
        let len = d.length();
        if len > 0.0 {
            let n = d / len;
            let step = y - xyz(prev[i]);
            y -= (step - n * step.dot(n)) * p.friction;
        }
        pos[i] = with_w(y, x[3]);
        touched[i] |= if raw & 0xffff > 0 { 1 } else { 2 };
    }
}

/// The step before detection: integrate, stretch, shapes.
pub fn predict(
    p: &StepParams,
    coloured: &Coloured,
    stretch_iters: u32,
    pos: &mut State,
    prev: &mut State,
    anchor: &[[f32; 4]],
) {
    integrate(p, pos, prev, anchor);
    stretch(coloured, stretch_iters, pos);
    shapes(p, pos, prev);
}

/// The step after detection: `iterations` rounds of respond + apply.
pub fn resolve(
    p: &StepParams,
    iterations: u32,
    pos: &mut State,
    prev: &State,
    tris: &[[u32; 3]],
    contacts: &RawContacts,
) -> Vec<u32> {
    let mut touched = vec![0; pos.len()];
    for _ in 0..iterations {
        let mut accum = vec![0i32; 4 * pos.len()];
        respond(p, pos, prev, tris, contacts, &mut accum);
        apply(p, pos, prev, &accum, &mut touched);
    }
    touched
}
