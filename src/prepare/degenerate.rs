//! Degenerate faces: corners repeated one after the other (as welding leaves them) are
//! merged; a face left with fewer than three corners, or with no area, is dropped.

use crate::mesh::polygon_is_degenerate;
use glam::DVec3;

/// Polygons after cleaning, each with the input face it came from.
#[derive(Debug, Clone, Default)]
pub struct Polygons {
    pub counts: Vec<u32>,
    pub indices: Vec<u32>,
    /// Input face of each polygon (`u32::MAX` for a cap).
    pub source: Vec<u32>,
}

impl Polygons {
    pub fn len(&self) -> usize {
        self.counts.len()
    }

    pub fn is_empty(&self) -> bool {
        self.counts.is_empty()
    }

    /// Start of each polygon's corners in `indices`, and the total at the end.
    pub fn offsets(&self) -> Vec<usize> {
        let mut offsets = Vec::with_capacity(self.counts.len() + 1);
        offsets.push(0);
        for &c in &self.counts {
            offsets.push(offsets.last().copied().unwrap_or(0) + c as usize);
        }
        offsets
    }

    pub fn push(&mut self, corners: &[u32], source: u32) {
        self.counts.push(corners.len() as u32);
        self.indices.extend_from_slice(corners);
        self.source.push(source);
    }
}

/// Remaps the faces' corners through `vertex_map`, merges repeated consecutive corners and
/// drops degenerate faces (see [`crate::mesh::polygon_is_degenerate`]). Returns the kept
/// polygons and the input faces dropped.
pub fn drop_degenerate_faces(
    positions: &[DVec3],
    face_counts: &[u32],
    face_indices: &[u32],
    vertex_map: &[u32],
    min_area: f64,
) -> (Polygons, Vec<u32>) {
    let mut kept = Polygons::default();
    let mut dropped = Vec::new();
    let mut corners: Vec<u32> = Vec::with_capacity(8);
    let mut start = 0usize;
    for (face, &count) in face_counts.iter().enumerate() {
        corners.clear();
        for &v in &face_indices[start..start + count as usize] {
            let v = vertex_map[v as usize];
            if corners.last() != Some(&v) {
                corners.push(v);
            }
        }
        start += count as usize;
        while corners.len() > 1 && corners.first() == corners.last() {
            corners.pop();
        }
        if corners.len() < 3 || polygon_is_degenerate(positions, &corners, min_area) {
            dropped.push(face as u32);
        } else {
            kept.push(&corners, face as u32);
        }
    }
    (kept, dropped)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welded_corners_merge_and_faces_without_area_are_dropped() {
        let positions = vec![
            DVec3::ZERO,
            DVec3::X,
            DVec3::Y,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::ZERO,
        ];
        // Vertex 4 is welded to 0: the quad 0,1,2,4 becomes the triangle 0,1,2.
        let map = [0, 1, 2, 3, 0];
        let (kept, dropped) = drop_degenerate_faces(
            &positions,
            &[4, 3, 3],
            &[0, 1, 2, 4, 0, 1, 1, 0, 1, 3],
            &map,
            1e-16,
        );
        assert_eq!(kept.counts, vec![3]);
        assert_eq!(kept.indices, vec![0, 1, 2]);
        assert_eq!(kept.source, vec![0]);
        assert_eq!(
            dropped,
            vec![1, 2],
            "a repeated corner and a collinear face"
        );
    }
}
