//! Junction hubs: where three or more links of the cage skeleton meet (pelvis, chest, a
//! quadruped's pelvis with a tail).
//!
//! A hub is a set of cage skeleton nodes: every junction node, plus the linear nodes where a
//! link really branches off further out. A link's first node is absorbed when its bone leaves
//! the junction nearly parallel to another link (within [`ABSORB_PARALLEL_DEGREES`]) and the
//! bone after it turns by more than [`ABSORB_TURN_DEGREES`]. In the sample rig the clavicle
//! heads sit high above `spine_03`, beside the neck: the bones `spine_03 -> clavicle_*` run up
//! with the neck and the arms branch off sideways at the clavicles, so the clavicles belong to
//! the chest junction and the arm's first cross-section to the shoulder. The hip bones
//! (pelvis -> thigh) leave sideways, so the thighs stay links. Junctions joined by a bone,
//! directly or through an absorbed node, form one hub. The rule looks only at the skeleton,
//! so the same rig structure always gives the same hubs.
//!
//! Each link of a hub ends at its *ring node*: the first node outside the hub. The hub's rays
//! start at its centre (the centroid of its ring nodes, or its first junction when that centroid
//! is outside the skin); its junction plane is the best-fit plane of the directions from the
//! centre to the ring nodes, and links are ordered by angle around the plane normal.

use crate::skeleton::{CageSkeleton, JointKind};
use glam::{DMat3, DVec3};

/// A link whose first bone is within this angle of another link's may be absorbed.
pub(crate) const ABSORB_PARALLEL_DEGREES: f64 = 30.0;
/// ... if the bone after it turns by more than this angle.
pub(crate) const ABSORB_TURN_DEGREES: f64 = 45.0;

/// One link of a hub: the bone from a hub node to the first node outside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Link {
    /// The hub node the link leaves from.
    pub inner: usize,
    /// The first node outside the hub, where the link's cross-section sits.
    pub ring_node: usize,
}

/// A junction hub and its links in rig order (by ring node).
#[derive(Debug, Clone)]
pub struct Hub {
    /// Hub nodes in increasing order; the first is a junction and stands for the hub.
    pub nodes: Vec<usize>,
    pub links: Vec<Link>,
}

impl Hub {
    pub fn primary(&self) -> usize {
        self.nodes[0]
    }
}

/// The hubs of a cage skeleton, in order of their first node.
pub fn find_hubs(skeleton: &CageSkeleton) -> Vec<Hub> {
    let in_hub = hub_membership(skeleton);
    let mut taken = vec![false; skeleton.len()];
    let mut hubs = Vec::new();
    for start in 0..skeleton.len() {
        if !in_hub[start] || taken[start] {
            continue;
        }
        let nodes = flood(skeleton, &in_hub, &mut taken, start);
        let mut links: Vec<Link> = nodes
            .iter()
            .flat_map(|&inner| {
                skeleton
                    .neighbours(inner)
                    .into_iter()
                    .filter(|&m| !in_hub[m])
                    .map(move |ring_node| Link { inner, ring_node })
            })
            .collect();
        links.sort_by_key(|l| l.ring_node);
        hubs.push(Hub { nodes, links });
    }
    hubs
}

/// Junction nodes and the linear nodes absorbed into them.
fn hub_membership(skeleton: &CageSkeleton) -> Vec<bool> {
    let is_junction = |n: usize| skeleton.kind(n) == JointKind::Junction;
    let mut in_hub: Vec<bool> = (0..skeleton.len()).map(is_junction).collect();
    for junction in (0..skeleton.len()).filter(|&n| is_junction(n)) {
        for neighbour in skeleton.neighbours(junction) {
            let absorbed = skeleton.kind(neighbour) == JointKind::Linear
                && runs_alongside_another_link(skeleton, junction, neighbour)
                && turns_sharply(skeleton, junction, neighbour);
            if absorbed {
                in_hub[neighbour] = true;
            }
        }
    }
    in_hub
}

/// Whether the bone `junction -> node` leaves nearly parallel to another bone of the junction.
fn runs_alongside_another_link(skeleton: &CageSkeleton, junction: usize, node: usize) -> bool {
    let direction =
        |m: usize| (skeleton.position(m) - skeleton.position(junction)).normalize_or_zero();
    let own = direction(node);
    let limit = ABSORB_PARALLEL_DEGREES.to_radians().cos();
    skeleton
        .neighbours(junction)
        .into_iter()
        .filter(|&m| m != node)
        .any(|m| own.dot(direction(m)) > limit)
}

/// Whether the bone after `from -> node` turns by more than the absorb angle.
fn turns_sharply(skeleton: &CageSkeleton, from: usize, node: usize) -> bool {
    let next = skeleton.neighbours(node).into_iter().find(|&m| m != from);
    let Some(next) = next else { return false };
    let incoming = (skeleton.position(node) - skeleton.position(from)).normalize_or_zero();
    let outgoing = (skeleton.position(next) - skeleton.position(node)).normalize_or_zero();
    incoming.dot(outgoing) < ABSORB_TURN_DEGREES.to_radians().cos()
}

/// The hub nodes connected to `start`; `taken` marks the nodes already in a hub (these
/// included), so every node is visited once however large the hub.
fn flood(skeleton: &CageSkeleton, in_hub: &[bool], taken: &mut [bool], start: usize) -> Vec<usize> {
    let mut nodes = vec![start];
    taken[start] = true;
    let mut next = 0;
    while next < nodes.len() {
        let node = nodes[next];
        next += 1;
        for m in skeleton.neighbours(node) {
            if in_hub[m] && !std::mem::replace(&mut taken[m], true) {
                nodes.push(m);
            }
        }
    }
    nodes.sort_unstable();
    nodes
}

/// Where a hub sits and how its links are arranged around it.
#[derive(Debug, Clone)]
pub struct HubFrame {
    /// Origin of the hub's rays (the ring rays of links that continue the junction start
    /// from their own sections and run towards it).
    pub centre: DVec3,
    /// Unit normal of the junction plane; its sign is chosen by the caller (see [`HubFrame::flip`]).
    pub normal: DVec3,
    /// A unit vector in the junction plane that angles are measured from.
    pub reference: DVec3,
    /// Indices into the hub's links, sorted counter-clockwise around `normal`.
    pub order: Vec<usize>,
    /// Angle of each link (same indexing as the hub's links) around `normal`, in [0, 2 pi).
    pub angles: Vec<f64>,
}

impl HubFrame {
    /// The frame of `hub` with rays from `centre`.
    pub fn new(skeleton: &CageSkeleton, hub: &Hub, centre: DVec3) -> HubFrame {
        let directions = link_directions(skeleton, hub, centre);
        let mut normal = plane_normal(&directions);
        if signed_turn(&directions, normal) < 0.0 {
            normal = -normal;
        }
        HubFrame::with_normal(&directions, centre, normal)
    }

    /// The same hub seen from the other side.
    pub fn flip(&self, skeleton: &CageSkeleton, hub: &Hub) -> HubFrame {
        HubFrame::with_normal(
            &link_directions(skeleton, hub, self.centre),
            self.centre,
            -self.normal,
        )
    }

    fn with_normal(directions: &[DVec3], centre: DVec3, normal: DVec3) -> HubFrame {
        let reference = (directions[0] - normal * directions[0].dot(normal))
            .normalize_or(normal.any_orthonormal_vector());
        let mut frame = HubFrame {
            centre,
            normal,
            reference,
            order: Vec::new(),
            angles: Vec::new(),
        };
        frame.angles = directions.iter().map(|&d| frame.angle_of(d)).collect();
        let angles = &frame.angles;
        let mut order: Vec<usize> = (0..directions.len()).collect();
        order.sort_by(|&a, &b| angles[a].total_cmp(&angles[b]).then(a.cmp(&b)));
        // Link 0 defines the reference, so its angle is 0 up to rounding (which may wrap it to
        // just below 2 pi): start the cyclic order at link 0 so rounding cannot rotate it.
        let first = order.iter().position(|&l| l == 0).unwrap_or(0);
        order.rotate_left(first);
        frame.order = order;
        frame
    }

    /// Unit direction in the junction plane at `angle` around the normal.
    pub fn in_plane(&self, angle: f64) -> DVec3 {
        self.reference * angle.cos() + self.normal.cross(self.reference) * angle.sin()
    }

    /// The angle of `direction` around the normal, in [0, 2 pi).
    pub fn angle_of(&self, direction: DVec3) -> f64 {
        let side = self.normal.cross(self.reference);
        direction
            .dot(side)
            .atan2(direction.dot(self.reference))
            .rem_euclid(std::f64::consts::TAU)
    }

    /// The angle halfway between the ring vertices that bound the gap after sorted link `k`,
    /// seen from the centre: `last` on link `k`'s ring and `first` on the next link's. The
    /// half-angle vertex then lands between the two rings on the skin even where a ring sits
    /// far from its joint (a waist above a low pelvis, a thigh section slid down its bone).
    /// Falls back to the middle of the links' gap when the vertices' middle lies outside it.
    pub fn ring_gap_bisector(&self, k: usize, last: DVec3, first: DVec3) -> f64 {
        let here = self.angles[self.order[k]];
        let gap = counter_clockwise_gap(here, self.angles[self.order[(k + 1) % self.order.len()]]);
        let from = self.angle_of(last - self.centre);
        let middle = from + 0.5 * counter_clockwise_gap(from, self.angle_of(first - self.centre));
        if counter_clockwise_gap(here, middle) < gap {
            middle
        } else {
            here + 0.5 * gap
        }
    }
}

/// The counter-clockwise angle from `from` to `to`, in (0, 2 pi]: a full turn when they coincide.
fn counter_clockwise_gap(from: f64, to: f64) -> f64 {
    let gap = (to - from).rem_euclid(std::f64::consts::TAU);
    if gap == 0.0 {
        std::f64::consts::TAU
    } else {
        gap
    }
}

/// The centroid of a hub's ring nodes.
pub fn ring_centroid(skeleton: &CageSkeleton, hub: &Hub) -> DVec3 {
    hub.links
        .iter()
        .map(|l| skeleton.position(l.ring_node))
        .sum::<DVec3>()
        / hub.links.len() as f64
}

fn link_directions(skeleton: &CageSkeleton, hub: &Hub, centre: DVec3) -> Vec<DVec3> {
    hub.links
        .iter()
        .map(|l| {
            let d = skeleton.position(l.ring_node) - centre;
            d.normalize_or(
                (skeleton.position(l.ring_node) - skeleton.position(l.inner))
                    .normalize_or(DVec3::X),
            )
        })
        .collect()
}

/// How the links turn around `normal` in rig order: the sum of cross products of consecutive
/// directions. Positive when rig order runs counter-clockwise.
fn signed_turn(directions: &[DVec3], normal: DVec3) -> f64 {
    (0..directions.len())
        .map(|i| {
            directions[i]
                .cross(directions[(i + 1) % directions.len()])
                .dot(normal)
        })
        .sum()
}

/// Normal of the best-fit plane through the origin of unit directions: the eigenvector of the
/// smallest eigenvalue of sum(d d^T).
fn plane_normal(directions: &[DVec3]) -> DVec3 {
    let scatter = directions.iter().fold(DMat3::ZERO, |m, d| {
        m + DMat3::from_cols(*d * d.x, *d * d.y, *d * d.z)
    });
    smallest_eigenvector(scatter)
}

/// Smallest-eigenvalue eigenvector of a symmetric 3x3 matrix by cyclic Jacobi rotations.
pub fn smallest_eigenvector(m: DMat3) -> DVec3 {
    let mut a = m.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _sweep in 0..32 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        if off < 1e-30 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            rotate(&mut a, &mut v, p, q, c, s);
        }
    }
    let smallest = (0..3)
        .min_by(|&i, &j| a[i][i].total_cmp(&a[j][j]))
        .unwrap_or(0);
    DVec3::new(v[smallest][0], v[smallest][1], v[smallest][2]).normalize()
}

/// Applies the Jacobi rotation in the (p, q) plane: a <- J^T a J, v <- v J (columns of v are
/// the eigenvectors; `v[c]` is column c).
#[allow(clippy::needless_range_loop)] // the textbook index form of the rotation
fn rotate(a: &mut [[f64; 3]; 3], v: &mut [[f64; 3]; 3], p: usize, q: usize, c: f64, s: f64) {
    for k in 0..3 {
        let (akp, akq) = (a[k][p], a[k][q]);
        a[k][p] = c * akp - s * akq;
        a[k][q] = s * akp + c * akq;
    }
    for k in 0..3 {
        let (apk, aqk) = (a[p][k], a[q][k]);
        a[p][k] = c * apk - s * aqk;
        a[q][k] = s * apk + c * aqk;
    }
    let (vp, vq) = (v[p], v[q]);
    for k in 0..3 {
        v[p][k] = c * vp[k] - s * vq[k];
        v[q][k] = s * vp[k] + c * vq[k];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvector_of_a_flat_scatter_is_its_normal() {
        let dirs = [
            DVec3::X,
            DVec3::new(-0.5, 0.8, 0.0).normalize(),
            DVec3::new(-0.3, -0.9, 0.0).normalize(),
        ];
        let n = plane_normal(&dirs);
        assert!((n.z.abs() - 1.0).abs() < 1e-12, "{n}");
        let tilted = DMat3::from_rotation_x(0.7) * DMat3::from_rotation_y(-1.1);
        let n = plane_normal(&dirs.map(|d| tilted * d));
        assert!((n.dot(tilted * DVec3::Z).abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn half_angle_rays_bisect_the_neighbouring_ring_vertices() {
        let frame = HubFrame {
            centre: DVec3::ZERO,
            normal: DVec3::Z,
            reference: DVec3::X,
            order: vec![0, 1],
            angles: vec![0.5, 2.0],
        };
        let at = |angle: f64| DVec3::new(angle.cos(), angle.sin(), 0.3);
        // A ring vertex may lie outside its link's angle; the middle is still in the gap.
        assert!((frame.ring_gap_bisector(0, at(0.3), at(2.3)) - 1.3).abs() < 1e-12);
        // The gap after the last link wraps around.
        let middle = frame
            .ring_gap_bisector(1, at(2.5), at(0.2))
            .rem_euclid(std::f64::consts::TAU);
        assert!((middle - (2.5 + 0.5 * (0.2 - 2.5 + std::f64::consts::TAU))).abs() < 1e-12);
        // Vertices that do not bound the gap fall back to the middle of the links' gap.
        assert!((frame.ring_gap_bisector(0, at(1.0), at(0.7)) - 1.25).abs() < 1e-12);
        assert!(
            (frame.ring_gap_bisector(1, at(0.3), at(2.1))
                - (2.0 + 0.5 * (std::f64::consts::TAU - 1.5)))
                .abs()
                < 1e-12
        );
    }
}
