//! The OBJ reader: `v` and `f` lines, read directly so that indices stay the file's own.

use std::io::BufRead;
use std::num::IntErrorKind;

use selvedge::Mesh;

use super::{finite_position, push_face, LoadError, LoadedMesh};

/// Loads an OBJ from a reader. `name` is used in error messages.
///
/// Reads the `v` lines (`x y z`, `x y z w`, divided by `w` as tobj does, or `x y z r g b`) and the
/// `f` lines (corners `v`, `v/vt`, `v//vn` or `v/vt/vn`; `v` 1-based, or negative = relative to
/// the `v` lines above). All objects and groups share the file's one vertex numbering, so indices
/// are file-order indices as they are; a positive index may name a `v` line further down. Every
/// other statement (`vt`, `vn`, `l`, `p`, `o`, `g`, `usemtl`, ...) and everything after a `#` is
/// ignored. Invalid UTF-8 is tolerated (it can only matter inside numbers, which then fail).
pub fn load_obj_from_reader<R: BufRead>(r: &mut R, name: &str) -> Result<LoadedMesh, LoadError> {
    let mut bytes = Vec::new();
    r.read_to_end(&mut bytes).map_err(|source| LoadError::Io {
        path: name.to_owned(),
        source,
    })?;
    let text = String::from_utf8_lossy(&bytes);
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let syntax = |line: usize, message: String| LoadError::ObjSyntax {
        path: name.to_owned(),
        line,
        message,
    };

    let mut positions = Vec::new();
    // `f` lines as (line number, number of `v` lines above, the statement), resolved once the
    // number of vertices is known.
    let mut faces: Vec<(usize, usize, &str)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let statement = raw.find('#').map_or(raw, |end| &raw[..end]);
        let mut words = statement.split_whitespace();
        match words.next() {
            Some("v") => {
                let p = parse_vertex(words).map_err(|m| syntax(i + 1, m))?;
                positions.push(finite_position(name, positions.len(), p)?);
            }
            Some("f") => faces.push((i + 1, positions.len(), statement)),
            _ => {}
        }
    }
    let vertex_count = positions.len();
    if u32::try_from(vertex_count).is_err() {
        return Err(LoadError::TooManyVertices {
            path: name.to_owned(),
            count: vertex_count,
        });
    }

    let mut triangles = Vec::with_capacity(faces.len());
    let mut fan_triangulated = false;
    let mut corners = Vec::new();
    for (face, &(line, above, statement)) in faces.iter().enumerate() {
        corners.clear();
        for written in statement.split_whitespace().skip(1) {
            let index = parse_corner(written).map_err(|m| syntax(line, m))?;
            let resolved = if index < 0 {
                above as i64 + index
            } else {
                index - 1
            };
            match u32::try_from(resolved) {
                Ok(v) if (v as usize) < vertex_count => corners.push(v),
                _ => {
                    return Err(LoadError::ObjFaceIndexOutOfRange {
                        path: name.to_owned(),
                        line,
                        face,
                        written: written.to_owned(),
                        vertex_count,
                    })
                }
            }
        }
        fan_triangulated |= push_face(name, face, &corners, &mut triangles)?;
    }

    Ok(LoadedMesh {
        mesh: Mesh::new(positions, triangles),
        source_faces: faces.len(),
        fan_triangulated,
        format: "obj",
    })
}

/// The position of a `v` line (the words after `v`).
fn parse_vertex<'a>(words: impl Iterator<Item = &'a str>) -> Result<[f64; 3], String> {
    let mut values = [0.0f64; 6];
    let mut count = 0;
    for word in words {
        let value = word
            .parse()
            .map_err(|_| format!("{word:?} is not a number (in a `v` line)"))?;
        if let Some(slot) = values.get_mut(count) {
            *slot = value;
        }
        count += 1;
    }
    let [x, y, z, w, ..] = values;
    match count {
        3 | 6 => Ok([x, y, z]),
        4 if w != 0.0 => Ok([x / w, y / w, z / w]),
        4 => Err("a `v` line with w = 0".to_owned()),
        _ => Err(format!(
            "a `v` line needs `x y z`, `x y z w` or `x y z r g b`; this one has {count} numbers"
        )),
    }
}

/// The vertex index of a face corner (`v`, `v/vt`, `v//vn` or `v/vt/vn`) as written: 1-based, or
/// negative. An index with too many digits for `i64` comes back as `i64::MAX`, out of any range.
fn parse_corner(corner: &str) -> Result<i64, String> {
    let mut parts = corner.split('/');
    let vertex = parts.next().unwrap_or_default();
    let rest_ok =
        parts.clone().count() <= 2 && parts.all(|p| p.is_empty() || p.parse::<i64>().is_ok());
    match vertex.parse::<i64>() {
        Ok(index) if rest_ok => Ok(index),
        Err(e)
            if rest_ok
                && matches!(
                    e.kind(),
                    IntErrorKind::PosOverflow | IntErrorKind::NegOverflow
                ) =>
        {
            Ok(i64::MAX)
        }
        _ => Err(format!(
            "face corner {corner:?} is not `v`, `v/vt`, `v//vn` or `v/vt/vn` with integer indices"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    fn obj(text: &str) -> Result<LoadedMesh, LoadError> {
        load_obj_from_reader(&mut Cursor::new(text.as_bytes()), "test.obj")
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
        // tobj would drop vertex 0 and renumber per group by first use.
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
    fn obj_relative_and_forward_indices() {
        // Relative indices count the `v` lines above the face; positive ones may look ahead.
        let src = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nf 1 2 4\nv 0 0 1\nf -1 -2 -3\n";
        let m = obj(src).unwrap();
        assert_eq!(m.mesh.triangles, vec![[0, 1, 2], [0, 1, 3], [3, 2, 1]]);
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
                line,
                face,
                written,
                vertex_count,
                ..
            } => {
                assert_eq!(
                    (*line, *face, written.as_str(), *vertex_count),
                    (5, 1, "7", 3),
                    "{err}"
                );
            }
            _ => panic!("unexpected error {err}"),
        }
        assert!(err.to_string().starts_with("test.obj:5: face 1"), "{err}");

        for bad in ["f 1 2 3 -9", "f 1 2 0", "f 1 2 99999999999999999999999/1"] {
            let err = obj(&format!("v 0 0 0\nv 1 0 0\n{bad}\n")).unwrap_err();
            assert!(
                matches!(
                    err,
                    LoadError::ObjFaceIndexOutOfRange {
                        face: 0,
                        line: 3,
                        ..
                    }
                ),
                "{bad}: {err}"
            );
        }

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
        let err = obj("v 0 0 0\nv nan 0 0\n").unwrap_err();
        assert!(
            matches!(err, LoadError::NonFiniteCoordinate { vertex: 1, .. }),
            "{err}"
        );

        for (src, line) in [
            ("v 1 2 banana\n", 1),
            ("v 1 2\n", 1),
            ("v 1 2 3 4 5\n", 1),
            ("# w = 0\nv 1 2 3 0\n", 2),
            ("v 0 0 0\nf 1 x 1\n", 2),
            ("v 0 0 0\nf 1 1/x 1\n", 2),
            ("v 0 0 0\nf 1 1/1/1/1 1\n", 2),
        ] {
            let err = obj(src).unwrap_err();
            assert!(
                matches!(err, LoadError::ObjSyntax { line: l, .. } if l == line),
                "{src:?}: {err}"
            );
            assert!(err.to_string().starts_with("test.obj:"), "{err}");
        }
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
}
