//! Vertex normals recomputed from positions, for the files written back with new positions
//! (and for any module that needs a surface's vertex normals).

use glam::DVec3;

/// Area-weighted vertex normals; a vertex on no face of positive area gets +Y.
pub fn vertex_normals(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<DVec3> {
    area_weighted_normals(positions, triangles)
        .iter()
        .map(|n| n.try_normalize().unwrap_or(DVec3::Y))
        .collect()
}

/// Per vertex, the sum of its faces' cross products (twice their areas times their unit
/// normals), not normalized: zero for a vertex on no face of positive area.
pub fn area_weighted_normals(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<DVec3> {
    let mut normals = vec![DVec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let n = (b - a).cross(c - a);
        t.iter().for_each(|&i| normals[i as usize] += n);
    }
    normals
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_follow_the_faces_around_each_vertex() {
        let positions = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(5.0, 5.0, 5.0)];
        let normals = vertex_normals(&positions, &[[0, 1, 2]]);
        assert_eq!(normals[..3], [DVec3::Z; 3]);
        assert_eq!(normals[3], DVec3::Y, "a vertex on no face");
    }
}
