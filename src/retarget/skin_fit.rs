//! Skin fit of embedded geometry: a correction after the mean value mapping, beyond the paper.
//!
//! A cage of (8,8,4) sections follows the skin only between its vertices, so the mapped
//! template skin misses the target skin by up to about 1% of the diagonal at round places (a
//! shoulder, a flank), and a muscle lying 0.2% of the diagonal under the template's skin comes
//! out through the target's there. The mapped template skin shows the miss: each of its
//! vertices is `residual` away from the nearest point of the target skin. The skin fit moves
//! every embedded point near the mapped skin by the residuals of the mapped skin vertices
//! within `radius`, averaged with compactly supported weights (Wendland's
//! `(1 - d)^4 (4 d + 1)`, `d` = distance / radius) and faded out with the point's distance to
//! the nearest mapped skin vertex (`(1 - d)^2`), so deep geometry keeps its mean value mapping
//! and the correction is smooth. Points just outside the mapped skin move alike. The radius
//! should exceed the mapped skin's edge lengths, or points over the middle of a large face
//! are out of every vertex's reach and keep their mapping.
//!
//! The smooth correction cannot follow the target skin closer than its residuals are sampled,
//! so a point it leaves outside the target skin but within `radius` of it is then pulled to
//! just under the surface (the nearest point, then 1% of the radius in against that
//! triangle's normal). Inside points other than those the correction moves stay where they
//! are. The mapped template skin itself is not corrected: it is what the fit is measured on.

use crate::mesh::Mesh;
use crate::metrics::points_inside_skin;
use crate::raycast::ClosestPoint;
use glam::DVec3;
use rayon::prelude::*;
use std::collections::HashMap;

/// The default radius of the skin fit, as a fraction of the target skin's bounding-box diagonal.
/// Measured on the sample characters at (8,8,4) with the smooth correction alone: 1% left
/// 99.3% of chubby's muscle vertices inside, 2% 99.6%, 4% 99.7% with larger moves of deeper
/// vertices (the pull under the surface then takes the rest inside).
pub const DEFAULT_RADIUS: f64 = 0.02;

/// What the skin fit did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SkinFitReport {
    /// The radius used, in the target's units.
    pub radius: f64,
    /// Points that moved, and the longest move.
    pub moved_points: usize,
    pub largest_move: f64,
}

/// Moves `points` (mapped into the target) by the smoothed miss of `mapped_skin` (the
/// template skin mapped the same way) from `target`'s skin; see the module comment. Points
/// farther than `radius` from every mapped skin vertex do not move. The result does not depend
/// on the thread count.
pub fn fit_to_skin(
    mapped_skin: &[DVec3],
    target: &Mesh,
    points: &[DVec3],
    radius: f64,
) -> (Vec<DVec3>, SkinFitReport) {
    let bvh = target.bvh();
    let residuals: Vec<DVec3> = mapped_skin
        .par_iter()
        .map(|&s| bvh.closest_point(s).map_or(DVec3::ZERO, |c| c.point - s))
        .collect();
    let grid = PointGrid::new(mapped_skin, radius);
    let smoothed: Vec<DVec3> = points
        .par_iter()
        .map(|&p| p + correction(p, mapped_skin, &residuals, &grid, radius))
        .collect();
    let moved = pull_inside(&smoothed, target, radius);
    let moves = points.iter().zip(&moved).map(|(a, b)| a.distance(*b));
    let report = SkinFitReport {
        radius,
        moved_points: moves.clone().filter(|&d| d > 0.0).count(),
        largest_move: moves.fold(0.0, f64::max),
    };
    (moved, report)
}

/// The move of point `p`: the weighted mean residual of the skin vertices within `radius`,
/// times `(1 - nearest / radius)^2` with `nearest` the distance to the nearest of them.
fn correction(
    p: DVec3,
    skin: &[DVec3],
    residuals: &[DVec3],
    grid: &PointGrid,
    radius: f64,
) -> DVec3 {
    let (mut weight, mut sum, mut nearest) = (0.0, DVec3::ZERO, f64::INFINITY);
    grid.for_each_near(p, |i| {
        let d = skin[i].distance(p) / radius;
        nearest = nearest.min(d);
        if d < 1.0 {
            let w = (1.0 - d).powi(4) * (4.0 * d + 1.0);
            weight += w;
            sum += residuals[i] * w;
        }
    });
    if weight > 0.0 && nearest.is_finite() {
        sum / weight * (1.0 - nearest).max(0.0).powi(2)
    } else {
        DVec3::ZERO
    }
}

/// `points` with those outside `target` but within `radius` of it moved to just under its
/// surface: to the nearest point, then [`PULL_DEPTH`] times `radius` in against that
/// triangle's normal; again from there (up to [`PULL_ROUNDS`] times) for a point that
/// comes out across another sheet of a thin or creased surface.
fn pull_inside(points: &[DVec3], target: &Mesh, radius: f64) -> Vec<DVec3> {
    let mut pulled = points.to_vec();
    let mut candidates: Vec<usize> = (0..points.len()).collect();
    for _ in 0..PULL_ROUNDS {
        let moves = pull_moves(&pulled, &candidates, target, radius);
        candidates = moves.iter().map(|&(i, _)| i).collect();
        moves.into_iter().for_each(|(i, p)| pulled[i] = p);
    }
    pulled
}

/// Where [`pull_inside`] moves each of `points[candidates]` that is outside `target`
/// within `radius` of it, in candidate order.
fn pull_moves(
    points: &[DVec3],
    candidates: &[usize],
    target: &Mesh,
    radius: f64,
) -> Vec<(usize, DVec3)> {
    let bvh = target.bvh();
    let near: Vec<(usize, ClosestPoint)> = candidates
        .par_iter()
        .filter_map(|&i| Some((i, bvh.closest_point_within(points[i], radius)?)))
        .collect();
    let near_points: Vec<DVec3> = near.iter().map(|&(i, _)| points[i]).collect();
    let inside = points_inside_skin(&near_points, target);
    near.iter()
        .zip(inside)
        .filter(|(_, inside)| !inside)
        .map(|(&(i, c), _)| {
            let [a, b, d] =
                target.triangles()[c.face as usize].map(|v| target.positions()[v as usize]);
            let normal = (b - a).cross(d - a).normalize_or_zero();
            (i, c.point - normal * (PULL_DEPTH * radius))
        })
        .collect()
}

/// How deep under the target's surface [`pull_inside`] puts a point, as a fraction of the radius.
const PULL_DEPTH: f64 = 0.01;
/// Most times [`pull_inside`] pulls a point.
const PULL_ROUNDS: usize = 3;

/// The largest cell coordinate a point may have: far from `i64`'s limits, so neighbouring cells
/// can be addressed without overflow.
const MAX_CELL: f64 = (1u64 << 52) as f64;

/// Points hashed into cubic cells of side `cell`, each cell's points in index order.
struct PointGrid {
    cell: f64,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl PointGrid {
    fn new(points: &[DVec3], cell: f64) -> PointGrid {
        let mut grid = PointGrid {
            cell,
            cells: HashMap::new(),
        };
        for (i, &p) in points.iter().enumerate() {
            if let Some(key) = grid.key(p) {
                grid.cells.entry(key).or_default().push(i);
            }
        }
        grid
    }

    /// The cell of `p`; `None` for a non-finite point or one beyond `MAX_CELL` cells (a
    /// radius far below the geometry's size), whose neighbours could not be addressed.
    fn key(&self, p: DVec3) -> Option<[i64; 3]> {
        let k = (p / self.cell).floor();
        (k.is_finite() && k.abs().max_element() <= MAX_CELL)
            .then_some([k.x as i64, k.y as i64, k.z as i64])
    }

    /// Calls `f` with every point in the 27 cells around `p`'s, in a fixed order.
    fn for_each_near(&self, p: DVec3, mut f: impl FnMut(usize)) {
        let Some([x, y, z]) = self.key(p) else {
            return;
        };
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    self.cells
                        .get(&[x + dx, y + dy, z + dz])
                        .into_iter()
                        .flatten()
                        .for_each(|&i| f(i));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::icosphere;

    fn sphere(radius: f64) -> (Mesh, Vec<DVec3>) {
        let mesh = icosphere(4);
        let positions: Vec<DVec3> = mesh.positions.iter().map(|&p| p * radius).collect();
        (
            Mesh::from_triangles(&positions, &mesh.triangles).unwrap(),
            positions,
        )
    }

    #[test]
    fn points_under_a_skin_that_came_out_too_big_move_in_with_it_and_deep_points_stay() {
        let (target, _) = sphere(1.0);
        // The mapped skin missed the unit sphere by 0.02 outwards.
        let (_, mapped_skin) = sphere(1.02);
        let shallow = DVec3::new(0.0, 0.0, 1.015);
        let deep = DVec3::new(0.0, 0.0, 0.5);
        let (moved, report) = fit_to_skin(&mapped_skin, &target, &[shallow, deep], 0.1);
        assert!(
            !target.bvh().contains(shallow) && target.bvh().contains(moved[0]),
            "a point under the mapped skin ends inside the target: {}",
            moved[0]
        );
        assert!(
            (moved[0].z - (shallow.z - 0.02)).abs() < 0.005,
            "it moves by about the miss: {}",
            moved[0]
        );
        assert!(
            (moved[0] - shallow).normalize().dot(-DVec3::Z) > 0.99,
            "straight in: {}",
            moved[0]
        );
        assert_eq!(moved[1], deep);
        assert_eq!(report.moved_points, 1);
        assert!((report.largest_move - shallow.distance(moved[0])).abs() < 1e-15);
    }

    #[test]
    fn points_the_smooth_fit_leaves_outside_are_pulled_just_inside_and_far_ones_stay() {
        let (target, skin) = sphere(1.0);
        // The mapped skin lies on the target, so the smooth fit moves nothing.
        let near = DVec3::new(0.6, 0.0, 0.8) * 1.05;
        let far = DVec3::new(0.0, 1.5, 0.0);
        let (moved, report) = fit_to_skin(&skin, &target, &[near, far], 0.2);
        assert!(
            target.bvh().contains(moved[0]),
            "pulled inside: {}",
            moved[0]
        );
        let depth = 1.0 - moved[0].length();
        assert!(
            depth > 0.0 && depth < 0.01,
            "just under the surface: {depth}"
        );
        assert!(moved[0].normalize().dot(near.normalize()) > 0.999);
        assert_eq!(moved[1], far);
        assert_eq!(report.moved_points, 1);
    }

    #[test]
    fn points_beyond_the_addressable_cells_are_left_alone() {
        // With a radius 1e-300 of a unit-sized skin, cell coordinates pass i64's range.
        let grid = PointGrid::new(&[DVec3::ONE, DVec3::NAN], 1e-300);
        assert!(grid.cells.is_empty());
        let mut visited = 0;
        grid.for_each_near(DVec3::ONE, |_| visited += 1);
        assert_eq!(visited, 0);
        let (target, skin) = sphere(1.0);
        let (moved, report) = fit_to_skin(&skin, &target, &[DVec3::new(0.0, 0.0, 0.99)], 1e-300);
        assert_eq!(
            (moved[0], report.moved_points),
            (DVec3::new(0.0, 0.0, 0.99), 0)
        );
    }

    #[test]
    fn a_mapped_skin_on_the_target_moves_nothing_and_threads_do_not_matter() {
        let (target, skin) = sphere(1.0);
        let points: Vec<DVec3> = (0..200)
            .map(|i| {
                DVec3::new(
                    (i as f64 * 0.37).sin(),
                    (i as f64 * 0.91).cos(),
                    (i as f64 * 0.13).sin(),
                )
                .normalize()
                    * 0.99
            })
            .collect();
        let (moved, _) = fit_to_skin(&skin, &target, &points, 0.2);
        for (a, b) in points.iter().zip(&moved) {
            assert!(a.distance(*b) < 1e-12, "{a} moved to {b}");
        }
        let (_, bigger) = sphere(1.05);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| fit_to_skin(&bigger, &target, &points, 0.2).0)
        };
        assert_eq!(run(1), run(2));
    }
}
