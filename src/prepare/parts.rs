//! Extra parts: of the closed pieces of a character (holes already capped), the body is the
//! one that encloses the cage skeleton's joints; the others (eyeballs, teeth, eyelashes,
//! hair cards) are set aside. A piece whose bounding box holds none of the points encloses
//! none; the others enclose a point when rays from the point in three fixed directions cross
//! them an odd number of times for at least two of them, counted on one tree over those
//! pieces; when only one piece's box holds points, it is the body without a ray. Without
//! points, the piece with the largest enclosed volume is the body.

use crate::raycast::TriangleBvh;
use glam::DVec3;

/// Ray directions of the parity test, away from the axes so that they rarely graze an edge.
const DIRECTIONS: [DVec3; 3] = [
    DVec3::new(0.5773, 0.5774, 0.5775),
    DVec3::new(-0.6401, 0.2683, 0.7198),
    DVec3::new(0.1709, -0.8742, 0.4545),
];

/// Which piece is the body.
#[derive(Debug, Clone, PartialEq)]
pub enum BodyChoice {
    Body(u32),
    /// No piece encloses any of the points.
    NoBody,
    /// Several pieces enclose points: each piece and how many.
    Several(Vec<(u32, usize)>),
}

/// Picks the body among `component_count` pieces; `triangles[t]` belongs to piece
/// `triangle_component[t]`. `points` are the joints the body must enclose.
pub fn choose_body(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    triangle_component: &[u32],
    component_count: usize,
    points: &[DVec3],
) -> BodyChoice {
    if component_count == 1 {
        return BodyChoice::Body(0);
    }
    if points.is_empty() {
        return largest_volume(positions, triangles, triangle_component, component_count);
    }
    let candidates = boxes_holding_points(
        positions,
        triangles,
        triangle_component,
        component_count,
        points,
    );
    match candidates.iter().filter(|&&c| c).count() {
        0 => return BodyChoice::NoBody,
        1 => {
            // The only piece whose box holds points is the body, even where points lie just
            // outside it (the rig preparation moves or names joints outside the skin).
            let only = candidates.iter().position(|&c| c).unwrap_or(0);
            return BodyChoice::Body(only as u32);
        }
        _ => {}
    }
    let kept: Vec<usize> = (0..triangles.len())
        .filter(|&t| candidates[triangle_component[t] as usize])
        .collect();
    let candidate_triangles: Vec<[u32; 3]> = kept.iter().map(|&t| triangles[t]).collect();
    let Ok(bvh) = TriangleBvh::new(positions, &candidate_triangles) else {
        return BodyChoice::NoBody;
    };
    let triangle_component: Vec<u32> = kept.iter().map(|&t| triangle_component[t]).collect();
    let mut enclosed = vec![0usize; component_count];
    for &p in points {
        let mut votes = vec![0u8; component_count];
        for direction in DIRECTIONS {
            let mut crossings = vec![0u32; component_count];
            for hit in bvh.all_hits(p, direction) {
                crossings[triangle_component[hit.face as usize] as usize] += 1;
            }
            crossings
                .iter()
                .zip(votes.iter_mut())
                .for_each(|(&c, vote)| *vote += (c % 2) as u8);
        }
        votes
            .iter()
            .zip(enclosed.iter_mut())
            .for_each(|(&v, count)| *count += usize::from(v >= 2));
    }
    let holders: Vec<(u32, usize)> = enclosed
        .iter()
        .enumerate()
        .filter(|(_, &n)| n > 0)
        .map(|(c, &n)| (c as u32, n))
        .collect();
    match holders[..] {
        [] => BodyChoice::NoBody,
        [(c, _)] => BodyChoice::Body(c),
        _ => BodyChoice::Several(holders),
    }
}

/// Whether each piece's bounding box holds at least one of the points.
fn boxes_holding_points(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    triangle_component: &[u32],
    component_count: usize,
    points: &[DVec3],
) -> Vec<bool> {
    let mut boxes = vec![(DVec3::INFINITY, DVec3::NEG_INFINITY); component_count];
    for (t, triangle) in triangles.iter().enumerate() {
        let b = &mut boxes[triangle_component[t] as usize];
        for &v in triangle {
            b.0 = b.0.min(positions[v as usize]);
            b.1 = b.1.max(positions[v as usize]);
        }
    }
    boxes
        .iter()
        .map(|(lo, hi)| {
            points
                .iter()
                .any(|p| p.cmpge(*lo).all() && p.cmple(*hi).all())
        })
        .collect()
}

fn largest_volume(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    triangle_component: &[u32],
    component_count: usize,
) -> BodyChoice {
    let mut volume = vec![0.0f64; component_count];
    for (t, &[a, b, c]) in triangles.iter().enumerate() {
        let (a, b, c) = (
            positions[a as usize],
            positions[b as usize],
            positions[c as usize],
        );
        volume[triangle_component[t] as usize] += a.dot(b.cross(c));
    }
    let best = (0..component_count)
        .max_by(|&x, &y| volume[x].abs().total_cmp(&volume[y].abs()).then(y.cmp(&x)))
        .unwrap_or(0);
    BodyChoice::Body(best as u32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::icosphere;

    /// A big sphere with a small one inside it and one beside it.
    fn three_spheres() -> (Vec<DVec3>, Vec<[u32; 3]>, Vec<u32>) {
        let sphere = icosphere(2);
        let (p, t) = (sphere.positions, sphere.triangles);
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        let mut component = Vec::new();
        let spheres = [
            (DVec3::X * 0.5, 0.2),
            (DVec3::ZERO, 2.0),
            (DVec3::X * 5.0, 1.0),
        ];
        for (k, (centre, radius)) in spheres.into_iter().enumerate() {
            let offset = positions.len() as u32;
            positions.extend(p.iter().map(|&q| centre + q.normalize() * radius));
            triangles.extend(t.iter().map(|tri| tri.map(|v| v + offset)));
            component.extend(std::iter::repeat_n(k as u32, t.len()));
        }
        (positions, triangles, component)
    }

    #[test]
    fn the_piece_around_the_joints_is_the_body_even_around_a_nested_part() {
        let (positions, triangles, component) = three_spheres();
        let joints = [DVec3::new(-1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.3)];
        assert_eq!(
            choose_body(&positions, &triangles, &component, 3, &joints),
            BodyChoice::Body(1)
        );
        assert_eq!(
            choose_body(&positions, &triangles, &component, 3, &[DVec3::splat(9.0)]),
            BodyChoice::NoBody
        );
        assert_eq!(
            choose_body(
                &positions,
                &triangles,
                &component,
                3,
                &[joints[0], DVec3::X * 5.0]
            ),
            BodyChoice::Several(vec![(1, 1), (2, 1)])
        );
        assert_eq!(
            choose_body(&positions, &triangles, &component, 3, &[]),
            BodyChoice::Body(1)
        );
    }
}
