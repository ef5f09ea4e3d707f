//! Polygons to triangles: a fan from each polygon's first corner (the common convention, so
//! other tools see the same surface), except that a quad whose fan would contain a sliver
//! takes its other diagonal.

use super::MeshError;
use glam::DVec3;

/// Triangles below this area, relative to the squared bounding-box diagonal, are degenerate.
const DEGENERATE_RELATIVE_AREA: f64 = 1e-16;
/// A quad's fan is a sliver when its smaller triangle is this much smaller than the other split's.
const SLIVER_RATIO: f64 = 1e-3;

/// Triangulates validated polygons; returns the triangles and each one's source polygon.
pub fn triangulate(
    positions: &[DVec3],
    face_counts: &[u32],
    face_indices: &[u32],
) -> Result<(Vec<[u32; 3]>, Vec<u32>), MeshError> {
    let min_area = degenerate_area(positions, face_indices);
    let mut triangles = Vec::with_capacity(face_indices.len());
    let mut triangle_polygon = Vec::with_capacity(face_indices.len());
    let mut start = 0usize;
    for (face, &count) in face_counts.iter().enumerate() {
        let corners = &face_indices[start..start + count as usize];
        start += count as usize;
        let before = triangles.len();
        split_polygon(positions, corners, &mut triangles);
        if triangles[before..]
            .iter()
            .any(|t| is_degenerate(positions, *t, min_area))
        {
            return Err(MeshError::DegenerateFace { face });
        }
        triangle_polygon.extend(std::iter::repeat_n(face as u32, triangles.len() - before));
    }
    Ok((triangles, triangle_polygon))
}

/// The area at or below which a triangle of the mesh whose faces use `face_indices` is
/// degenerate.
pub fn degenerate_area(positions: &[DVec3], face_indices: &[u32]) -> f64 {
    let (lo, hi) = super::bounds(face_indices.iter().map(|&i| positions[i as usize]));
    DEGENERATE_RELATIVE_AREA * (hi - lo).length_squared()
}

/// Whether the polygon with these corners is degenerate: one of the triangles it is split
/// into repeats a vertex or has an area at or below `min_area` (see [`degenerate_area`]).
pub fn polygon_is_degenerate(positions: &[DVec3], corners: &[u32], min_area: f64) -> bool {
    let mut triangles = Vec::with_capacity(corners.len());
    split_polygon(positions, corners, &mut triangles);
    triangles
        .iter()
        .any(|t| is_degenerate(positions, *t, min_area))
}

fn split_polygon(positions: &[DVec3], corners: &[u32], out: &mut Vec<[u32; 3]>) {
    if let [a, b, c, d] = *corners {
        let area = |t: [u32; 3]| triangle_area(positions, t);
        let along_ac = area([a, b, c]).min(area([a, c, d]));
        let along_bd = area([a, b, d]).min(area([b, c, d]));
        if along_ac <= SLIVER_RATIO * along_bd {
            out.extend([[a, b, d], [b, c, d]]);
        } else {
            out.extend([[a, b, c], [a, c, d]]);
        }
        return;
    }
    out.extend((1..corners.len() - 1).map(|i| [corners[0], corners[i], corners[i + 1]]));
}

fn triangle_area(positions: &[DVec3], [a, b, c]: [u32; 3]) -> f64 {
    let (a, b, c) = (
        positions[a as usize],
        positions[b as usize],
        positions[c as usize],
    );
    0.5 * (b - a).cross(c - a).length()
}

fn is_degenerate(positions: &[DVec3], t: [u32; 3], min_area: f64) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || triangle_area(positions, t) <= min_area
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_is_a_fan_unless_that_makes_a_sliver() {
        let square = vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        assert_eq!(
            triangulate(&square, &[4], &[0, 1, 2, 3]).unwrap().0,
            vec![[0, 1, 2], [0, 2, 3]]
        );
        // Corner 1 sits on the a-c diagonal: the fan's first triangle would have no area.
        let positions = vec![
            DVec3::ZERO,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(2.0, 2.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let (triangles, polygons) = triangulate(&positions, &[4], &[0, 1, 2, 3]).unwrap();
        assert_eq!(triangles, vec![[0, 1, 3], [1, 2, 3]]);
        assert_eq!(polygons, vec![0, 0]);
    }

    #[test]
    fn pentagon_is_a_fan() {
        let positions: Vec<DVec3> = (0..5)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 5.0;
                DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        let (triangles, _) = triangulate(&positions, &[5], &[0, 1, 2, 3, 4]).unwrap();
        assert_eq!(triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    }
}
