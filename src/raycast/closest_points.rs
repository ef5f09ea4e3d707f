//! Closest points of many query points at once ([`TriangleBvh::closest_points`]).
//!
//! The points are taken in Morton order (surface samples in face order are not close to each
//! other: on the sample skins a quarter of consecutive faces lie more than 2% of the diagonal
//! apart), and consecutive close points in small groups. Each point of a group gets an upper bound on its distance from the triangle
//! nearest to the previous group's last point; one walk of the tree then collects every leaf
//! within the largest of these bounds of the group's bounding box. The nearest triangle of
//! any point of the group lies in one of those leaves (its leaf box is no farther from the
//! group's box than from the point, and no farther from the point than the triangle), so each
//! point only scans that short list instead of walking the tree from the root: the result is
//! the exact minimum over all triangles, the same distance as [`TriangleBvh::closest_point`].

use super::{ClosestPoint, TriangleBvh};
use glam::DVec3;

/// Points per work item of [`TriangleBvh::closest_points`]; fixed, so results do not depend
/// on the thread count.
pub const POINTS_PER_HINT_CHUNK: usize = 256;

/// Consecutive points that share one walk of the tree, at most.
const POINTS_PER_GROUP: usize = 8;

/// A group holds consecutive points within this fraction of the tree's diagonal of its first
/// point, and a group whose first point is farther than this from the previous group's last
/// one starts with a search of its own rather than from that point's triangle. Of 0.25%,
/// 0.5%, 1% and 2%, 1% made the fit measure of the sample skins fastest.
const GROUP_RELATIVE_RADIUS: f64 = 0.01;

/// A group whose points are so far apart, or so far from the surface, that more leaves than
/// this are within reach of its box is searched point by point instead.
const MAX_GROUP_LEAVES: usize = 64;

/// The nearest leaf entry found so far for one point: entry, corner weights, squared distance.
type Nearest = (usize, [f64; 3], f64);

/// Reused buffers of one work item.
#[derive(Default)]
struct Scratch {
    /// Nodes still to visit in the group walk.
    stack: Vec<u32>,
    /// Leaves within reach of the current group's box.
    leaves: Vec<u32>,
    /// Per point of the group: its bound from the hint, or `None` for a non-finite point.
    bounds: Vec<Option<Nearest>>,
}

impl TriangleBvh {
    /// [`Self::closest_point`] of every point, by index. Points go in Morton order, in fixed
    /// chunks of [`POINTS_PER_HINT_CHUNK`] of that order, in parallel, and inside a chunk in
    /// small groups of close points that share one walk of the tree, bounded by the triangle
    /// nearest to the previous group. Distances are exactly those of
    /// [`Self::closest_point`]; where two triangles are equally near, either may be named.
    /// Non-finite points get `None`.
    pub fn closest_points(&self, points: &[DVec3]) -> Vec<Option<ClosestPoint>> {
        self.map_closest_points(points, |p, nearest| {
            nearest.map(|(entry, weights, _)| self.closest_at(p, entry, weights))
        })
    }

    /// The distance of [`Self::closest_points`] for every point (infinite for a non-finite
    /// point), without keeping the points themselves.
    pub fn closest_distances(&self, points: &[DVec3]) -> Vec<f64> {
        // The square root of the squared distance the search compared: the same bits as
        // `closest_at`'s distance to the same point.
        self.map_closest_points(points, |_, nearest| {
            nearest.map_or(f64::INFINITY, |(_, _, squared)| squared.sqrt())
        })
    }

    /// `keep` of each point and its nearest entry (`None` for a non-finite point), by index.
    /// The points are taken in the order of their Morton codes in the tree's box (ties by
    /// index), so that consecutive points are close whatever the input order; the chunks of
    /// that order are fixed, so the results do not depend on the thread count.
    fn map_closest_points<T: Send + Copy + Default>(
        &self,
        points: &[DVec3],
        keep: impl Fn(DVec3, Option<Nearest>) -> T + Sync,
    ) -> Vec<T> {
        use rayon::prelude::*;
        let radius = GROUP_RELATIVE_RADIUS * self.diagonal;
        let order = self.spatial_order(points);
        let mut found = vec![T::default(); order.len()];
        found
            .par_chunks_mut(POINTS_PER_HINT_CHUNK)
            .zip(order.par_chunks(POINTS_PER_HINT_CHUNK))
            .for_each_init(Scratch::default, |scratch, (found, indices)| {
                let chunk: Vec<DVec3> = indices.iter().map(|&i| points[i]).collect();
                let mut hint = None;
                let mut out = Vec::with_capacity(chunk.len());
                let mut start = 0;
                while start < chunk.len() {
                    let end = group_end(&chunk, start, radius);
                    let group = &chunk[start..end];
                    hint = self.closest_in_group(group, hint, radius, scratch, &mut out);
                    start = end;
                }
                debug_assert_eq!(out.len(), chunk.len());
                for (slot, (&p, &nearest)) in found.iter_mut().zip(chunk.iter().zip(&out)) {
                    *slot = keep(p, nearest);
                }
            });
        let mut by_index = vec![T::default(); points.len()];
        for (&index, value) in order.iter().zip(found) {
            by_index[index] = value;
        }
        by_index
    }

    /// Indices of `points` sorted by the Morton code of each point in the root box, at
    /// [`MORTON_AXIS_BITS`] per axis (then by index; non-finite points last), by a stable
    /// radix sort of the codes.
    fn spatial_order(&self, points: &[DVec3]) -> Vec<usize> {
        use rayon::prelude::*;
        let root = &self.nodes[0];
        let scale = DVec3::splat(MORTON_CELLS as f64)
            / (root.max - root.min).max(DVec3::splat(f64::MIN_POSITIVE));
        let coded: Vec<(u32, usize)> = points
            .par_iter()
            .enumerate()
            .filter(|(_, p)| p.is_finite())
            .map(|(index, &p)| (morton_code((p - root.min) * scale), index))
            .collect();
        radix_sort_by_code(coded)
            .into_iter()
            .map(|(_, index)| index)
            .chain((0..points.len()).filter(|&i| !points[i].is_finite()))
            .collect()
    }

    /// Appends the nearest entry of each of `group` to `out`. `hint` is the entry nearest to
    /// the last point before the group and that point: when the group's first point is within
    /// `radius` of it, the entry bounds the group's search, else the first point's own search
    /// gives the bound. Returns the same pair for the group's last finite point.
    fn closest_in_group(
        &self,
        group: &[DVec3],
        hint: Option<(usize, DVec3)>,
        radius: f64,
        scratch: &mut Scratch,
        out: &mut Vec<Option<Nearest>>,
    ) -> Option<(usize, DVec3)> {
        let first = group[0];
        if !first.is_finite() {
            out.extend(group.iter().map(|_| None));
            return hint;
        }
        let near_hint = hint.filter(|&(_, at)| at.distance_squared(first) <= radius * radius);
        let hint = match near_hint {
            Some((entry, _)) => entry,
            None => {
                let (entry, weights, squared) =
                    self.closest_entry(first, f64::INFINITY, hint.map(|h| h.0))?;
                if group.len() == 1 {
                    out.push(Some((entry, weights, squared)));
                    return Some((entry, first));
                }
                entry
            }
        };
        scratch.bounds.clear();
        scratch.bounds.extend(
            group
                .iter()
                .map(|&p| p.is_finite().then(|| self.entry_distance(p, hint))),
        );
        let within_reach = self.leaves_near_group(group, scratch);
        let mut last = (hint, first);
        for (&p, bound) in group.iter().zip(&scratch.bounds) {
            let nearest = bound.map(|bound| {
                if within_reach {
                    self.nearest_in_leaves(p, bound, &scratch.leaves)
                } else {
                    // The previous point's triangle is nearer than the group's, as a rule.
                    self.closest_entry(p, f64::INFINITY, Some(last.0))
                        .unwrap_or(bound)
                }
            });
            if let Some((entry, _, _)) = nearest {
                last = (entry, p);
            }
            out.push(nearest);
        }
        Some(last)
    }

    /// The closest point of leaf entry `entry` to `p`, as a [`Nearest`].
    fn entry_distance(&self, p: DVec3, entry: usize) -> Nearest {
        self.entry_within(p, self.frame.point(p), entry, f64::INFINITY)
            .expect("every entry is within an infinite bound")
    }

    /// Fills `scratch.leaves` with every leaf within the largest bound of `scratch.bounds` of
    /// the box of the group's finite points; false when there are more than
    /// [`MAX_GROUP_LEAVES`] (the list is then incomplete).
    fn leaves_near_group(&self, group: &[DVec3], scratch: &mut Scratch) -> bool {
        let (mut min, mut max, mut reach) = (DVec3::INFINITY, DVec3::NEG_INFINITY, 0.0f64);
        for (&p, bound) in group.iter().zip(&scratch.bounds) {
            if let Some((_, _, distance)) = bound {
                (min, max, reach) = (min.min(p), max.max(p), reach.max(*distance));
            }
        }
        let (lower, upper) = (self.frame.point(min), self.frame.point(max));
        scratch.leaves.clear();
        scratch.stack.clear();
        scratch.stack.push(0);
        while let Some(index) = scratch.stack.pop() {
            let gap = self.node_boxes[index as usize].gap_squared(lower, upper);
            if self.frame.exceeds(gap, reach) {
                continue;
            }
            let node = &self.nodes[index as usize];
            if node.is_leaf() {
                if scratch.leaves.len() == MAX_GROUP_LEAVES {
                    return false;
                }
                scratch.leaves.push(index);
            } else {
                scratch.stack.extend(node.children().map(|c| c as u32));
            }
        }
        true
    }

    /// The entry nearest to `p` among `bound` and the triangles of `leaves`.
    fn nearest_in_leaves(&self, p: DVec3, bound: Nearest, leaves: &[u32]) -> Nearest {
        let q = self.frame.point(p);
        let mut best = bound;
        for &leaf in leaves {
            if self
                .frame
                .exceeds(self.node_boxes[leaf as usize].gap_squared(q, q), best.2)
            {
                continue;
            }
            // The bound's own entry is not measured twice.
            let node = &self.nodes[leaf as usize];
            for entry in node.entries().filter(|&entry| entry != bound.0) {
                if let Some(candidate) = self.entry_within(p, q, entry, best.2) {
                    if candidate.2 < best.2 {
                        best = candidate;
                    }
                }
            }
        }
        best
    }
}

/// Bits per axis of the Morton codes that order the points: 1,024 cells per axis of the
/// tree's box, so a cell is a thousandth of its size; points of one cell keep their input order.
const MORTON_AXIS_BITS: u32 = 10;

/// Bits of the code sorted per pass of [`radix_sort_by_code`].
const RADIX_BITS: u32 = 10;

/// Cells per axis of the Morton codes.
const MORTON_CELLS: usize = 1 << MORTON_AXIS_BITS;

/// The Morton code of a finite point given in cells of the root box ([`MORTON_CELLS`] per
/// axis); points outside the box are clamped into it.
fn morton_code(cell: DVec3) -> u32 {
    let spread = |x: f64| SPREAD_BITS[x.clamp(0.0, (MORTON_CELLS - 1) as f64) as usize];
    spread(cell.x) | (spread(cell.y) << 1) | (spread(cell.z) << 2)
}

/// Each 10-bit cell coordinate with two zero bits after each of its bits, the bits of one
/// axis in a Morton code: a table, cheaper per point than the shifts that build it.
const SPREAD_BITS: [u32; MORTON_CELLS] = {
    let mut table = [0u32; MORTON_CELLS];
    let mut value = 0;
    while value < table.len() {
        let mut bit = 0;
        while bit < MORTON_AXIS_BITS {
            table[value] |= ((value as u32 >> bit) & 1) << (3 * bit);
            bit += 1;
        }
        value += 1;
    }
    table
};

/// `coded` sorted by code, stably (equal codes keep their order): a least significant digit
/// radix sort, [`RADIX_BITS`] of the 30-bit code per pass.
fn radix_sort_by_code(mut coded: Vec<(u32, usize)>) -> Vec<(u32, usize)> {
    let mut sorted = vec![(0, 0); coded.len()];
    let buckets = 1usize << RADIX_BITS;
    for shift in (0..3 * MORTON_AXIS_BITS).step_by(RADIX_BITS as usize) {
        let digit = |code: u32| ((code >> shift) as usize) & (buckets - 1);
        let mut starts = vec![0usize; buckets + 1];
        coded
            .iter()
            .for_each(|&(code, _)| starts[digit(code) + 1] += 1);
        for bucket in 0..buckets {
            starts[bucket + 1] += starts[bucket];
        }
        for &item in &coded {
            let slot = &mut starts[digit(item.0)];
            sorted[*slot] = item;
            *slot += 1;
        }
        std::mem::swap(&mut coded, &mut sorted);
    }
    coded
}

/// The end of the group that starts at `chunk[start]`: the points after it while they are
/// within `radius` of it, at most [`POINTS_PER_GROUP`] in all. A non-finite point is a group
/// of its own.
fn group_end(chunk: &[DVec3], start: usize, radius: f64) -> usize {
    let last = chunk.len().min(start + POINTS_PER_GROUP);
    let first = chunk[start];
    (start + 1..last)
        .find(|&i| {
            let distance = chunk[i].distance_squared(first);
            distance.is_nan() || distance > radius * radius
        })
        .unwrap_or(last)
}

#[cfg(test)]
mod tests {
    use super::{morton_code, radix_sort_by_code};
    use glam::DVec3;

    #[test]
    fn the_radix_sort_orders_by_code_and_keeps_equal_codes_in_order() {
        let coded: Vec<(u32, usize)> = (0..5000)
            .map(|i| (((i * 7919) % 1301) as u32 * 823_001 % (1 << 30), i))
            .collect();
        let mut expected = coded.clone();
        expected.sort_by_key(|&(code, _)| code);
        assert_eq!(radix_sort_by_code(coded), expected);
    }

    #[test]
    fn morton_codes_interleave_the_axes_and_clamp_to_the_box() {
        assert_eq!(morton_code(DVec3::new(1.0, 0.0, 0.0)), 0b001);
        assert_eq!(morton_code(DVec3::new(0.0, 1.0, 0.0)), 0b010);
        assert_eq!(morton_code(DVec3::new(0.0, 0.0, 1.0)), 0b100);
        assert_eq!(morton_code(DVec3::splat(2.0)), 0b111_000);
        assert_eq!(morton_code(DVec3::splat(5000.0)), (1 << 30) - 1);
        assert_eq!(morton_code(DVec3::splat(-3.0)), 0);
    }
}
