//! The OBJ reader on arbitrary bytes (decoded as `read_obj` does): never a panic, and what
//! it accepts is self-consistent (indices in range, counts adding up).
#![no_main]
use cagecast::io::obj::parse_obj;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(mesh) = parse_obj(&text) {
        let corners: usize = mesh.face_counts.iter().map(|&c| c as usize).sum();
        assert_eq!(corners, mesh.face_indices.len());
        assert!(mesh.face_counts.iter().all(|&c| c >= 3));
        assert!(mesh
            .face_indices
            .iter()
            .all(|&i| (i as usize) < mesh.positions.len()));
        for object in &mesh.objects {
            assert!(object.first_face + object.face_count <= mesh.face_counts.len());
        }
        // Whatever it reads, validation answers with a result, never a panic.
        let _ = cagecast::mesh::Mesh::from_polygons(
            &mesh.positions,
            &mesh.face_counts,
            &mesh.face_indices,
        );
    }
});
