//! Distance constraints of a cloth mesh (every edge, plus bending constraints across each pair
//! of triangles sharing an edge: the two opposite vertices), greedily coloured so that no two
//! constraints of a colour share a vertex. The colouring is a pure function of the mesh, so the
//! Gauss-Seidel order (colour by colour) is the same on every run and on the CPU mirror.

use std::collections::HashMap;

use crate::params::Constraint;

/// Constraints sorted by colour, and (first, count) per colour.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Coloured {
    pub constraints: Vec<Constraint>,
    pub colours: Vec<(u32, u32)>,
}

fn dist(p: &[[f32; 3]], i: u32, j: u32) -> f32 {
    let (a, b) = (p[i as usize], p[j as usize]);
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Stretch constraints on every edge (stiffness `stretch`) and bending constraints between the
/// opposite vertices of each interior edge (stiffness `bend`, none when 0), at rest lengths
/// from `rest`.
pub fn build(rest: &[[f32; 3]], triangles: &[[u32; 3]], stretch: f32, bend: f32) -> Coloured {
    // Each undirected edge with the vertices opposite it (in triangle order).
    let mut edges: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    let mut order = Vec::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let key = (a.min(b), a.max(b));
            let e = edges.entry(key).or_insert_with(|| {
                order.push(key);
                Vec::new()
            });
            e.push(c);
        }
    }
    let mut list: Vec<Constraint> = Vec::new();
    for key in &order {
        list.push(Constraint {
            i: key.0,
            j: key.1,
            rest: dist(rest, key.0, key.1),
            stiffness: stretch,
        });
    }
    if bend > 0.0 {
        for key in &order {
            if let [c, d] = edges[key][..] {
                list.push(Constraint {
                    i: c.min(d),
                    j: c.max(d),
                    rest: dist(rest, c, d),
                    stiffness: bend,
                });
            }
        }
    }
    colour(rest.len(), list)
}

/// Greedy colouring in list order: each constraint takes the smallest colour neither of its
/// vertices has yet.
fn colour(num_verts: usize, list: Vec<Constraint>) -> Coloured {
    let mut used: Vec<Vec<u32>> = vec![Vec::new(); num_verts];
    let mut by_colour: Vec<Vec<Constraint>> = Vec::new();
    for c in list {
        let (ui, uj) = (&used[c.i as usize], &used[c.j as usize]);
        let k = (0u32..)
            .find(|k| !ui.contains(k) && !uj.contains(k))
            .expect("a free colour");
        used[c.i as usize].push(k);
        used[c.j as usize].push(k);
        if by_colour.len() <= k as usize {
            by_colour.resize(k as usize + 1, Vec::new());
        }
        by_colour[k as usize].push(c);
    }
    let mut out = Coloured::default();
    for group in by_colour {
        out.colours
            .push((out.constraints.len() as u32, group.len() as u32));
        out.constraints.extend(group);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_colour_shares_a_vertex() {
        let mesh = selvedge_scenes::grid_sheet(6, 5, 0.1);
        let c = build(&mesh.positions, &mesh.triangles, 1.0, 0.1);
        let edges = mesh.triangles.len() * 3 / 2 + (6 + 5);
        assert!(c.constraints.len() > edges, "bending constraints present");
        for &(first, count) in &c.colours {
            let mut seen = std::collections::HashSet::new();
            for k in &c.constraints[first as usize..(first + count) as usize] {
                assert!(
                    seen.insert(k.i) && seen.insert(k.j),
                    "colour shares a vertex"
                );
            }
        }
    }
}
