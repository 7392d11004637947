//! The triangle mesh every entry point takes: positions and triangles as plain arrays, so they
//! upload to the GPU as they are.

/// A triangle mesh. Positions are `[f32; 3]`; triangles index them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<[f32; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    pub fn new(positions: Vec<[f32; 3]>, triangles: Vec<[u32; 3]>) -> Self {
        Self {
            positions,
            triangles,
        }
    }

    /// From glam vectors (engine-side types).
    pub fn from_glam(positions: &[glam::Vec3], triangles: &[[u32; 3]]) -> Self {
        Self {
            positions: positions.iter().map(|p| p.to_array()).collect(),
            triangles: triangles.to_vec(),
        }
    }

    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }

    pub fn num_triangles(&self) -> usize {
        self.triangles.len()
    }
}
