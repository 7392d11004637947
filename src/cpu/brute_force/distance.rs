//! The oracle's own closest-distance geometry, in f64, written independently of the shared
//! `distance_functions!` body (`narrow_phase::{f32x, f64x}`, which the WGSL ports), so that
//! GPU == CPU mirror == oracle can catch a mistake in that body.
//!
//! The two formulations differ in every step:
//!
//! | | shared body (mirror, WGSL) | oracle (here) |
//! |---|---|---|
//! | point–segment | clamped projection parameter, then the squared distance to that point | region by the signs of two dot products; inside, the height `\|ap × ab\| / \|ab\|` |
//! | point–triangle interior | barycentrics from three triple products of vectors from p, `(b-p)×(c-p)·n`, normalised by their sum, point rebuilt in absolute coordinates | two parameters from vectors relative to a, `s = (ap×ac)·n / \|n\|²`, `t = (ab×ap)·n / \|n\|²`, accepted when `s, t >= 0, s + t <= 1`, residual `ap - s·ab - t·ac` measured relative to a |
//! | segment–segment interior | the scalar a,b,c,e,f form with a clamp–reproject–clamp sequence | the unconstrained line–line parameters from cross products, `s = (w×d2)·n / \|n\|²` with `n = d1×d2`, taken only when both lie in [0, 1] |
//! | boundary | clamped re-projections | the four endpoint-to-segment distances above |
//!
//! Both pick the minimum over their candidates. Here every candidate is, up to a few f64
//! roundings of its own length, the distance from the query point to a point that does lie on
//! the primitive (an endpoint, the foot of a height inside a segment, the point at parameters
//! checked to be in range), so a wrong parameter can only make a candidate longer, never
//! shorter; the boundary candidates then bound the error where the interior solve is
//! ill-conditioned (slivers, nearly parallel segments) to about sqrt(f64::EPSILON) times the
//! primitive's size in the worst case, and to a few ulps of the size otherwise.
//! Degenerate primitives (zero length, zero area, parallel) fall to the boundary candidates,
//! which are exact for them. Coordinates are only ever used as differences from a vertex of the
//! primitive, so a common offset costs nothing beyond rounding those differences (none for
//! f32 inputs, whose differences are exact in f64).
//!
//! Comparing the two (tests/oracle.rs) found one real weakness in the shared body, since fixed:
//! its segment–segment denominator was `a·e - b²`, which cancels for nearly parallel segments
//! (~ε·size/sin θ in the distance; once sin θ < sqrt(ε) the interior candidate was dropped for
//! an endpoint one up to θ·size/2 too far: hundreds of f32 ulps for edges crossing at ~1e-3
//! rad, tests/failure_modes.rs `nearly_parallel_crossing_edges`). The shared body now uses
//! |d1 × d2|² as well; the oracle keeps its own region logic.

use glam::DVec3;

/// Distance from `p` to the segment [a, b].
pub fn point_segment(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let ap = p - a;
    let along = ap.dot(ab);
    let len2 = ab.dot(ab);
    if along <= 0.0 || len2 == 0.0 {
        // Before a (or a point segment): a is the nearest point.
        return ap.length();
    }
    if along >= len2 {
        // Past b.
        return (p - b).length();
    }
    // The foot lies strictly inside: the height of p over the line.
    ap.cross(ab).length() / len2.sqrt()
}

/// Distance from `p` to the triangle (a, b, c), degenerate triangles included.
pub fn point_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let boundary = point_segment(p, a, b)
        .min(point_segment(p, b, c))
        .min(point_segment(p, c, a));
    // The foot of p on the plane: p - a = s·u + t·v + k·n with n = u × v. Crossing with v
    // (resp. u) and dotting with n isolates s (resp. t). Only parameters checked to lie in the
    // triangle are used, and the residual is measured, so the candidate is a real distance.
    // From the vertex opposite the longest edge (the largest angle): its two edges are the
    // shortest pair, so u × v loses the least to cancellation.
    let (ab, bc, ca) = (
        (b - a).length_squared(),
        (c - b).length_squared(),
        (a - c).length_squared(),
    );
    let (a, b, c) = if bc >= ab && bc >= ca {
        (a, b, c)
    } else if ca >= ab {
        (b, c, a)
    } else {
        (c, a, b)
    };
    let (u, v, w) = (b - a, c - a, p - a);
    let n = u.cross(v);
    let nn = n.dot(n);
    if nn <= 0.0 || !nn.is_finite() {
        // Zero area: the boundary is the whole triangle.
        return boundary;
    }
    let s = w.cross(v).dot(n) / nn;
    let t = u.cross(w).dot(n) / nn;
    if s >= 0.0 && t >= 0.0 && s + t <= 1.0 {
        // Relative to a, so a common offset does not round it.
        let residual = w - u * s - v * t;
        return residual.length().min(boundary);
    }
    boundary
}

/// Distance between the segments [p1, q1] and [p2, q2], degenerate ones included.
pub fn segment_segment(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> f64 {
    let ends = point_segment(p1, p2, q2)
        .min(point_segment(q1, p2, q2))
        .min(point_segment(p2, p1, q1))
        .min(point_segment(q2, p1, q1));
    let (d1, d2) = (q1 - p1, q2 - p2);
    let n = d1.cross(d2);
    let nn = n.dot(n);
    if nn <= 0.0 || !nn.is_finite() {
        // Parallel (or a point segment): some endpoint realises the distance.
        return ends;
    }
    // The common perpendicular joins p1 + s·d1 and p2 + t·d2, w + t·d2 - s·d1 ∥ n with
    // w = p2 - p1; crossing with d2 (resp. d1) and dotting with n isolates s (resp. t).
    let w = p2 - p1;
    let s = w.cross(d2).dot(n) / nn;
    let t = w.cross(d1).dot(n) / nn;
    if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
        let gap = w + d2 * t - d1 * s;
        return gap.length().min(ends);
    }
    ends
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3 as V;

    #[test]
    fn hand_computed_cases() {
        let (a, b, c) = (V::ZERO, V::X, V::Y);
        assert_eq!(point_triangle(V::new(0.25, 0.25, 2.0), a, b, c), 2.0);
        assert_eq!(
            point_triangle(V::new(-1.0, -1.0, 0.0), a, b, c),
            2f64.sqrt()
        );
        assert!((point_triangle(V::new(1.0, 1.0, 0.0), a, b, c) - 0.5f64.sqrt()).abs() < 1e-15);
        // Collinear triangle: the distance to its segment.
        let line = V::new(2.0, 0.0, 0.0);
        assert_eq!(point_triangle(V::new(0.5, 1.0, 0.0), a, V::X, line), 1.0);
        // Crossing at right angles, 1 apart.
        let (p2, q2) = (V::new(0.5, -1.0, 1.0), V::new(0.5, 1.0, 1.0));
        assert_eq!(segment_segment(V::ZERO, V::X, p2, q2), 1.0);
        // Parallel, overlapping; a point segment.
        let (p2, q2) = (V::new(0.5, 0.0, 2.0), V::new(1.5, 0.0, 2.0));
        assert_eq!(segment_segment(V::ZERO, V::X, p2, q2), 2.0);
        let (p2, q2) = (V::new(-1.0, 1.0, 0.0), V::new(1.0, 1.0, 0.0));
        assert_eq!(segment_segment(V::ZERO, V::ZERO, p2, q2), 1.0);
    }
}
