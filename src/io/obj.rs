//! Wavefront OBJ: polygons of any size, `v/vt/vn` index forms, negative (relative) indices,
//! and `o`/`g` objects kept as named face ranges. Only positions and faces are read.

use glam::DVec3;
use std::fmt::Write as _;

/// A polygon mesh as DCCs hand it over: positions, per-face vertex counts, flat indices.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PolygonMesh {
    pub positions: Vec<DVec3>,
    /// Number of corners of each face.
    pub face_counts: Vec<u32>,
    /// Zero-based vertex indices of all faces, face after face.
    pub face_indices: Vec<u32>,
    /// Named objects (`o`) or groups (`g`) in file order, each a contiguous range of faces.
    pub objects: Vec<ObjObject>,
}

impl PolygonMesh {
    /// The triangles of faces `faces`, each polygon split as a fan from its first corner (for
    /// drawing; a skin is triangulated by [`crate::mesh::Mesh::from_polygons`]).
    pub fn fan_triangles(&self, faces: std::ops::Range<usize>) -> Vec<[u32; 3]> {
        let offsets = face_offsets(&self.face_counts);
        faces
            .flat_map(|f| {
                let corners = &self.face_indices[offsets[f]..offsets[f + 1]];
                (1..corners.len().saturating_sub(1))
                    .map(move |i| [corners[0], corners[i], corners[i + 1]])
            })
            .collect()
    }
}

/// A named, contiguous range of faces.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjObject {
    pub name: String,
    pub first_face: usize,
    pub face_count: usize,
}

/// What is wrong with an OBJ file, with its line number (1-based).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjError {
    pub line: usize,
    pub message: String,
}

impl std::fmt::Display for ObjError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "OBJ line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for ObjError {}

/// Parses OBJ text.
pub fn parse_obj(text: &str) -> Result<PolygonMesh, ObjError> {
    let mut mesh = PolygonMesh::default();
    for (line_index, raw_line) in text_lines(text).enumerate() {
        let line = line_index + 1;
        let content = raw_line.split('#').next().unwrap_or("").trim();
        let mut words = content.split_ascii_whitespace();
        match words.next() {
            Some("v") => mesh.positions.push(parse_position(words, line)?),
            Some("f") => parse_face(words, line, &mut mesh)?,
            Some("o") | Some("g") => {
                let name = words.collect::<Vec<_>>().join(" ");
                start_object(&mut mesh, name);
            }
            _ => {}
        }
    }
    close_last_object(&mut mesh);
    Ok(mesh)
}

/// The lines of `text`, ended by LF, CR LF or a lone CR (old Mac files), without a leading
/// byte order mark.
fn text_lines(text: &str) -> impl Iterator<Item = &str> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let current = rest?;
        match current.find(['\n', '\r']) {
            Some(end) => {
                let skip = if current[end..].starts_with("\r\n") {
                    2
                } else {
                    1
                };
                rest = Some(&current[end + skip..]).filter(|r| !r.is_empty());
                Some(&current[..end])
            }
            None => {
                rest = None;
                Some(current)
            }
        }
    })
}

/// Reads and parses an OBJ file; errors name the file. Bytes that are not UTF-8 (a Latin-1
/// comment, say) are read as U+FFFD: harmless in comments and names, and a number or
/// index holding one is reported with its line.
pub fn read_obj(path: &std::path::Path) -> Result<PolygonMesh, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_obj(&String::from_utf8_lossy(&bytes)).map_err(|e| format!("{}: {e}", path.display()))
}

fn parse_position<'a>(
    words: impl Iterator<Item = &'a str>,
    line: usize,
) -> Result<DVec3, ObjError> {
    let values: Vec<&str> = words.take(3).collect();
    if values.len() < 3 {
        return Err(ObjError {
            line,
            message: "a vertex needs three coordinates".into(),
        });
    }
    let mut xyz = [0.0; 3];
    for (slot, word) in xyz.iter_mut().zip(&values) {
        *slot = word.parse::<f64>().map_err(|_| ObjError {
            line,
            message: format!("'{word}' is not a number"),
        })?;
    }
    Ok(DVec3::from_array(xyz))
}

fn parse_face<'a>(
    words: impl Iterator<Item = &'a str>,
    line: usize,
    mesh: &mut PolygonMesh,
) -> Result<(), ObjError> {
    let mut count = 0u32;
    for word in words {
        let index_text = word.split('/').next().unwrap_or("");
        let index: i64 = index_text.parse().map_err(|_| ObjError {
            line,
            message: format!("'{word}' is not a vertex index"),
        })?;
        let resolved = resolve_index(index, mesh.positions.len()).ok_or_else(|| ObjError {
            line,
            message: format!("vertex index {index} is out of range"),
        })?;
        mesh.face_indices.push(resolved);
        count += 1;
    }
    if count < 3 {
        return Err(ObjError {
            line,
            message: format!("a face needs at least 3 corners, this one has {count}"),
        });
    }
    mesh.face_counts.push(count);
    Ok(())
}

/// OBJ indices are 1-based; negative ones count back from the last vertex read so far.
fn resolve_index(index: i64, vertices_so_far: usize) -> Option<u32> {
    let zero_based = match index {
        i if i > 0 => i - 1,
        i if i < 0 => vertices_so_far as i64 + i,
        _ => return None,
    };
    if zero_based < 0 || zero_based >= vertices_so_far as i64 || zero_based > u32::MAX as i64 {
        return None;
    }
    Some(zero_based as u32)
}

fn start_object(mesh: &mut PolygonMesh, name: String) {
    close_last_object(mesh);
    let first_face = mesh.face_counts.len();
    mesh.objects.push(ObjObject {
        name,
        first_face,
        face_count: 0,
    });
}

fn close_last_object(mesh: &mut PolygonMesh) {
    let faces = mesh.face_counts.len();
    if let Some(last) = mesh.objects.last_mut() {
        last.face_count = faces - last.first_face;
    }
    // An object that received no faces (for example `g` before `o`) carries no geometry.
    if mesh.objects.last().is_some_and(|o| o.face_count == 0) && faces > 0 {
        mesh.objects.pop();
    }
}

/// Formats a polygon mesh as OBJ text with full f64 round-trip precision.
/// `header` becomes a leading comment line when not empty.
pub fn format_obj(mesh: &PolygonMesh, header: &str) -> String {
    let mut text = String::with_capacity(mesh.positions.len() * 48 + mesh.face_indices.len() * 8);
    if !header.is_empty() {
        let _ = writeln!(text, "# {header}");
    }
    for p in &mesh.positions {
        let _ = writeln!(text, "v {:?} {:?} {:?}", p.x, p.y, p.z);
    }
    let offsets = face_offsets(&mesh.face_counts);
    let write_faces = |text: &mut String, faces: std::ops::Range<usize>| {
        for face in faces {
            text.push('f');
            for &index in &mesh.face_indices[offsets[face]..offsets[face + 1]] {
                let _ = write!(text, " {}", index + 1);
            }
            text.push('\n');
        }
    };
    if mesh.objects.is_empty() {
        write_faces(&mut text, 0..mesh.face_counts.len());
    } else {
        for object in &mesh.objects {
            let _ = writeln!(text, "o {}", object.name);
            write_faces(
                &mut text,
                object.first_face..object.first_face + object.face_count,
            );
        }
    }
    text
}

/// Start offset of each face in the flat index array, plus the total at the end.
pub fn face_offsets(face_counts: &[u32]) -> Vec<usize> {
    let mut offsets = Vec::with_capacity(face_counts.len() + 1);
    let mut total = 0usize;
    offsets.push(0);
    for &count in face_counts {
        total += count as usize;
        offsets.push(total);
    }
    offsets
}

/// A triangle mesh as a polygon mesh, for writing.
pub fn triangles_to_polygons(positions: &[DVec3], triangles: &[[u32; 3]]) -> PolygonMesh {
    PolygonMesh {
        positions: positions.to_vec(),
        face_counts: vec![3; triangles.len()],
        face_indices: triangles.iter().flatten().copied().collect(),
        objects: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_bytes(name: &str, bytes: &[u8]) -> Result<PolygonMesh, String> {
        let folder = std::env::temp_dir().join(format!("cagecast-obj-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let path = folder.join(name);
        std::fs::write(&path, bytes).unwrap();
        let result = read_obj(&path);
        std::fs::remove_file(&path).unwrap();
        result
    }

    #[test]
    fn a_latin1_byte_in_a_comment_is_harmless_and_elsewhere_names_its_line() {
        let mesh = read_bytes(
            "latin1.obj",
            b"# caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        assert_eq!(mesh.face_counts, vec![3]);
        let error = read_bytes("latin1-bad.obj", b"v 0 0 0\nv 1 0 0\xe9\n").unwrap_err();
        assert!(error.contains("latin1-bad.obj: OBJ line 2:"), "{error}");
    }

    #[test]
    fn cr_only_and_crlf_line_endings_are_read_with_their_line_numbers() {
        for ending in ["\r", "\r\n", "\n"] {
            let text = ["v 0 0 0", "v 1 0 0", "v 0 1 0", "f 1 2 3", "f 1 2 x"].join(ending);
            let error = parse_obj(&text).unwrap_err();
            assert_eq!(error.line, 5, "ending {ending:?}");
            let mesh = parse_obj(&text[..text.rfind('f').unwrap()]).unwrap();
            assert_eq!((mesh.positions.len(), mesh.face_counts.len()), (3, 1));
        }
        assert_eq!(parse_obj("\u{feff}v 0 0 0\n").unwrap().positions.len(), 1);
    }

    #[test]
    fn fan_triangles_split_the_faces_of_a_range_from_their_first_corner() {
        let mesh =
            parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n").unwrap();
        assert_eq!(
            mesh.fan_triangles(0..2),
            vec![[0, 1, 2], [0, 2, 3], [1, 4, 2]]
        );
        assert_eq!(mesh.fan_triangles(1..2), vec![[1, 4, 2]]);
    }

    #[test]
    fn reads_index_forms_negative_indices_and_objects() {
        let text = "# c\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\no first\nf 1/1/1 2//2 3\ng second\nf -4 -3 -2 -1\n";
        let mesh = parse_obj(text).unwrap();
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.face_counts, vec![3, 4]);
        assert_eq!(mesh.face_indices, vec![0, 1, 2, 0, 1, 2, 3]);
        assert_eq!(
            mesh.objects,
            vec![
                ObjObject {
                    name: "first".into(),
                    first_face: 0,
                    face_count: 1
                },
                ObjObject {
                    name: "second".into(),
                    first_face: 1,
                    face_count: 1
                },
            ]
        );
    }

    #[test]
    fn reports_bad_lines_with_their_number() {
        assert_eq!(parse_obj("v 0 0\n").unwrap_err().line, 1);
        assert_eq!(
            parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
                .unwrap_err()
                .line,
            4
        );
        assert!(parse_obj("v 0 0 0\nf 1 1\n")
            .unwrap_err()
            .message
            .contains("at least 3"));
        assert!(parse_obj("v a 0 0\n").unwrap_err().message.contains("'a'"));
        assert!(parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").is_err());
    }

    #[test]
    fn format_then_parse_round_trips_exactly() {
        let mut mesh = parse_obj(
            "v 0.1 0.2 0.3\nv 1e-17 -5 7\nv 3 2 1\nv 9 9 9\no a\nf 1 2 3\no b\nf 1 3 4 2\n",
        )
        .unwrap();
        mesh.positions[0].x = 1.0 / 3.0;
        let again = parse_obj(&format_obj(&mesh, "header")).unwrap();
        assert_eq!(again, mesh);
    }

    #[test]
    fn reads_the_bundled_template() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/makehuman/template.obj");
        let mesh = read_obj(&path).unwrap();
        assert_eq!(mesh.positions.len(), 13_380);
        assert_eq!(mesh.face_counts.len(), 13_378);
    }
}
