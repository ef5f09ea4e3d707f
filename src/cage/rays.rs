//! Casting cage rays onto the skin, with the over-shooting fix of the paper's section 4.
//!
//! A ray from a joint may leave the body at the wrong part of the skin: a pelvis ray that
//! exits through the inner thigh and lands on the other leg, a shoulder ray that runs along the
//! gap between arm and torso. Every ray is cast together with a ring of slightly deflected
//! rays around it. The nominal hit is kept when (a) the skin point it lands on is nearer to a
//! bone the vertex belongs to (incident to its source joint or to an adjacent joint) than to
//! any other bone of the cage skeleton, and (b) its distance agrees with the median distance
//! of the deflected rays. Otherwise it is replaced by the acceptable deflected hit whose
//! distance is nearest to that median (ties: the smaller deflection).

use crate::raycast::{RayHit, TriangleBvh};
use glam::DVec3;

/// Retry rings tried, each deflected by one more step, before a vertex is left unresolved.
const RETRY_RINGS: u32 = 4;
/// A section ray that leaves the skin nearer than this fraction of its section's median exit
/// distance, and leaves it again on its own bones within [`CAVITY_FAR`] times that median, has
/// left it into a cavity (measured on the template's and slim_female's heads: the mouth's
/// first exits at 0.15-0.71 of the median, the face behind it at 1.0-2.4; a calf ray that
/// meets the other leg leaves its own bones).
const CAVITY_SHORT: f64 = 0.75;
/// How far, in medians, the skin behind a cavity may lie.
const CAVITY_FAR: f64 = 2.5;

/// Tuning of the over-shooting fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OvershootOptions {
    /// Deflection of the first ring of retry rays, in degrees; ring `k` has `k` times this.
    pub deflection_degrees: f64,
    /// Retry rays per ring.
    pub rays_per_ring: u32,
    /// A hit distance further than this fraction from the retry rays' median is an outlier.
    pub distance_tolerance: f64,
}

impl Default for OvershootOptions {
    fn default() -> Self {
        OvershootOptions {
            deflection_degrees: 6.0,
            rays_per_ring: 8,
            distance_tolerance: 0.3,
        }
    }
}

/// How one cage ray ended.
#[derive(Debug, Clone, Copy)]
pub struct CastResult {
    pub hit: RayHit,
    /// The unit direction that produced `hit`.
    pub direction: DVec3,
    pub replaced: bool,
    /// No candidate met the bone criterion; the nominal hit (or the nearest hit) was kept.
    pub unresolved: bool,
}

/// The cage skeleton's bones as segments, for nearest-bone tests, in a bounding-box tree so
/// that a test costs about the logarithm of the bone count (a chain of 100,000 joints).
#[derive(Debug, Clone)]
pub struct BoneSegments {
    pub segments: Vec<[DVec3; 2]>,
    tree: Vec<TreeNode>,
    /// Segment indices in tree order: a leaf covers `order[start..start + count]`.
    order: Vec<usize>,
}

/// Bones per leaf of the tree.
const LEAF_BONES: usize = 4;

#[derive(Debug, Clone, Copy)]
struct TreeNode {
    low: DVec3,
    high: DVec3,
    start: usize,
    count: usize,
    /// Index of the first child (the second follows it); 0 for a leaf.
    children: usize,
}

impl BoneSegments {
    /// The tree over `segments`, built by median splits along the longest axis of the
    /// segments' midpoints (without recursion).
    pub fn new(segments: Vec<[DVec3; 2]>) -> BoneSegments {
        let mut order: Vec<usize> = (0..segments.len()).collect();
        let mut tree = vec![TreeNode {
            low: DVec3::ZERO,
            high: DVec3::ZERO,
            start: 0,
            count: segments.len(),
            children: 0,
        }];
        let mut stack = vec![0];
        while let Some(t) = stack.pop() {
            let (start, count) = (tree[t].start, tree[t].count);
            let items = &mut order[start..start + count];
            let (low, high) = crate::mesh::bounds(items.iter().flat_map(|&i| segments[i]));
            tree[t].low = low;
            tree[t].high = high;
            if count <= LEAF_BONES {
                continue;
            }
            let (mid_low, mid_high) = crate::mesh::bounds(
                items
                    .iter()
                    .map(|&i| (segments[i][0] + segments[i][1]) * 0.5),
            );
            let extent = mid_high - mid_low;
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let key = |i: &usize| (segments[*i][0] + segments[*i][1])[axis];
            let half = count / 2;
            items.select_nth_unstable_by(half, |a, b| key(a).total_cmp(&key(b)).then(a.cmp(b)));
            let children = tree.len();
            tree[t].children = children;
            for (s, c) in [(start, half), (start + half, count - half)] {
                tree.push(TreeNode {
                    low: DVec3::ZERO,
                    high: DVec3::ZERO,
                    start: s,
                    count: c,
                    children: 0,
                });
            }
            stack.extend([children, children + 1]);
        }
        BoneSegments {
            segments,
            tree,
            order,
        }
    }

    /// Distance to the nearest bone in `allowed` and to the nearest bone not in it.
    pub fn nearest(&self, p: DVec3, allowed: &[bool]) -> (f64, f64) {
        (
            self.nearest_where(p, allowed, true, f64::INFINITY),
            self.nearest_where(p, allowed, false, f64::INFINITY),
        )
    }

    /// Whether `p` is at least as near to an allowed bone as to any other, within `slack`
    /// (a fraction of the other distance).
    pub fn belongs(&self, p: DVec3, allowed: &[bool], slack: f64) -> bool {
        let own = self.nearest_where(p, allowed, true, f64::INFINITY);
        // Only another bone nearer than this can make the point not belong.
        let cap = own / (1.0 + slack) * (1.0 + 1e-9);
        let other = self.nearest_where(p, allowed, false, cap);
        own <= other * (1.0 + slack)
    }

    /// The distance to the nearest bone whose `allowed` flag is `flag`, or `cap` when none is
    /// nearer. Subtrees whose box is farther than the best so far are skipped.
    fn nearest_where(&self, p: DVec3, allowed: &[bool], flag: bool, cap: f64) -> f64 {
        let mut best = cap;
        if self.segments.is_empty() {
            return best;
        }
        let mut stack = vec![0usize];
        while let Some(t) = stack.pop() {
            let node = self.tree[t];
            let gap = (node.low - p).max(p - node.high).max(DVec3::ZERO).length();
            // A margin so that rounding in the box distance never skips the nearest bone.
            if gap > best * (1.0 + 1e-12) {
                continue;
            }
            if node.children == 0 {
                for &i in &self.order[node.start..node.start + node.count] {
                    if allowed.get(i).copied().unwrap_or(false) == flag {
                        let [a, b] = self.segments[i];
                        best = best.min(point_segment_distance(p, a, b));
                    }
                }
            } else {
                stack.extend([node.children, node.children + 1]);
            }
        }
        best
    }
}

/// Distance from `p` to the segment from `a` to `b` (to `a` when the two coincide).
pub fn point_segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).length()
}

/// Casts rays onto the skin with the over-shooting fix.
pub struct RayCaster<'a> {
    pub bvh: &'a TriangleBvh,
    pub bones: &'a BoneSegments,
    pub options: OvershootOptions,
}

impl RayCaster<'_> {
    /// First exit of the ray from inside the skin: a hit whose face the ray leaves through.
    pub fn exit(&self, origin: DVec3, direction: DVec3) -> Option<RayHit> {
        self.bvh
            .first_hit(origin, direction, f64::INFINITY)
            .filter(|h| h.facing > 0.0)
    }

    /// Casts `direction` from `origin` for a vertex whose own bones are `allowed`.
    /// `None` when neither the ray nor any retry ray leaves the skin. The outer retry ring is
    /// cast only when the nominal hit is rejected. `across` is any vector not parallel to
    /// `direction` taken from the skeleton's frames: the retry rays are laid out around it, so
    /// a rotated character gets correspondingly rotated retries.
    ///
    /// With `in_plane`, the retries stay in the plane perpendicular to `across` (a
    /// cross-section's plane), so neighbouring sections cannot cross each other.
    pub fn cast(
        &self,
        origin: DVec3,
        direction: DVec3,
        across: DVec3,
        in_plane: bool,
        allowed: &[bool],
    ) -> Option<CastResult> {
        let direction = direction.normalize();
        let u = (across - direction * across.dot(direction))
            .normalize_or(direction.any_orthonormal_vector());
        let sideways = if in_plane {
            (direction.cross(u), DVec3::ZERO)
        } else {
            (u, direction.cross(u))
        };
        let nominal = self.exit(origin, direction);
        let mut retries = self.retry_ring(direction, sideways, 1);
        let mut retry_hits: Vec<Option<RayHit>> =
            retries.iter().map(|d| self.exit(origin, *d)).collect();
        let median = median_distance(retry_hits.iter().flatten().map(|h| h.t));
        // Equal distances (a skin point nearest to a joint two bones share) count as its own.
        let acceptable = |h: &RayHit| self.bones.belongs(h.point, allowed, 1e-9);
        let agrees = |h: &RayHit| {
            median.is_none_or(|m| (h.t - m).abs() <= self.options.distance_tolerance * m)
        };
        if let Some(hit) = nominal.filter(|h| acceptable(h) && agrees(h)) {
            return Some(CastResult {
                hit,
                direction,
                replaced: false,
                unresolved: false,
            });
        }
        // Sections look in their own plane first and leave it only when that finds nothing.
        let cone = (u, direction.cross(u));
        let layouts: &[(DVec3, DVec3)] = if in_plane { &[sideways, cone] } else { &[cone] };
        for (layout, &ring_layout) in layouts.iter().enumerate() {
            for ring in 1..=RETRY_RINGS {
                if layout > 0 || ring > 1 {
                    let more = self.retry_ring(direction, ring_layout, ring);
                    retry_hits.extend(more.iter().map(|d| self.exit(origin, *d)));
                    retries.extend(more);
                }
                let candidates: Vec<(usize, RayHit)> = retry_hits
                    .iter()
                    .enumerate()
                    .filter_map(|(i, h)| h.filter(acceptable).map(|h| (i, h)))
                    .collect();
                if let Some(target) = median_distance(candidates.iter().map(|(_, h)| h.t)) {
                    let (i, hit) = nearest_to(&candidates, target)?;
                    return Some(CastResult {
                        hit,
                        direction: retries[i],
                        replaced: true,
                        unresolved: false,
                    });
                }
            }
        }
        let fallback = nominal.map(|h| (h, direction)).or_else(|| {
            retry_hits
                .iter()
                .zip(&retries)
                .find_map(|(h, d)| h.map(|h| (h, *d)))
        })?;
        Some(CastResult {
            hit: fallback.0,
            direction: fallback.1,
            replaced: nominal.is_none(),
            unresolved: true,
        })
    }

    /// Moves the vertices of one cross-section (rays from `origin`) that left the skin into a
    /// cavity (a mouth, a nostril: an exit nearer than [`CAVITY_SHORT`] of the section's
    /// median exit distance) on along their ray to the next exit that is at least that far, at
    /// most [`CAVITY_FAR`] times the median and still on their own bones (`allowed`). Returns
    /// how many moved.
    pub fn skip_cavities(
        &self,
        origin: DVec3,
        casts: &mut [Option<CastResult>],
        allowed: &[bool],
    ) -> usize {
        let Some(median) = median_distance(casts.iter().flatten().map(|c| c.hit.t)) else {
            return 0;
        };
        let (near, far) = (CAVITY_SHORT * median, CAVITY_FAR * median);
        let mut moved = 0;
        for cast in casts.iter_mut().flatten().filter(|c| c.hit.t < near) {
            let beyond = self
                .bvh
                .all_hits(origin, cast.direction)
                .into_iter()
                .find(|h| {
                    h.facing > 0.0
                        && h.t >= near
                        && h.t <= far
                        && self.bones.belongs(h.point, allowed, 1e-9)
                });
            if let Some(hit) = beyond {
                cast.hit = hit;
                moved += 1;
            }
        }
        moved
    }

    /// Deflected directions around `direction`: ring `k` at `k` times the deflection angle,
    /// even rings rotated by half a step. When `v` is zero the ring is a fan in the plane of
    /// `direction` and `u`: deflections spread over (k - 1, k] steps to either side.
    fn retry_ring(&self, direction: DVec3, (u, v): (DVec3, DVec3), ring: u32) -> Vec<DVec3> {
        let n = self.options.rays_per_ring;
        let step = self.options.deflection_degrees.to_radians();
        let tilted = |tilt: f64, sideways: DVec3| {
            (direction * tilt.cos() + sideways * tilt.sin()).normalize()
        };
        if v == DVec3::ZERO {
            let per_side = n.div_ceil(2);
            return (0..n)
                .map(|k| {
                    let tilt = step * ((ring - 1) as f64 + (k / 2 + 1) as f64 / per_side as f64);
                    tilted(tilt, if k % 2 == 0 { u } else { -u })
                })
                .collect();
        }
        let tilt = step * ring as f64;
        (0..n)
            .map(|k| {
                let azimuth =
                    std::f64::consts::TAU * (k as f64 + 0.5 * ((ring - 1) % 2) as f64) / n as f64;
                tilted(tilt, u * azimuth.cos() + v * azimuth.sin())
            })
            .collect()
    }
}

/// The candidate whose distance is nearest to `target`; candidates within a rounding-level
/// margin of the nearest count as tied and the first (least deflected) wins, so the choice
/// does not depend on the last bits of the geometry (a rotated character chooses the same).
fn nearest_to(candidates: &[(usize, RayHit)], target: f64) -> Option<(usize, RayHit)> {
    let gap = |h: &RayHit| (h.t - target).abs();
    let best = candidates
        .iter()
        .map(|(_, h)| gap(h))
        .fold(f64::INFINITY, f64::min);
    candidates
        .iter()
        .find(|(_, h)| gap(h) <= best + 1e-9 * target)
        .copied()
}

fn median_distance(values: impl Iterator<Item = f64>) -> Option<f64> {
    let mut v: Vec<f64> = values.collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_clamps_to_the_ends() {
        let (a, b) = (DVec3::ZERO, DVec3::X);
        assert!((point_segment_distance(DVec3::new(0.5, 2.0, 0.0), a, b) - 2.0).abs() < 1e-15);
        assert!((point_segment_distance(DVec3::new(-3.0, 4.0, 0.0), a, b) - 5.0).abs() < 1e-15);
        assert_eq!(point_segment_distance(DVec3::Y, a, a), 1.0);
    }

    #[test]
    fn a_section_ray_that_leaves_into_a_cavity_moves_on_to_the_skin_behind_it() {
        // A unit ball with an air pocket (an inward-facing box) between the centre and +x.
        let ball = crate::test_meshes::icosphere(3);
        let pocket = crate::test_meshes::unit_cube();
        let mut positions = ball.positions.clone();
        let offset = positions.len() as u32;
        positions.extend(pocket.positions.iter().map(|&p| {
            DVec3::new(0.3, -0.1, -0.1) + (p - DVec3::splat(-0.5)) * DVec3::new(0.2, 0.2, 0.2)
        }));
        let mut triangles = ball.triangles.clone();
        triangles.extend(
            pocket
                .triangles
                .iter()
                .map(|t| [t[0] + offset, t[2] + offset, t[1] + offset]),
        );
        let bvh = TriangleBvh::new(&positions, &triangles).unwrap();
        let bones = BoneSegments::new(vec![[-DVec3::Z, DVec3::Z]]);
        let caster = RayCaster {
            bvh: &bvh,
            bones: &bones,
            options: OvershootOptions::default(),
        };
        let directions: Vec<DVec3> = (0..8)
            .map(|k| DVec3::new((k as f64 * 0.785).cos(), (k as f64 * 0.785).sin(), 0.0))
            .collect();
        let mut casts: Vec<Option<CastResult>> = directions
            .iter()
            .map(|&d| {
                caster.exit(DVec3::ZERO, d).map(|hit| CastResult {
                    hit,
                    direction: d,
                    replaced: false,
                    unresolved: false,
                })
            })
            .collect();
        assert!(
            (casts[0].unwrap().hit.t - 0.3).abs() < 1e-9,
            "the +x ray first leaves into the pocket"
        );
        let before: Vec<RayHit> = casts.iter().map(|c| c.unwrap().hit).collect();
        assert_eq!(caster.skip_cavities(DVec3::ZERO, &mut casts, &[true]), 1);
        assert!(
            casts[0].unwrap().hit.t > 0.95,
            "it moves on to the ball's surface: {}",
            casts[0].unwrap().hit.t
        );
        assert!(
            casts[1..]
                .iter()
                .zip(&before[1..])
                .all(|(c, b)| c.unwrap().hit == *b),
            "the other rays keep their hits"
        );
        // The same pocket on another limb's bone (nothing allowed here) keeps the first exit.
        let mut casts: Vec<Option<CastResult>> = before
            .iter()
            .zip(&directions)
            .map(|(&hit, &direction)| {
                Some(CastResult {
                    hit,
                    direction,
                    replaced: false,
                    unresolved: false,
                })
            })
            .collect();
        assert_eq!(caster.skip_cavities(DVec3::ZERO, &mut casts, &[false]), 0);
    }

    #[test]
    fn nearest_splits_allowed_and_other_bones() {
        let bones = BoneSegments::new(vec![
            [DVec3::ZERO, DVec3::X],
            [DVec3::new(0.0, 5.0, 0.0), DVec3::new(1.0, 5.0, 0.0)],
        ]);
        let p = DVec3::new(0.5, 1.0, 0.0);
        assert_eq!(bones.nearest(p, &[true, false]), (1.0, 4.0));
        assert!(bones.belongs(p, &[true, false], 0.0));
        assert!(!bones.belongs(p, &[false, true], 0.0));
    }
}
