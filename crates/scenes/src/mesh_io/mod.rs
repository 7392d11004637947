//! Loading triangle meshes from Wavefront OBJ and Stanford PLY files.
//!
//! Contract (the CLI relies on it):
//!
//! * Vertex indices in the result are 0-based indices into the **file's own vertex order**: vertex
//!   `i` of the result is the `i`-th `v` line of an OBJ file or the `i`-th element of the PLY
//!   `vertex` element. Every vertex of the file is kept, referenced or not.
//! * Faces come out in file order. A face with `n > 3` corners `[a, b, c, d, ...]` becomes the fan
//!   `[a, b, c], [a, c, d], ...` in place, so face `k` of the file maps to a contiguous run of
//!   triangles.
//! * A face with fewer than 3 corners, an index outside the vertex range (negative indices of
//!   PLY included) or a coordinate that is not finite as an `f32` is an error naming the file,
//!   the face or vertex (0-based, file order) and the offending value.
//! * Malformed input never panics: every failure is a [`LoadError`].
//!
//! PLY is parsed by `ply-rs-bw`. OBJ is read directly (`obj.rs`): only `v` and `f` lines matter for
//! a triangle mesh, and `tobj` cannot give file-order indices (in both of its `single_index`
//! modes it renumbers the vertices of every object/group in order of first use and drops the
//! vertices no face uses, without exposing the original numbers).

mod obj;
mod ply;

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use selvedge::Mesh;

pub use obj::load_obj_from_reader;
pub use ply::load_ply_from_reader;

/// Why a mesh file could not be loaded. Every message starts with the file name.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },

    #[error("{path}: unsupported mesh file extension {extension:?} (expected .obj or .ply)")]
    UnsupportedExtension { path: String, extension: String },

    /// An OBJ statement that cannot be read; `line` is 1-based.
    #[error("{path}:{line}: {message}")]
    ObjSyntax {
        path: String,
        line: usize,
        message: String,
    },

    #[error("{path}: PLY parse error in the {context}: {source}")]
    Ply {
        path: String,
        context: String,
        source: ::ply_rs::parser::ParseError,
    },

    #[error("{path}: the PLY file has no \"vertex\" element")]
    MissingVertexElement { path: String },

    #[error("{path}: the PLY element \"vertex\" has no property \"{property}\"")]
    MissingVertexProperty {
        path: String,
        property: &'static str,
    },

    #[error(
        "{path}: the PLY element \"face\" has no list property \"vertex_indices\" or \"vertex_index\""
    )]
    MissingFaceIndices { path: String },

    #[error(
        "{path}: the PLY property \"{element}.{property}\" has type {found}; expected {expected}"
    )]
    UnsupportedPropertyType {
        path: String,
        element: String,
        property: String,
        found: String,
        expected: &'static str,
    },

    #[error(
        "{path}: face {face} (0-based, file order) refers to vertex {index}, but the file has \
         {vertex_count} vertices"
    )]
    FaceIndexOutOfRange {
        path: String,
        face: usize,
        index: i64,
        vertex_count: usize,
    },

    #[error(
        "{path}:{line}: face {face} (0-based, file order) refers to vertex \"{written}\" (as \
         written in the file: 1-based, or negative = relative), but the file has {vertex_count} \
         vertices"
    )]
    ObjFaceIndexOutOfRange {
        path: String,
        line: usize,
        face: usize,
        written: String,
        vertex_count: usize,
    },

    #[error(
        "{path}: face {face} (0-based, file order) has {count} vertices; a face needs at least 3"
    )]
    DegenerateFace {
        path: String,
        face: usize,
        count: usize,
    },

    #[error(
        "{path}: vertex {vertex} (0-based, file order) has a coordinate that is not finite as f32: \
         ({x}, {y}, {z})"
    )]
    NonFiniteCoordinate {
        path: String,
        vertex: usize,
        x: f64,
        y: f64,
        z: f64,
    },

    #[error("{path}: {count} vertices do not fit 32-bit indices")]
    TooManyVertices { path: String, count: usize },

    #[error("{path}: {message}")]
    Malformed { path: String, message: String },
}

/// A loaded mesh plus facts about the source file.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedMesh {
    /// Positions in file order; triangles in face order (polygons fan-triangulated in place).
    pub mesh: Mesh,
    /// Number of faces (polygons) in the file, before triangulation.
    pub source_faces: usize,
    /// `true` if any face had more than 3 vertices and was split into a fan.
    pub fan_triangulated: bool,
    /// `"obj"` or `"ply"`.
    pub format: &'static str,
}

/// Loads an `.obj` or `.ply` file, chosen by the extension (case-insensitive).
pub fn load_mesh(path: &Path) -> Result<LoadedMesh, LoadError> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    match extension.to_ascii_lowercase().as_str() {
        "obj" => load_obj(path),
        "ply" => load_ply(path),
        _ => Err(LoadError::UnsupportedExtension {
            path: path.display().to_string(),
            extension,
        }),
    }
}

/// Loads a Wavefront OBJ file. See [`load_obj_from_reader`].
pub fn load_obj(path: &Path) -> Result<LoadedMesh, LoadError> {
    open(path, load_obj_from_reader)
}

/// Loads a PLY file (ascii, binary little- or big-endian). See [`load_ply_from_reader`].
pub fn load_ply(path: &Path) -> Result<LoadedMesh, LoadError> {
    open(path, load_ply_from_reader)
}

type Loader<R> = fn(&mut R, &str) -> Result<LoadedMesh, LoadError>;

fn open(path: &Path, load: Loader<BufReader<File>>) -> Result<LoadedMesh, LoadError> {
    let name = path.display().to_string();
    match File::open(path) {
        Ok(file) => load(&mut BufReader::new(file), &name),
        Err(source) => Err(LoadError::Io { path: name, source }),
    }
}

/// Converts a position to `f32`, failing if any coordinate is (or becomes) non-finite.
fn finite_position(path: &str, vertex: usize, p: [f64; 3]) -> Result<[f32; 3], LoadError> {
    let q = p.map(|c| c as f32);
    if q.iter().all(|c| c.is_finite()) {
        Ok(q)
    } else {
        let [x, y, z] = p;
        Err(LoadError::NonFiniteCoordinate {
            path: path.to_owned(),
            vertex,
            x,
            y,
            z,
        })
    }
}

/// Appends face `face` (corners in file order, already range-checked) as the fan `[a, b, c],
/// [a, c, d], ...`. Returns whether it had to be split, i.e. had more than 3 corners.
fn push_face(
    path: &str,
    face: usize,
    corners: &[u32],
    triangles: &mut Vec<[u32; 3]>,
) -> Result<bool, LoadError> {
    match corners {
        [a, rest @ ..] if rest.len() >= 2 => {
            triangles.extend(rest.windows(2).map(|w| [*a, w[0], w[1]]));
            Ok(rest.len() > 2)
        }
        _ => Err(LoadError::DegenerateFace {
            path: path.to_owned(),
            face,
            count: corners.len(),
        }),
    }
}

/// Writes a mesh as OBJ (`v` lines in vertex order, then 1-based `f` lines): what
/// `selvedge scene` exports so generated scenes can go through `selvedge contacts`.
///
/// # Errors
/// I/O errors.
pub fn write_obj(mesh: &Mesh, w: &mut impl std::io::Write) -> std::io::Result<()> {
    // `{}` prints the shortest representation that parses back to the same f32.
    for p in &mesh.positions {
        writeln!(w, "v {} {} {}", p[0], p[1], p[2])?;
    }
    for t in &mesh.triangles {
        writeln!(w, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    #[test]
    fn load_mesh_dispatches_on_extension() {
        let err = load_mesh(Path::new("mesh.stl")).unwrap_err();
        assert!(
            matches!(err, LoadError::UnsupportedExtension { .. }),
            "{err}"
        );
        let err = load_mesh(Path::new("no_extension")).unwrap_err();
        assert!(
            matches!(err, LoadError::UnsupportedExtension { .. }),
            "{err}"
        );
        let err = load_mesh(Path::new("/definitely/not/here/mesh.PLY")).unwrap_err();
        assert!(matches!(err, LoadError::Io { .. }), "{err}");
        assert!(err.to_string().contains("mesh.PLY"), "{err}");
        let err = load_mesh(Path::new("/definitely/not/here/mesh.Obj")).unwrap_err();
        assert!(matches!(err, LoadError::Io { .. }), "{err}");
    }

    #[test]
    fn write_obj_round_trips() {
        let mesh = Mesh::new(
            vec![
                [0.0, 0.0, 0.0],
                [1.5, 0.0, -2.0],
                [0.0, 1.0e-7, 3.0],
                [9.0, 9.0, 9.0],
            ],
            vec![[0, 1, 2], [2, 1, 0]],
        );
        let mut text = Vec::new();
        write_obj(&mesh, &mut text).unwrap();
        let back = load_obj_from_reader(&mut Cursor::new(text), "round.obj").unwrap();
        assert_eq!(back.mesh, mesh);
        assert_eq!(back.source_faces, 2);
        assert!(!back.fan_triangulated);
    }

    /// Every input the fuzzers kept (`fuzz/corpus/load_{obj,ply}`) loads or fails with an error,
    /// without a panic, and a loaded mesh has every index in range.
    #[test]
    fn fuzz_corpora_never_panic() {
        let corpora: [(&str, Loader<Cursor<Vec<u8>>>); 2] = [
            ("load_obj", load_obj_from_reader),
            ("load_ply", load_ply_from_reader),
        ];
        for (corpus, load) in corpora {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../fuzz/corpus")
                .join(corpus);
            let entries =
                std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
            let (mut files, mut loaded) = (0, 0);
            for entry in entries {
                let path = entry.unwrap().path();
                let bytes = std::fs::read(&path).unwrap();
                let name = path.display().to_string();
                let result = std::panic::catch_unwind(|| load(&mut Cursor::new(bytes), &name));
                let Ok(result) = result else {
                    panic!("{name} panicked")
                };
                if let Ok(m) = result {
                    let n = m.mesh.num_vertices() as u32;
                    assert!(m.mesh.triangles.iter().flatten().all(|&i| i < n), "{name}");
                    loaded += 1;
                }
                files += 1;
            }
            assert!(files > 100, "{}: only {files} files", dir.display());
            eprintln!("{corpus}: {files} files, {loaded} loaded");
        }
    }
}
