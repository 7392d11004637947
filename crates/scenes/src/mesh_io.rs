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
//! Parsing is done by `tobj` (OBJ) and `ply-rs-bw` (PLY). See [`load_obj_from_reader`] for how the
//! OBJ loader keeps the file's vertex order although `tobj` renumbers vertices.

use std::borrow::Cow;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufRead, BufReader, Cursor};
use std::path::Path;

use ply_rs::parser::{ParseError, Parser, Reader};
use ply_rs::ply::{
    ElementDef, Encoding, Header, Property, PropertyAccess, PropertyAccessResult, PropertyType,
    ScalarType,
};

use selvedge::Mesh;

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

    #[error("{path}: OBJ parse error: {source}")]
    Obj {
        path: String,
        source: tobj::LoadError,
    },

    #[error("{path}: PLY parse error in the {context}: {source}")]
    Ply {
        path: String,
        context: String,
        source: ParseError,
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
        "{path}: face {face} (0-based, file order) refers to vertex \"{written}\" (as written in \
         the file: 1-based, or negative = relative), but the file has {vertex_count} vertices"
    )]
    ObjFaceIndexOutOfRange {
        path: String,
        face: usize,
        written: String,
        vertex_count: usize,
    },

    #[error("{path}: face {face} (0-based, file order) has a negative vertex index {index}")]
    NegativeFaceIndex {
        path: String,
        face: usize,
        index: i64,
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
            path: display_name(path),
            extension,
        }),
    }
}

/// Loads a Wavefront OBJ file. See [`load_obj_from_reader`].
pub fn load_obj(path: &Path) -> Result<LoadedMesh, LoadError> {
    let (mut reader, name) = open(path)?;
    load_obj_from_reader(&mut reader, &name)
}

/// Loads a PLY file (ascii, binary little- or big-endian). See [`load_ply_from_reader`].
pub fn load_ply(path: &Path) -> Result<LoadedMesh, LoadError> {
    let (mut reader, name) = open(path)?;
    load_ply_from_reader(&mut reader, &name)
}

fn display_name(path: &Path) -> String {
    path.display().to_string()
}

fn open(path: &Path) -> Result<(BufReader<File>, String), LoadError> {
    let name = display_name(path);
    match File::open(path) {
        Ok(file) => Ok((BufReader::new(file), name)),
        Err(source) => Err(LoadError::Io { path: name, source }),
    }
}

/// Converts a position to `f32`, failing if any coordinate is (or becomes) non-finite.
fn finite_position(path: &str, vertex: usize, p: [f64; 3]) -> Result<[f32; 3], LoadError> {
    let q = [p[0] as f32, p[1] as f32, p[2] as f32];
    if q.iter().all(|c| c.is_finite()) {
        Ok(q)
    } else {
        Err(LoadError::NonFiniteCoordinate {
            path: path.to_owned(),
            vertex,
            x: p[0],
            y: p[1],
            z: p[2],
        })
    }
}

fn malformed(path: &str, message: impl Into<String>) -> LoadError {
    LoadError::Malformed {
        path: path.to_owned(),
        message: message.into(),
    }
}

// ------------------------------------------------------------------------------------------------
// OBJ
// ------------------------------------------------------------------------------------------------
//
// What tobj does (read from tobj 4.0.5's source), and why this loader feeds it rewritten streams:
//
// * With `single_index: false` tobj does NOT keep the file's vertex numbering. Per model (a model
//   ends at every `o`, `g` or material change) it copies the positions that faces reference into
//   `mesh.positions` in order of FIRST USE and renumbers `mesh.indices` accordingly; vertices no
//   face references are dropped. The original index is not exposed anywhere.
// * Its bounds check runs when a model is finished, against all `v` lines of the whole file, so
//   indices in faces are global (file-order) indices, relative (negative) ones resolved against
//   the `v` lines seen so far. An out-of-range index gives a bare `FaceVertexOutOfBounds`, with no
//   face or line.
// * `l` (polyline) lines go through the same code as `f` lines: `ignore_lines` only drops 2-point
//   lines, a 3-point polyline becomes a triangle.
// * A trailing `# comment` on a `v` line is a parse error; `usemtl` without a name is an error.
//
// To get file-order indices while letting tobj do all the parsing, the file is run through tobj
// twice, on two streams derived line by line from the text (lines are classified only by their
// first word, after cutting `#` comments):
//
// 1. Positions: only the `v` lines (colours dropped, `w` kept for tobj to divide by), each followed
//    by a one-corner face `f <its 1-based number>`. With points not ignored, tobj then emits every
//    vertex exactly once, in file order.
// 2. Indices: every `v` line replaced by `v <hi> <lo> 0`, where `hi * 2^24 + lo` is the vertex's
//    0-based file index (exact in f32), plus the `f` lines verbatim; everything else (`vt`, `vn`,
//    `l`, `o`, `g`, `usemtl`, `mtllib`, ...) is dropped. Whatever tobj renumbers, the position it
//    returns for a vertex names the file index, and faces resolve exactly as in the original file
//    (the count of `v` lines before each face is unchanged).
//
// Points and lines are not ignored in pass 2 either, so `f` lines with 1 or 2 corners stay in the
// face list and are reported as degenerate faces instead of silently shifting the face numbering.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ObjLine {
    Vertex,
    Face,
    Other,
}

fn strip_comment(line: &str) -> &str {
    match line.find('#') {
        Some(i) => &line[..i],
        None => line,
    }
}

fn classify(line: &str) -> ObjLine {
    match line.split_whitespace().next() {
        Some("v") => ObjLine::Vertex,
        Some("f") => ObjLine::Face,
        _ => ObjLine::Other,
    }
}

/// Pass 1 stream: the `v` lines, each followed by a point face naming it. Returns the stream and
/// the number of `v` lines.
fn obj_vertex_stream(text: &str) -> (String, usize) {
    let mut out = String::with_capacity(text.len() / 2 + 16);
    let mut count = 0usize;
    for raw in text.split('\n') {
        let line = strip_comment(raw);
        if classify(line) != ObjLine::Vertex {
            continue;
        }
        if line.split_whitespace().count() == 7 {
            // `v x y z r g b`: drop the colour (tobj would otherwise track colours and fail on
            // files that colour only some vertices).
            for (i, token) in line.split_whitespace().take(4).enumerate() {
                if i > 0 {
                    out.push(' ');
                }
                out.push_str(token);
            }
        } else {
            out.push_str(line.trim());
        }
        count += 1;
        let _ = write!(out, "\nf {count}\n");
    }
    (out, count)
}

/// Which `f` lines pass 2 keeps.
#[derive(Clone, Copy, Debug)]
enum FaceFilter<'a> {
    All,
    /// The first `n` faces.
    Prefix(usize),
    /// Only face `face`, replaced by a one-corner face with the given corner token.
    Single {
        face: usize,
        token: &'a str,
    },
}

/// Pass 2 stream: `v` lines replaced by their encoded file index, `f` lines per `filter`. Returns
/// the stream, the number of `v` lines and the number of `f` lines in the file.
fn obj_index_stream(text: &str, filter: FaceFilter<'_>) -> (String, usize, usize) {
    let mut out = String::with_capacity(text.len() / 2 + 16);
    let mut vertices = 0usize;
    let mut faces = 0usize;
    for raw in text.split('\n') {
        let line = strip_comment(raw);
        match classify(line) {
            ObjLine::Vertex => {
                let _ = writeln!(out, "v {} {} 0", vertices >> 24, vertices & 0xFF_FFFF);
                vertices += 1;
            }
            ObjLine::Face => {
                let keep = match filter {
                    FaceFilter::All => true,
                    FaceFilter::Prefix(n) => faces < n,
                    FaceFilter::Single { face, token } => {
                        if faces == face {
                            let _ = writeln!(out, "f {token}");
                        }
                        false
                    }
                };
                if keep {
                    out.push_str(line.trim());
                    out.push('\n');
                }
                faces += 1;
            }
            ObjLine::Other => {}
        }
    }
    (out, vertices, faces)
}

/// Inverse of the `v <hi> <lo> 0` encoding of pass 2.
fn decode_vertex_tag(hi: f64, lo: f64) -> Option<u32> {
    let ok = (0.0..256.0).contains(&hi)
        && hi.fract() == 0.0
        && (0.0..16_777_216.0).contains(&lo)
        && lo.fract() == 0.0;
    if ok {
        Some(((hi as u32) << 24) | lo as u32)
    } else {
        None
    }
}

#[allow(clippy::needless_update)] // `merging`/`reordering` add fields when enabled
fn tobj_options() -> tobj::LoadOptions {
    tobj::LoadOptions {
        triangulate: false,
        single_index: false,
        ignore_points: false,
        ignore_lines: false,
        ..Default::default()
    }
}

fn run_tobj(stream: &str) -> Result<Vec<tobj::Model>, tobj::LoadError> {
    let mut cursor = Cursor::new(stream.as_bytes());
    // The streams carry no `mtllib` lines, so the material loader is never called.
    let (models, _materials) = tobj::load_obj_buf(
        &mut cursor,
        &tobj_options(),
        |_: &Path| -> tobj::MTLLoadResult { Err(tobj::LoadError::OpenFileFailed) },
    )?;
    Ok(models)
}

fn tobj_fails(text: &str, filter: FaceFilter<'_>) -> bool {
    run_tobj(&obj_index_stream(text, filter).0).is_err()
}

/// After tobj reported `FaceVertexOutOfBounds` for the whole file: finds the first offending face
/// and corner by bisecting over face prefixes (tobj gives no location). Error path only.
fn find_obj_out_of_range(text: &str, faces: usize) -> Option<(usize, String)> {
    if faces == 0 {
        return None;
    }
    // Invariant: the first `lo` faces are fine, the first `hi` faces are not.
    let (mut lo, mut hi) = (0usize, faces);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if tobj_fails(text, FaceFilter::Prefix(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let face = hi - 1;
    let line = text
        .split('\n')
        .map(strip_comment)
        .filter(|l| classify(l) == ObjLine::Face)
        .nth(face)?;
    line.split_whitespace()
        .skip(1)
        .find(|&token| tobj_fails(text, FaceFilter::Single { face, token }))
        .map(|token| (face, token.to_owned()))
}

/// Loads an OBJ from a reader. `name` is used in error messages.
///
/// All objects/groups of the file are concatenated in file order. Indices refer to the file's own
/// vertex order (all `v` lines, referenced or not); see the notes on tobj in this module's source
/// for how that is achieved. Texture coordinates, normals, materials, polylines (`l`) and points
/// are ignored; an `f` line with fewer than 3 corners is an error.
pub fn load_obj_from_reader<R: BufRead>(r: &mut R, name: &str) -> Result<LoadedMesh, LoadError> {
    let mut bytes = Vec::new();
    r.read_to_end(&mut bytes).map_err(|source| LoadError::Io {
        path: name.to_owned(),
        source,
    })?;
    let decoded: Cow<'_, str> = String::from_utf8_lossy(&bytes);
    let text: &str = &decoded[..];
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    obj_from_text(text, name)
}

fn obj_from_text(text: &str, name: &str) -> Result<LoadedMesh, LoadError> {
    let obj_error = |source: tobj::LoadError| LoadError::Obj {
        path: name.to_owned(),
        source,
    };

    // Pass 1: positions in file order.
    let (stream, vertex_count) = obj_vertex_stream(text);
    if u32::try_from(vertex_count).is_err() {
        return Err(LoadError::TooManyVertices {
            path: name.to_owned(),
            count: vertex_count,
        });
    }
    let models = run_tobj(&stream).map_err(obj_error)?;
    drop(stream);
    let mut positions = Vec::with_capacity(vertex_count);
    for model in &models {
        for c in model.mesh.positions.chunks_exact(3) {
            let p = [f64::from(c[0]), f64::from(c[1]), f64::from(c[2])];
            let vertex = positions.len();
            positions.push(finite_position(name, vertex, p)?);
        }
    }
    drop(models);
    if positions.len() != vertex_count {
        return Err(malformed(
            name,
            format!(
                "internal: tobj returned {} vertices for {vertex_count} `v` lines",
                positions.len()
            ),
        ));
    }

    // Pass 2: faces, with every vertex tagged by its file index.
    let (stream, _, face_count) = obj_index_stream(text, FaceFilter::All);
    let models = match run_tobj(&stream) {
        Ok(models) => models,
        Err(tobj::LoadError::FaceVertexOutOfBounds) => {
            drop(stream);
            return Err(match find_obj_out_of_range(text, face_count) {
                Some((face, written)) => LoadError::ObjFaceIndexOutOfRange {
                    path: name.to_owned(),
                    face,
                    written,
                    vertex_count,
                },
                None => obj_error(tobj::LoadError::FaceVertexOutOfBounds),
            });
        }
        Err(e) => return Err(obj_error(e)),
    };
    drop(stream);

    let internal = || malformed(name, "internal: inconsistent face data from tobj");
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(face_count);
    let mut face = 0usize;
    let mut fan_triangulated = false;
    for model in &models {
        let mesh = &model.mesh;
        // Model-local vertex number -> file index.
        let lut: Vec<u32> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| {
                decode_vertex_tag(f64::from(c[0]), f64::from(c[1]))
                    .filter(|&i| (i as usize) < vertex_count)
            })
            .collect::<Option<Vec<u32>>>()
            .ok_or_else(internal)?;
        let map = |local: u32| lut.get(local as usize).copied().ok_or_else(internal);
        let indices = &mesh.indices;
        if mesh.face_arities.is_empty() {
            // tobj leaves `face_arities` empty when every face is a triangle.
            if indices.len() % 3 != 0 {
                return Err(internal());
            }
            for t in indices.chunks_exact(3) {
                triangles.push([map(t[0])?, map(t[1])?, map(t[2])?]);
                face += 1;
            }
        } else {
            let mut start = 0usize;
            for &arity in &mesh.face_arities {
                let n = arity as usize;
                let end = start
                    .checked_add(n)
                    .filter(|&end| end <= indices.len())
                    .ok_or_else(internal)?;
                if n < 3 {
                    return Err(LoadError::DegenerateFace {
                        path: name.to_owned(),
                        face,
                        count: n,
                    });
                }
                let corners = &indices[start..end];
                fan_triangulated |= n > 3;
                let a = map(corners[0])?;
                for w in corners[1..].windows(2) {
                    triangles.push([a, map(w[0])?, map(w[1])?]);
                }
                start = end;
                face += 1;
            }
            if start != indices.len() {
                return Err(internal());
            }
        }
    }
    if face != face_count {
        return Err(malformed(
            name,
            format!("internal: tobj returned {face} faces for {face_count} `f` lines"),
        ));
    }

    Ok(LoadedMesh {
        mesh: Mesh::new(positions, triangles),
        source_faces: face,
        fan_triangulated,
        format: "obj",
    })
}

// ------------------------------------------------------------------------------------------------
// PLY
// ------------------------------------------------------------------------------------------------

fn axis_of(name: &str) -> Option<usize> {
    match name {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

/// One element of the PLY `vertex` element: x, y, z of any scalar type; everything else ignored.
#[derive(Clone, Copy, Debug, Default)]
struct PlyVertex {
    xyz: [f64; 3],
}

impl PlyVertex {
    fn set_coord(&mut self, name: &str, value: f64) -> PropertyAccessResult {
        match axis_of(name) {
            Some(a) => {
                self.xyz[a] = value;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::Ignored,
        }
    }
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self::default()
    }

    // Integer coordinates (rare) arrive here; lists are rejected from the header beforehand.
    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let value = match property {
            Property::Char(v) => f64::from(v),
            Property::UChar(v) => f64::from(v),
            Property::Short(v) => f64::from(v),
            Property::UShort(v) => f64::from(v),
            Property::Int(v) => f64::from(v),
            Property::UInt(v) => f64::from(v),
            Property::Float(v) => f64::from(v),
            Property::Double(v) => v,
            _ => return PropertyAccessResult::Ignored,
        };
        self.set_coord(name, value)
    }

    fn set_float(&mut self, name: &str, value: f32) -> PropertyAccessResult {
        self.set_coord(name, f64::from(value))
    }

    fn set_double(&mut self, name: &str, value: f64) -> PropertyAccessResult {
        self.set_coord(name, value)
    }
}

/// The corner list of one face, in whatever integer type the file declares.
#[derive(Clone, Debug, Default)]
enum IndexList {
    #[default]
    Missing,
    I8(Vec<i8>),
    U8(Vec<u8>),
    I16(Vec<i16>),
    U16(Vec<u16>),
    I32(Vec<i32>),
    U32(Vec<u32>),
}

impl IndexList {
    fn copy_to(&self, out: &mut Vec<i64>) {
        out.clear();
        match self {
            IndexList::Missing => {}
            IndexList::I8(v) => out.extend(v.iter().map(|&i| i64::from(i))),
            IndexList::U8(v) => out.extend(v.iter().map(|&i| i64::from(i))),
            IndexList::I16(v) => out.extend(v.iter().map(|&i| i64::from(i))),
            IndexList::U16(v) => out.extend(v.iter().map(|&i| i64::from(i))),
            IndexList::I32(v) => out.extend(v.iter().map(|&i| i64::from(i))),
            IndexList::U32(v) => out.extend(v.iter().map(|&i| i64::from(i))),
        }
    }
}

/// One element of the PLY `face` element: the `vertex_indices` (or `vertex_index`) list.
#[derive(Clone, Debug, Default)]
struct PlyFace {
    corners: IndexList,
}

impl PlyFace {
    fn store(&mut self, name: &str, list: IndexList) -> PropertyAccessResult {
        if is_face_index_name(name) {
            self.corners = list;
            PropertyAccessResult::Set
        } else {
            PropertyAccessResult::Ignored
        }
    }
}

fn is_face_index_name(name: &str) -> bool {
    name == "vertex_indices" || name == "vertex_index"
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        Self::default()
    }
    fn set_list_char(&mut self, name: &str, value: Vec<i8>) -> PropertyAccessResult {
        self.store(name, IndexList::I8(value))
    }
    fn set_list_uchar(&mut self, name: &str, value: Vec<u8>) -> PropertyAccessResult {
        self.store(name, IndexList::U8(value))
    }
    fn set_list_short(&mut self, name: &str, value: Vec<i16>) -> PropertyAccessResult {
        self.store(name, IndexList::I16(value))
    }
    fn set_list_ushort(&mut self, name: &str, value: Vec<u16>) -> PropertyAccessResult {
        self.store(name, IndexList::U16(value))
    }
    fn set_list_int(&mut self, name: &str, value: Vec<i32>) -> PropertyAccessResult {
        self.store(name, IndexList::I32(value))
    }
    fn set_list_uint(&mut self, name: &str, value: Vec<u32>) -> PropertyAccessResult {
        self.store(name, IndexList::U32(value))
    }
}

/// Element type for elements we do not use: everything is parsed (to advance the stream) and
/// dropped.
#[derive(Clone, Copy, Debug)]
struct SkipElement;

impl PropertyAccess for SkipElement {
    fn new() -> Self {
        SkipElement
    }
}

fn scalar_name(t: &ScalarType) -> &'static str {
    match t {
        ScalarType::Char => "char",
        ScalarType::UChar => "uchar",
        ScalarType::Short => "short",
        ScalarType::UShort => "ushort",
        ScalarType::Int => "int",
        ScalarType::UInt => "uint",
        ScalarType::Float => "float",
        ScalarType::Double => "double",
    }
}

fn describe(t: &PropertyType) -> String {
    match t {
        PropertyType::Scalar(s) => scalar_name(s).to_owned(),
        PropertyType::List(count, item) => {
            format!("list {} {}", scalar_name(count), scalar_name(item))
        }
    }
}

fn is_integer(t: &ScalarType) -> bool {
    !matches!(t, ScalarType::Float | ScalarType::Double)
}

fn read_ply_element<E: PropertyAccess, R: BufRead>(
    reader: &mut Reader<R>,
    def: &ElementDef,
    header: &Header,
    name: &str,
) -> Result<Vec<E>, LoadError> {
    Parser::<E>::new()
        .read_payload_for_element(reader, def, header)
        .map_err(|source| LoadError::Ply {
            path: name.to_owned(),
            context: format!("element \"{}\"", def.name),
            source,
        })
}

/// Loads a PLY (ascii, binary little- or big-endian) from a reader. `name` is used in error
/// messages.
///
/// Uses the element `vertex` (properties `x`, `y`, `z` of any scalar type, in any order, others
/// ignored; doubles are rounded to f32) and the element `face` (list property `vertex_indices` or
/// `vertex_index` of any integer type; negative indices are errors). Other elements are ignored;
/// elements after both `vertex` and `face` are not even read. No `face` element gives a mesh
/// without triangles.
pub fn load_ply_from_reader<R: BufRead>(r: &mut R, name: &str) -> Result<LoadedMesh, LoadError> {
    let path = || name.to_owned();
    let mut reader = Reader::new(r);
    let header = Parser::<SkipElement>::new()
        .read_header(&mut reader)
        .map_err(|source| LoadError::Ply {
            path: path(),
            context: "header".to_owned(),
            source,
        })?;

    // Validate everything the header can tell before reading any payload.
    let vertex_def = header
        .elements
        .get("vertex")
        .ok_or_else(|| LoadError::MissingVertexElement { path: path() })?;
    for axis in ["x", "y", "z"] {
        match vertex_def.properties.get(axis) {
            None => {
                return Err(LoadError::MissingVertexProperty {
                    path: path(),
                    property: axis,
                })
            }
            Some(p) => {
                if let PropertyType::List(..) = p.data_type {
                    return Err(LoadError::UnsupportedPropertyType {
                        path: path(),
                        element: "vertex".to_owned(),
                        property: axis.to_owned(),
                        found: describe(&p.data_type),
                        expected: "a scalar (float or double)",
                    });
                }
            }
        }
    }
    let vertex_count = vertex_def.count;
    if u32::try_from(vertex_count).is_err() {
        return Err(LoadError::TooManyVertices {
            path: path(),
            count: vertex_count,
        });
    }
    let face_def = header.elements.get("face");
    if let Some(face_def) = face_def {
        let prop = match (
            face_def.properties.get("vertex_indices"),
            face_def.properties.get("vertex_index"),
        ) {
            (Some(p), None) | (None, Some(p)) => p,
            (None, None) => return Err(LoadError::MissingFaceIndices { path: path() }),
            (Some(_), Some(_)) => {
                return Err(malformed(
                    name,
                    "the PLY element \"face\" has both \"vertex_indices\" and \"vertex_index\"",
                ))
            }
        };
        match &prop.data_type {
            PropertyType::List(_, item) if is_integer(item) => {}
            other => {
                return Err(LoadError::UnsupportedPropertyType {
                    path: path(),
                    element: "face".to_owned(),
                    property: prop.name.clone(),
                    found: describe(other),
                    expected: "a list of integers",
                })
            }
        }
    }

    // Payload, element by element in header order.
    let binary = header.encoding != Encoding::Ascii;
    let mut vertices: Option<Vec<PlyVertex>> = None;
    let mut faces: Option<Vec<PlyFace>> = None;
    for (element_name, def) in &header.elements {
        if vertices.is_some() && (face_def.is_none() || faces.is_some()) {
            break; // nothing after this is needed
        }
        match element_name.as_str() {
            "vertex" => vertices = Some(read_ply_element(&mut reader, def, &header, name)?),
            "face" => faces = Some(read_ply_element(&mut reader, def, &header, name)?),
            _ => {
                if binary && def.properties.is_empty() {
                    // Takes no bytes; don't loop over a possibly huge count.
                    continue;
                }
                let _skipped: Vec<SkipElement> = read_ply_element(&mut reader, def, &header, name)?;
            }
        }
    }
    let vertices = vertices.unwrap_or_default();
    let faces = faces.unwrap_or_default();
    if vertices.len() != vertex_count {
        return Err(malformed(
            name,
            format!(
                "read {} vertices, the header declares {vertex_count}",
                vertices.len()
            ),
        ));
    }

    let mut positions = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.iter().enumerate() {
        positions.push(finite_position(name, i, v.xyz)?);
    }
    drop(vertices);

    let limit = vertex_count as i64; // vertex_count <= u32::MAX, checked above
    let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(faces.len());
    let mut fan_triangulated = false;
    let mut raw: Vec<i64> = Vec::new();
    let mut corners: Vec<u32> = Vec::new();
    for (face, f) in faces.iter().enumerate() {
        f.corners.copy_to(&mut raw);
        if raw.len() < 3 {
            return Err(LoadError::DegenerateFace {
                path: path(),
                face,
                count: raw.len(),
            });
        }
        corners.clear();
        for &index in &raw {
            if index < 0 {
                return Err(LoadError::NegativeFaceIndex {
                    path: path(),
                    face,
                    index,
                });
            }
            match u32::try_from(index) {
                Ok(i) if index < limit => corners.push(i),
                _ => {
                    return Err(LoadError::FaceIndexOutOfRange {
                        path: path(),
                        face,
                        index,
                        vertex_count,
                    })
                }
            }
        }
        fan_triangulated |= corners.len() > 3;
        let a = corners[0];
        for w in corners[1..].windows(2) {
            triangles.push([a, w[0], w[1]]);
        }
    }

    Ok(LoadedMesh {
        mesh: Mesh::new(positions, triangles),
        source_faces: faces.len(),
        fan_triangulated,
        format: "ply",
    })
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

    fn ply(bytes: &[u8]) -> Result<LoadedMesh, LoadError> {
        load_ply_from_reader(&mut Cursor::new(bytes), "test.ply")
    }

    fn obj(text: &str) -> Result<LoadedMesh, LoadError> {
        load_obj_from_reader(&mut Cursor::new(text.as_bytes()), "test.obj")
    }

    const ASCII_QUAD: &str = "ply\n\
format ascii 1.0\n\
comment a unit quad, properties in odd order with a colour\n\
element vertex 4\n\
property uchar red\n\
property float x\n\
property float z\n\
property float y\n\
element face 1\n\
property list uchar int vertex_indices\n\
element edge 1\n\
property int vertex1\n\
property int vertex2\n\
end_header\n\
255 0 0 0\n\
0 1 0 0\n\
0 1 0 1\n\
0 0 0 1\n\
4 0 1 2 3\n\
0 1\n";

    #[test]
    fn ascii_ply_quad_is_fan_triangulated() {
        let m = ply(ASCII_QUAD.as_bytes()).unwrap();
        assert_eq!(m.format, "ply");
        assert_eq!(
            m.mesh.positions,
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0]
            ]
        );
        assert_eq!(m.mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.source_faces, 1);
        assert!(m.fan_triangulated);
    }

    #[test]
    fn ascii_ply_crlf_and_vertex_index_name() {
        let src = "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty double x\r\n\
property double y\r\nproperty double z\r\nelement face 1\r\n\
property list uchar uint vertex_index\r\nend_header\r\n\
0 0 0\r\n1 0 0\r\n0 1 0\r\n3 2 1 0\r\n";
        let m = ply(src.as_bytes()).unwrap();
        assert_eq!(m.mesh.triangles, vec![[2, 1, 0]]);
        assert!(!m.fan_triangulated);
    }

    fn le_header(vertices: usize, faces: usize) -> Vec<u8> {
        format!(
            "ply\nformat binary_little_endian 1.0\ncomment written by hand\n\
element vertex {vertices}\nproperty double x\nproperty double y\nproperty double z\n\
property uchar red\nelement face {faces}\nproperty list uchar int vertex_indices\nend_header\n"
        )
        .into_bytes()
    }

    /// 4 vertices (doubles), a triangle and a quad.
    fn binary_le_doubles() -> Vec<u8> {
        let mut b = le_header(4, 2);
        let verts = [
            [0.0f64, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.5, 0.25, 1.0e-3],
        ];
        for v in verts {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
            b.push(200); // red
        }
        b.push(3);
        for i in [0i32, 1, 2] {
            b.extend_from_slice(&i.to_le_bytes());
        }
        b.push(4);
        for i in [0i32, 1, 3, 2] {
            b.extend_from_slice(&i.to_le_bytes());
        }
        b
    }

    #[test]
    fn binary_little_endian_doubles() {
        let m = ply(&binary_le_doubles()).unwrap();
        assert_eq!(
            m.mesh.positions,
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.5, 0.25, 1.0e-3_f64 as f32]
            ]
        );
        assert_eq!(m.mesh.triangles, vec![[0, 1, 2], [0, 1, 3], [0, 3, 2]]);
        assert_eq!(m.source_faces, 2);
        assert!(m.fan_triangulated);
    }

    fn be_floats(x0: f32) -> Vec<u8> {
        let mut b = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\n\
property float x\nproperty float y\nproperty float z\nelement face 1\n\
property list uchar uint vertex_indices\nend_header\n"
            .to_vec();
        for v in [[x0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            for c in v {
                b.extend_from_slice(&c.to_be_bytes());
            }
        }
        b.push(3);
        for i in [0u32, 1, 2] {
            b.extend_from_slice(&i.to_be_bytes());
        }
        b
    }

    #[test]
    fn binary_big_endian_floats() {
        let m = ply(&be_floats(0.25)).unwrap();
        assert_eq!(m.mesh.positions[0], [0.25, 0.0, 0.0]);
        assert_eq!(m.mesh.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn ply_non_finite_coordinate() {
        let err = ply(&be_floats(f32::NAN)).unwrap_err();
        assert!(
            matches!(err, LoadError::NonFiniteCoordinate { vertex: 0, .. }),
            "{err}"
        );

        // A double beyond f32's range becomes infinite.
        let mut b = le_header(3, 0);
        for v in [[1.0e300f64, 0.0, 0.0], [0.0; 3], [0.0; 3]] {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
            b.push(0);
        }
        let err = ply(&b).unwrap_err();
        assert!(
            matches!(err, LoadError::NonFiniteCoordinate { vertex: 0, .. }),
            "{err}"
        );
    }

    #[test]
    fn ply_truncated_binary_is_an_error_at_every_length() {
        let full = binary_le_doubles();
        for cut in 0..full.len() {
            assert!(ply(&full[..cut]).is_err(), "cut at {cut} of {}", full.len());
        }
        let full = be_floats(0.0);
        for cut in 0..full.len() {
            assert!(ply(&full[..cut]).is_err(), "cut at {cut} of {}", full.len());
        }
        for cut in 0..ASCII_QUAD.len() {
            // Cuts inside the trailing, unread `edge` element still load.
            let _ = ply(&ASCII_QUAD.as_bytes()[..cut]);
        }
    }

    #[test]
    fn ply_random_corruption_never_panics() {
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as usize
        };
        for base in [
            binary_le_doubles(),
            be_floats(1.0),
            ASCII_QUAD.as_bytes().to_vec(),
        ] {
            for _ in 0..400 {
                let mut data = base.clone();
                for _ in 0..1 + next() % 3 {
                    let at = next() % data.len();
                    data[at] = next() as u8;
                }
                let _ = ply(&data);
            }
        }
    }

    fn ascii_ply(faces: &str, face_count: usize) -> String {
        format!(
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
property float z\nelement face {face_count}\nproperty list uchar int vertex_indices\n\
end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n{faces}"
        )
    }

    #[test]
    fn ply_bad_faces() {
        let err = ply(ascii_ply("3 0 1 2\n3 0 1 5\n", 2).as_bytes()).unwrap_err();
        assert!(
            matches!(
                err,
                LoadError::FaceIndexOutOfRange {
                    face: 1,
                    index: 5,
                    vertex_count: 4,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("test.ply"), "{err}");

        let err = ply(ascii_ply("3 0 -1 2\n", 1).as_bytes()).unwrap_err();
        assert!(
            matches!(
                err,
                LoadError::NegativeFaceIndex {
                    face: 0,
                    index: -1,
                    ..
                }
            ),
            "{err}"
        );

        let err = ply(ascii_ply("2 0 1\n", 1).as_bytes()).unwrap_err();
        assert!(
            matches!(
                err,
                LoadError::DegenerateFace {
                    face: 0,
                    count: 2,
                    ..
                }
            ),
            "{err}"
        );

        // Fewer face lines than declared.
        let err = ply(ascii_ply("3 0 1 2\n", 2).as_bytes()).unwrap_err();
        assert!(matches!(err, LoadError::Ply { .. }), "{err}");

        // Huge list length in binary.
        let mut b = le_header(4, 1);
        for _ in 0..4 {
            b.extend_from_slice(&[0u8; 24]);
            b.push(0);
        }
        b.push(255);
        b.extend_from_slice(&0i32.to_le_bytes());
        assert!(matches!(ply(&b).unwrap_err(), LoadError::Ply { .. }));
    }

    #[test]
    fn ply_without_faces_gives_no_triangles() {
        let src = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n\
property float z\nend_header\n0 0 0\n1 2 3\n";
        let m = ply(src.as_bytes()).unwrap();
        assert_eq!(m.mesh.positions.len(), 2);
        assert!(m.mesh.triangles.is_empty());
        assert_eq!(m.source_faces, 0);
        assert!(!m.fan_triangulated);
    }

    #[test]
    fn ply_bad_headers() {
        assert!(matches!(ply(b"").unwrap_err(), LoadError::Ply { .. }));
        assert!(matches!(
            ply(b"\x00\x01garbage\xff\xfe").unwrap_err(),
            LoadError::Ply { .. }
        ));
        assert!(matches!(
            ply(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n").unwrap_err(),
            LoadError::Ply { .. }
        ));
        assert!(matches!(
            ply(b"ply\nelement vertex 0\nproperty float x\nend_header\n").unwrap_err(),
            LoadError::Ply { .. }
        ));

        let no_z = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
property float y\nend_header\n0 0\n";
        let err = ply(no_z.as_bytes()).unwrap_err();
        assert!(
            matches!(err, LoadError::MissingVertexProperty { property: "z", .. }),
            "{err}"
        );

        let no_vertex = "ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n0\n";
        assert!(matches!(
            ply(no_vertex.as_bytes()).unwrap_err(),
            LoadError::MissingVertexElement { .. }
        ));

        let list_x = "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\n\
property float y\nproperty float z\nend_header\n1 0 0 0\n";
        assert!(matches!(
            ply(list_x.as_bytes()).unwrap_err(),
            LoadError::UnsupportedPropertyType { .. }
        ));

        let float_faces = "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n\
property float y\nproperty float z\nelement face 0\nproperty list uchar float vertex_indices\n\
end_header\n";
        assert!(matches!(
            ply(float_faces.as_bytes()).unwrap_err(),
            LoadError::UnsupportedPropertyType { .. }
        ));

        let no_indices = "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n\
property float y\nproperty float z\nelement face 0\nproperty int flags\nend_header\n";
        assert!(matches!(
            ply(no_indices.as_bytes()).unwrap_err(),
            LoadError::MissingFaceIndices { .. }
        ));

        // Counts that do not fit, or that the data does not back.
        let huge = "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\n\
property float x\nproperty float y\nproperty float z\nend_header\n";
        assert!(matches!(
            ply(huge.as_bytes()).unwrap_err(),
            LoadError::TooManyVertices { .. }
        ));
        let mut big = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n\
property float x\nproperty float y\nproperty float z\nend_header\n"
            .as_bytes()
            .to_vec();
        big.extend_from_slice(&[0u8; 12]);
        assert!(matches!(ply(&big).unwrap_err(), LoadError::Ply { .. }));
        let empty_elements = "ply\nformat binary_little_endian 1.0\nelement nothing 99999999999\n\
element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
        assert!(ply(empty_elements.as_bytes())
            .unwrap()
            .mesh
            .positions
            .is_empty());
    }

    #[test]
    fn obj_quad_and_triangle() {
        let src = "# a quad and a triangle\n\
v 0 0 0\n\
v 1 0 0\n\
v 1 1 0\n\
v 0 1 0\n\
v 2 0 0\n\
o second\n\
f 1 2 3 4\n\
f 2 5 3\n";
        let m = obj(src).unwrap();
        assert_eq!(m.format, "obj");
        assert_eq!(m.mesh.positions.len(), 5);
        assert_eq!(m.mesh.positions[4], [2.0, 0.0, 0.0]);
        assert_eq!(m.mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [1, 4, 2]]);
        assert_eq!(m.source_faces, 2);
        assert!(m.fan_triangulated);
    }

    #[test]
    fn obj_keeps_file_vertex_order_across_groups() {
        // tobj alone would drop vertex 0 and renumber per group by first use.
        let src = "v 0 0 0\n\
v 1 0 0\n\
v 0 1 0\n\
v 0 0 1\n\
vt 0 0\n\
vn 0 0 1\n\
g a\n\
usemtl red\n\
f 4 3 2\n\
g b\n\
usemtl\n\
f -1 -2 -3\n\
f 2/1/1 3//1 4/1\n\
l 1 2 3\n";
        let m = obj(src).unwrap();
        assert_eq!(
            m.mesh.positions,
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0]
            ]
        );
        assert_eq!(m.mesh.triangles, vec![[3, 2, 1], [3, 2, 1], [1, 2, 3]]);
        assert_eq!(m.source_faces, 3);
        assert!(!m.fan_triangulated);
    }

    #[test]
    fn obj_vertex_variants() {
        let src = "\u{feff}v 2 4 6 2\r\n\
v 1 2 3 0.5 0.5 0.5 # coloured, with a comment\r\n\
v 0 0 1\r\n\
# caf\u{e9}\r\n\
f 1 2 3\r\n";
        let m = obj(src).unwrap();
        assert_eq!(
            m.mesh.positions,
            vec![[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 0.0, 1.0]]
        );
        assert_eq!(m.mesh.triangles, vec![[0, 1, 2]]);

        // Invalid UTF-8 in a comment is tolerated.
        let bytes = b"# caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec();
        let m = load_obj_from_reader(&mut Cursor::new(&bytes[..]), "latin1.obj").unwrap();
        assert_eq!(m.mesh.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn obj_errors() {
        let err = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n").unwrap_err();
        match &err {
            LoadError::ObjFaceIndexOutOfRange {
                face,
                written,
                vertex_count,
                ..
            } => {
                assert_eq!(
                    (*face, written.as_str(), *vertex_count),
                    (1, "7", 3),
                    "{err}"
                );
            }
            _ => panic!("unexpected error {err}"),
        }
        assert!(err.to_string().contains("test.obj"), "{err}");

        let err = obj("v 0 0 0\nv 1 0 0\nf 1 2 3 -9\n").unwrap_err();
        assert!(
            matches!(err, LoadError::ObjFaceIndexOutOfRange { face: 0, .. }),
            "{err}"
        );

        let err = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n").unwrap_err();
        assert!(
            matches!(
                err,
                LoadError::DegenerateFace {
                    face: 1,
                    count: 2,
                    ..
                }
            ),
            "{err}"
        );

        let err = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf\n").unwrap_err();
        assert!(
            matches!(
                err,
                LoadError::DegenerateFace {
                    face: 0,
                    count: 0,
                    ..
                }
            ),
            "{err}"
        );

        let err = obj("v 1e39 0 0\n").unwrap_err();
        assert!(
            matches!(err, LoadError::NonFiniteCoordinate { vertex: 0, .. }),
            "{err}"
        );

        assert!(matches!(
            obj("v 1 2 banana\n").unwrap_err(),
            LoadError::Obj { .. }
        ));
        assert!(matches!(obj("v 1 2\n").unwrap_err(), LoadError::Obj { .. }));
        assert!(matches!(
            obj("v 0 0 0\nf 1 x 1\n").unwrap_err(),
            LoadError::Obj { .. }
        ));
    }

    #[test]
    fn obj_empty_and_garbage_never_panic() {
        let m = obj("").unwrap();
        assert!(m.mesh.positions.is_empty() && m.mesh.triangles.is_empty());

        let base =
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\ng x\nf 1 2 3 4\nf -1 -2 -3\nf 1/1 2/2 3/3\n";
        for cut in 0..=base.len() {
            let _ = obj(&base[..cut]);
        }
        let mut state: u64 = 12345;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as usize
        };
        let alphabet = b"vf 0123456789-/.\n#eg";
        for _ in 0..300 {
            let mut data = base.as_bytes().to_vec();
            for _ in 0..1 + next() % 3 {
                let at = next() % data.len();
                data[at] = alphabet[next() % alphabet.len()];
            }
            let _ = load_obj_from_reader(&mut Cursor::new(&data[..]), "fuzz.obj");
        }
    }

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
    fn loads_ipc_toolkit_bunny() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../shared/data/external/ipc-toolkit-tests-data/bunny.ply"
        ));
        if !path.exists() {
            eprintln!("skipping: {} is missing", path.display());
            return;
        }
        let m = load_mesh(path).unwrap();
        assert_eq!(m.format, "ply");
        assert_eq!(m.mesh.positions.len(), 2503);
        assert_eq!(m.mesh.triangles.len(), 5002);
        assert_eq!(m.source_faces, 5002);
        assert!(!m.fan_triangulated);
        assert!(m
            .mesh
            .triangles
            .iter()
            .flatten()
            .all(|&i| (i as usize) < 2503));
    }

    #[test]
    fn loads_big_endian_cloth_frame() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../shared/data/external/scalable-ccd-sample/cloth-ball/frames/cloth_ball92.ply"
        ));
        if !path.exists() {
            eprintln!("skipping: {} is missing", path.display());
            return;
        }
        let m = load_mesh(path).unwrap();
        assert_eq!(m.mesh.positions.len(), 46598);
        assert_eq!(m.mesh.triangles.len(), 92230);
        assert!(m
            .mesh
            .triangles
            .iter()
            .flatten()
            .all(|&i| (i as usize) < 46598));
    }
}
