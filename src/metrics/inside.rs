//! Which points lie inside a closed surface (e.g. retargeted muscle vertices in a skin).

use crate::mesh::Mesh;
use crate::raycast::TriangleBvh;
use glam::DVec3;
use rayon::prelude::*;

/// Points per work item of [`points_inside_skin`]; fixed, so the answers (and the work done)
/// do not depend on the thread count.
const POINTS_PER_GROUP: usize = 256;

/// Distances within this fraction of the skin's diagonal of a ball's radius are too close to
/// call: a point there is tested on its own. Far above the rounding of a distance.
const RELATIVE_BALL_MARGIN: f64 = 1e-9;

/// For each point, whether it is inside `surface` ([`TriangleBvh::contains`], generalized
/// winding number); non-finite points are outside.
pub fn points_inside(points: &[DVec3], surface: &TriangleBvh) -> Vec<bool> {
    points
        .par_iter()
        .with_min_len(256)
        .map(|&p| surface.contains(p))
        .collect()
}

/// [`points_inside`] for a closed skin, asking [`TriangleBvh::contains`] far fewer times. The
/// side of a closed surface is the same everywhere in a ball that holds no point of the
/// surface, and in two such balls that overlap. So a group of points (consecutive in the
/// input, like the vertices of a mesh) takes the answer at its centre for every point nearer
/// to the centre than the surface is; the centre's answer comes from a ball already answered
/// in the same work item when its own ball overlaps one, else from [`TriangleBvh::contains`].
/// The others are grouped again (halves of the group), down to single points, each answered
/// by a ball that holds it or tested on its own. The answers are those of [`points_inside`]
/// but for points within rounding of the surface, where either answer is right; non-finite
/// points are outside.
pub fn points_inside_skin(points: &[DVec3], skin: &Mesh) -> Vec<bool> {
    let margin = RELATIVE_BALL_MARGIN * skin.diagonal();
    let mut inside = vec![false; points.len()];
    inside
        .par_chunks_mut(POINTS_PER_GROUP)
        .zip(points.par_chunks(POINTS_PER_GROUP))
        .for_each(|(flags, group)| {
            let indices: Vec<usize> = (0..group.len()).collect();
            let mut balls = AnsweredBalls {
                surface: skin.bvh(),
                margin,
                balls: Vec::new(),
            };
            classify_group(group, &indices, &mut balls, flags);
        });
    inside
}

/// A ball that holds no point of the surface, and the side of the surface it lies on.
struct FreeBall {
    centre: DVec3,
    radius: f64,
    inside: bool,
}

/// The surface-free balls answered so far in one work item of [`points_inside_skin`].
struct AnsweredBalls<'a> {
    surface: &'a TriangleBvh,
    /// Distances within this of a ball's radius are too close to call.
    margin: f64,
    balls: Vec<FreeBall>,
}

impl AnsweredBalls<'_> {
    /// The side of a point: that of an answered ball holding it, else the surface's own answer.
    fn side_of_point(&self, p: DVec3) -> bool {
        self.balls
            .iter()
            .find(|ball| p.distance(ball.centre) < ball.radius - self.margin)
            .map_or_else(|| self.surface.contains(p), |ball| ball.inside)
    }

    /// The side of the free ball at `centre` of `radius`, which is then answered: that of an
    /// answered ball it overlaps (their union holds no point of the surface and is connected),
    /// else the surface's own answer at the centre.
    fn side_of_ball(&mut self, centre: DVec3, radius: f64) -> bool {
        let margin = self.margin;
        let inside = self
            .balls
            .iter()
            .find(|ball| centre.distance(ball.centre) < ball.radius + radius - 2.0 * margin)
            .map_or_else(|| self.surface.contains(centre), |ball| ball.inside);
        self.balls.push(FreeBall {
            centre,
            radius,
            inside,
        });
        inside
    }
}

/// Writes `flags[i]` for every `i` of `indices` (into `points`); see [`points_inside_skin`].
fn classify_group(
    points: &[DVec3],
    indices: &[usize],
    balls: &mut AnsweredBalls,
    flags: &mut [bool],
) {
    if indices.len() <= 2 {
        indices
            .iter()
            .for_each(|&i| flags[i] = balls.side_of_point(points[i]));
        return;
    }
    let centre = indices.iter().map(|&i| points[i]).sum::<DVec3>() / indices.len() as f64;
    let reach = indices
        .iter()
        .map(|&i| points[i].distance(centre))
        .fold(0.0, f64::max);
    let margin = balls.margin;
    let rest: Vec<usize> = match free_radius(balls.surface, centre, reach) {
        Some(free) if free > margin => {
            // With no surface within `reach`, the ball known to be free is that of `reach`.
            let side = balls.side_of_ball(centre, free.min(reach));
            let (near, far): (Vec<usize>, Vec<usize>) = indices
                .iter()
                .partition(|&&i| points[i].distance(centre) < free - margin);
            near.iter().for_each(|&i| flags[i] = side);
            far
        }
        _ => indices.to_vec(),
    };
    if rest.len() == indices.len() {
        let (first, second) = rest.split_at(rest.len() / 2);
        classify_group(points, first, balls, flags);
        classify_group(points, second, balls, flags);
    } else if !rest.is_empty() {
        classify_group(points, &rest, balls, flags);
    }
}

/// The radius of a ball around `centre` that holds no point of `surface`: the distance to the
/// surface when that is within `reach`, else infinite (the search stops at `reach`, and every
/// point of the group is within `reach` of the centre); `None` for a non-finite centre or reach.
fn free_radius(surface: &TriangleBvh, centre: DVec3, reach: f64) -> Option<f64> {
    if !centre.is_finite() || !reach.is_finite() {
        return None;
    }
    match surface.closest_point_within(centre, reach) {
        Some(closest) => Some(closest.distance),
        // No surface point within `reach`: every point of the group is at most `reach` away.
        None => Some(f64::INFINITY),
    }
}

/// The share of `points` inside `surface`, in [0, 1]; 0 when there are no points.
pub fn inside_fraction(points: &[DVec3], surface: &TriangleBvh) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let inside = points_inside(points, surface)
        .iter()
        .filter(|&&is_inside| is_inside)
        .count();
    inside as f64 / points.len() as f64
}
