//! The PLY reader: `ply-rs-bw`'s parser into the two element types below.

use std::io::BufRead;

use ply_rs::parser::{ParseError, Parser, Reader};
use ply_rs::ply::{
    ElementDef, Encoding, Header, Property, PropertyAccess, PropertyAccessResult, PropertyType,
    ScalarType,
};
use selvedge::Mesh;

use super::{finite_position, push_face, LoadError, LoadedMesh};

/// x, y and z of one `vertex` element, of any scalar type; other properties are ignored.
#[derive(Default)]
struct Vertex([f64; 3]);

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Self::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let axis = match name {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return PropertyAccessResult::Ignored,
        };
        self.0[axis] = match property {
            Property::Double(v) => v,
            other => match other.to_f32_lossy() {
                Some(v) => f64::from(v),
                None => return PropertyAccessResult::UnsupportedType,
            },
        };
        PropertyAccessResult::Set
    }
}

fn is_index_list(name: &str) -> bool {
    name == "vertex_indices" || name == "vertex_index"
}

/// The corner list (`vertex_indices` or `vertex_index`, of any integer type) of one `face`.
#[derive(Default)]
struct Face(Vec<i64>);

impl PropertyAccess for Face {
    fn new() -> Self {
        Self::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        fn widen<T: Into<i64>>(list: Vec<T>) -> Vec<i64> {
            list.into_iter().map(Into::into).collect()
        }
        if !is_index_list(name) {
            return PropertyAccessResult::Ignored;
        }
        self.0 = match property {
            Property::ListChar(list) => widen(list),
            Property::ListUChar(list) => widen(list),
            Property::ListShort(list) => widen(list),
            Property::ListUShort(list) => widen(list),
            Property::ListInt(list) => widen(list),
            Property::ListUInt(list) => widen(list),
            _ => return PropertyAccessResult::UnsupportedType,
        };
        PropertyAccessResult::Set
    }
}

/// Any other element: parsed (to advance the stream) and dropped.
struct Skip;

impl PropertyAccess for Skip {
    fn new() -> Self {
        Skip
    }
}

fn read_element<E: PropertyAccess, R: BufRead>(
    reader: &mut Reader<R>,
    def: &ElementDef,
    header: &Header,
    name: &str,
) -> Result<Vec<E>, LoadError> {
    Parser::<E>::new()
        .read_payload_for_element(reader, def, header)
        .map_err(ply_error(name, format!("element \"{}\"", def.name)))
}

fn ply_error(name: &str, context: String) -> impl FnOnce(ParseError) -> LoadError + '_ {
    move |source| LoadError::Ply {
        path: name.to_owned(),
        context,
        source,
    }
}

/// Everything the header can tell about the file being unusable, before any payload is read.
fn check_header(header: &Header, name: &str) -> Result<(), LoadError> {
    let path = || name.to_owned();
    let unsupported = |element: &str, property: &str, found: &PropertyType, expected| {
        LoadError::UnsupportedPropertyType {
            path: path(),
            element: element.to_owned(),
            property: property.to_owned(),
            found: format!("{found:?}"),
            expected,
        }
    };
    let vertex = header
        .elements
        .get("vertex")
        .ok_or_else(|| LoadError::MissingVertexElement { path: path() })?;
    for axis in ["x", "y", "z"] {
        let property = vertex.properties.get(axis);
        let property = property.ok_or_else(|| LoadError::MissingVertexProperty {
            path: path(),
            property: axis,
        })?;
        if let PropertyType::List(..) = property.data_type {
            let expected = "a scalar (float or double)";
            return Err(unsupported("vertex", axis, &property.data_type, expected));
        }
    }
    if u32::try_from(vertex.count).is_err() {
        return Err(LoadError::TooManyVertices {
            path: path(),
            count: vertex.count,
        });
    }
    let Some(face) = header.elements.get("face") else {
        return Ok(());
    };
    let list = match (
        face.properties.get("vertex_indices"),
        face.properties.get("vertex_index"),
    ) {
        (Some(p), None) | (None, Some(p)) => p,
        (None, None) => return Err(LoadError::MissingFaceIndices { path: path() }),
        (Some(_), Some(_)) => {
            return Err(LoadError::Malformed {
                path: path(),
                message:
                    "the PLY element \"face\" has both \"vertex_indices\" and \"vertex_index\""
                        .to_owned(),
            })
        }
    };
    match &list.data_type {
        PropertyType::List(_, ScalarType::Float | ScalarType::Double) | PropertyType::Scalar(_) => {
            Err(unsupported(
                "face",
                &list.name,
                &list.data_type,
                "a list of integers",
            ))
        }
        PropertyType::List(..) => Ok(()),
    }
}

/// Loads a PLY (ascii, binary little- or big-endian) from a reader. `name` is used in error
/// messages.
///
/// Uses the element `vertex` (properties `x`, `y`, `z` of any scalar type, in any order, others
/// ignored; doubles are rounded to f32) and the element `face` (list property `vertex_indices` or
/// `vertex_index` of any integer type; a negative index is out of range). Other elements are ignored;
/// elements after both `vertex` and `face` are not even read. No `face` element gives a mesh
/// without triangles.
pub fn load_ply_from_reader<R: BufRead>(r: &mut R, name: &str) -> Result<LoadedMesh, LoadError> {
    let mut reader = Reader::new(r);
    let header = Parser::<Skip>::new()
        .read_header(&mut reader)
        .map_err(ply_error(name, "header".to_owned()))?;
    check_header(&header, name)?;

    // The payload, element by element in header order.
    let wants_faces = header.elements.contains_key("face");
    let (mut vertices, mut faces) = (None, None);
    for (element, def) in &header.elements {
        if vertices.is_some() && (faces.is_some() || !wants_faces) {
            break;
        }
        match element.as_str() {
            "vertex" => {
                vertices = Some(read_element::<Vertex, _>(&mut reader, def, &header, name)?)
            }
            "face" => faces = Some(read_element::<Face, _>(&mut reader, def, &header, name)?),
            // Takes no bytes in binary: don't loop over a possibly huge count.
            _ if def.properties.is_empty() && header.encoding != Encoding::Ascii => {}
            _ => drop(read_element::<Skip, _>(&mut reader, def, &header, name)?),
        }
    }

    let positions = (vertices.unwrap_or_default().into_iter().enumerate())
        .map(|(i, Vertex(p))| finite_position(name, i, p))
        .collect::<Result<Vec<_>, _>>()?;
    let vertex_count = positions.len();
    let faces = faces.unwrap_or_default();
    let mut triangles = Vec::with_capacity(faces.len());
    let mut fan_triangulated = false;
    let mut corners = Vec::new();
    for (face, Face(list)) in faces.iter().enumerate() {
        corners.clear();
        for &index in list {
            let corner = u32::try_from(index)
                .ok()
                .filter(|&i| (i as usize) < vertex_count);
            corners.push(corner.ok_or_else(|| LoadError::FaceIndexOutOfRange {
                path: name.to_owned(),
                face,
                index,
                vertex_count,
            })?);
        }
        fan_triangulated |= push_face(name, face, &corners, &mut triangles)?;
    }

    Ok(LoadedMesh {
        mesh: Mesh::new(positions, triangles),
        source_faces: faces.len(),
        fan_triangulated,
        format: "ply",
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_io::load_mesh;
    use std::io::Cursor;
    use std::path::Path;

    fn ply(bytes: &[u8]) -> Result<LoadedMesh, LoadError> {
        load_ply_from_reader(&mut Cursor::new(bytes), "test.ply")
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
                LoadError::FaceIndexOutOfRange {
                    face: 0,
                    index: -1,
                    vertex_count: 4,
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
    fn loads_ipc_toolkit_bunny() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/external/ipc-toolkit-tests-data/bunny.ply"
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
            "/../../../shared/data/external/scalable-ccd-sample/cloth-ball/frames/cloth_ball92.ply"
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
