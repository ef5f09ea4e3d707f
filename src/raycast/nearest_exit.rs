//! The exit of a ray nearest to a place ([`TriangleBvh::exit_nearest_to_point`],
//! [`TriangleBvh::exit_nearest_to_depth`]): where a ray from inside a body leaves its skin on
//! the sheet of skin a caller follows, when the ray leaves it several times (an arm over the
//! torso, a cheek over the jaw).
//!
//! The answer is the nearest of the exits [`TriangleBvh::all_hits`] reports, but the walk
//! skips every box that cannot hold an exit nearer than the best so far, so only the part of
//! the tree near the place is visited and nothing is collected or sorted.

use super::{Node, RayHit, TriangleBvh};
use glam::DVec3;
use std::cmp::Ordering;

/// How near an exit is, compared as (cost, t, face): the lower cost first, then the nearer
/// crossing along the ray, then the lower face, so ties are settled the same on every run.
fn order(a: (f64, &RayHit), b: (f64, &RayHit)) -> Ordering {
    a.0.total_cmp(&b.0)
        .then(a.1.t.total_cmp(&b.1.t))
        .then(a.1.face.cmp(&b.1.face))
}

impl TriangleBvh {
    /// The exit of the ray `origin + t * dir` (`t > 0`; a crossing with [`RayHit::facing`]
    /// `> 0`, where the ray leaves an outward-oriented surface) whose point is nearest to
    /// `target`; equally near exits go to the smaller `t`, then the lower face. `None` when the
    /// ray does not leave the surface, or for a ray [`Self::first_hit`] rejects.
    pub fn exit_nearest_to_point(
        &self,
        origin: DVec3,
        dir: DVec3,
        target: DVec3,
    ) -> Option<RayHit> {
        self.nearest_exit(
            origin,
            dir,
            |node, _| super::gap_squared(node.min, node.max, target, target),
            |hit| hit.point.distance_squared(target),
        )
    }

    /// The exit of the ray `origin + t * dir` (as for [`Self::exit_nearest_to_point`]) whose
    /// parameter `t` (in units of `dir`'s length) is nearest to `depth`.
    pub fn exit_nearest_to_depth(&self, origin: DVec3, dir: DVec3, depth: f64) -> Option<RayHit> {
        self.nearest_exit(
            origin,
            dir,
            |_, (enter, exit)| (enter - depth).max(depth - exit).max(0.0),
            |hit| (hit.t - depth).abs(),
        )
    }

    /// The exit of least `cost`, walking only the nodes whose `lower_bound` (given the node and
    /// the ray's parameter interval inside its box) is not above the best cost found: no exit
    /// inside a node may cost less than its bound.
    fn nearest_exit(
        &self,
        origin: DVec3,
        dir: DVec3,
        lower_bound: impl Fn(&Node, (f64, f64)) -> f64,
        cost: impl Fn(&RayHit) -> f64,
    ) -> Option<RayHit> {
        let ray = super::prepared_ray(origin, dir)?;
        let bound_of = |index: usize| {
            let node = &self.nodes[index];
            ray.box_interval(node.min, node.max, f64::INFINITY)
                .map(|interval| lower_bound(node, interval))
        };
        let mut best: Option<(f64, RayHit)> = None;
        let mut stack: Vec<(usize, f64)> = Vec::with_capacity(64);
        stack.extend(bound_of(0).map(|bound| (0, bound)));
        while let Some((index, bound)) = stack.pop() {
            if best.as_ref().is_some_and(|(least, _)| bound > *least) {
                continue;
            }
            let node = self.nodes[index];
            if node.is_leaf() {
                for entry in node.entries() {
                    let Some(crossing) = ray.cross(&self.leaf_corners[entry]).filter(|c| c.t > 0.0)
                    else {
                        continue;
                    };
                    let hit = self.ray_hit(&ray, entry, crossing);
                    if hit.facing <= 0.0 {
                        continue;
                    }
                    let candidate = (cost(&hit), hit);
                    let nearer = best.as_ref().is_none_or(|(least, kept)| {
                        order((candidate.0, &candidate.1), (*least, kept)) == Ordering::Less
                    });
                    if nearer {
                        best = Some(candidate);
                    }
                }
                continue;
            }
            // The nearer child is walked first, so the bound tightens early.
            match node
                .children()
                .map(|child| bound_of(child).map(|bound| (child, bound)))
            {
                [Some(x), Some(y)] => {
                    let (near, far) = if x.1 <= y.1 { (x, y) } else { (y, x) };
                    stack.push(far);
                    stack.push(near);
                }
                [Some(x), None] | [None, Some(x)] => stack.push(x),
                [None, None] => {}
            }
        }
        best.map(|(_, hit)| hit)
    }
}
