//! Welding: vertices that coincide (within a tolerance) become one, as UV and normal seams
//! of exported characters split them.

use crate::mesh::DisjointSets;
use glam::DVec3;

/// For every vertex, the vertex it is welded to: the smallest index among the vertices
/// within `tolerance` of it (chains of close vertices weld together), taking part only where
/// `included` (finite vertices; a vertex no face uses may be the one a seam's copies weld to).
/// Vertices left out map to themselves. Sort-and-sweep along x, so the cost is `n log n` for any tolerance far below
/// the vertex spacing.
pub fn weld_map(positions: &[DVec3], included: &[bool], tolerance: f64) -> Vec<u32> {
    let mut order: Vec<u32> = (0..positions.len() as u32)
        .filter(|&v| included[v as usize])
        .collect();
    order.sort_unstable_by(|&a, &b| positions[a as usize].x.total_cmp(&positions[b as usize].x));
    let mut sets = DisjointSets::new(positions.len());
    let limit = tolerance * tolerance;
    for (k, &a) in order.iter().enumerate() {
        let pa = positions[a as usize];
        for &b in &order[k + 1..] {
            let pb = positions[b as usize];
            if pb.x - pa.x > tolerance {
                break;
            }
            if pa.distance_squared(pb) <= limit {
                sets.union(a, b);
            }
        }
    }
    (0..positions.len() as u32).map(|v| sets.find(v)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coinciding_vertices_weld_to_the_smallest_index() {
        let positions = vec![
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::new(1.0, 0.0, 1e-9),
            DVec3::new(1.0, 0.0, 0.5),
            DVec3::ZERO,
        ];
        let map = weld_map(&positions, &[true; 5], 1e-6);
        assert_eq!(map, vec![0, 1, 0, 3, 1]);
    }

    #[test]
    fn vertices_left_out_are_not_welded() {
        let positions = vec![DVec3::ZERO, DVec3::ZERO, DVec3::ZERO];
        assert_eq!(
            weld_map(&positions, &[false, true, true], 1e-6),
            vec![0, 1, 1]
        );
    }
}
