//! The f64 oracle for cloth–object contacts: the cloth and one obstacle as one mesh (obstacle
//! indices offset past the cloth's), the brute force of that mesh, and only the contacts with
//! one feature on each side kept. Cloth self and obstacle self contacts fall away, and each
//! obstacle is measured on its own, so obstacle–obstacle contacts never arise.

use super::contacts;
use crate::mesh::Mesh;
use crate::topology::Topology;

/// Cloth–object contacts within `h + band`, keyed as `ClothObjectContacts`' `*_keys`, with
/// their f64 distances.
#[derive(Clone, Debug, Default)]
pub struct ObjectOracle {
    pub h: f64,
    pub vertex_face: Vec<([u32; 3], f64)>,
    pub face_vertex: Vec<([u32; 3], f64)>,
    pub edge_edge: Vec<([u32; 5], f64)>,
}

pub fn cloth_object(cloth: &Mesh, obstacles: &[&Mesh], h: f64, band: f64) -> ObjectOracle {
    let mut out = ObjectOracle {
        h,
        ..Default::default()
    };
    let nv = cloth.num_vertices() as u32;
    let nt = cloth.num_triangles() as u32;
    for (id, o) in obstacles.iter().enumerate() {
        let id = id as u32;
        let mut both = cloth.clone();
        both.positions.extend_from_slice(&o.positions);
        both.triangles
            .extend(o.triangles.iter().map(|t| t.map(|v| v + nv)));
        let topo = Topology::new(both.num_vertices(), &both.triangles).expect("valid meshes");
        let all = contacts(&both, &topo, h, band);
        for ((v, f), d) in all.vertex_face {
            match (v < nv, f < nt) {
                (true, false) => out.vertex_face.push(([v, id, f - nt], d)),
                (false, true) => out.face_vertex.push(([f, id, v - nv], d)),
                _ => {}
            }
        }
        // Edges are (low, high) and the lower edge first: a cloth edge precedes any obstacle's.
        for (e, d) in all.edge_edge {
            if e[1] < nv && e[2] >= nv {
                out.edge_edge
                    .push(([e[0], e[1], id, e[2] - nv, e[3] - nv], d));
            }
        }
    }
    out.vertex_face.sort_by_key(|x| x.0);
    out.face_vertex.sort_by_key(|x| x.0);
    out.edge_edge.sort_by_key(|x| x.0);
    out
}
