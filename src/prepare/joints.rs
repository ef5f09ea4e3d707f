//! Rig preparation: a cage-skeleton joint just outside the skin (auto-rigged heavy bodies,
//! hip joints on the crotch surface, head joints behind the skull) is moved inside.
//!
//! A joint outside by at most [`MAX_JOINT_FIX`] of the skin's diagonal moves to the middle of
//! the skin's chord through its local cross-section (the plane across its bone): of rays cast
//! in that plane, the one that enters the skin nearest gives the chord from where it enters
//! to where it leaves again. When no ray in the plane meets the skin, the chord is along the
//! line to the nearest skin point. Joints farther out are refused, each named with its
//! distance. Joints merged into one cage node (zero-length bones) move together.

use super::{PrepareError, PrepareProblem};
use crate::mesh::Mesh;
use crate::skeleton::{CageSkeleton, Skeleton};
use glam::DVec3;
use serde::Serialize;

/// How far outside the skin (as a fraction of its diagonal) a joint may lie and still be moved.
pub(crate) const MAX_JOINT_FIX: f64 = 0.02;
/// Rays cast around a joint in its cross-section plane.
const SECTION_RAYS: usize = 32;

/// A joint that was moved inside the skin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MovedJoint {
    pub joint: String,
    pub from: [f64; 3],
    pub to: [f64; 3],
    /// Distance from the joint to the skin before the move.
    pub outside_by: f64,
    pub outside_percent: f64,
}

/// Moves the joints of `rig`'s cage skeleton (for `end_joints`) that lie just outside `skin`
/// inside it; returns the rig with the moved joints and the moves. Lists every joint too far
/// outside (up to `max_problems`).
pub fn prepare_joints(
    skin: &Mesh,
    rig: &Skeleton,
    end_joints: &[usize],
    max_problems: usize,
) -> Result<(Skeleton, Vec<MovedJoint>), crate::Error> {
    let cage = CageSkeleton::new(rig, end_joints)?;
    let bvh = skin.bvh();
    let diagonal = skin.diagonal();
    let mut positions = rig.positions().to_vec();
    let mut moves = Vec::new();
    let mut problems = Vec::new();
    for node in (0..cage.len()).filter(|&n| !bvh.contains(cage.position(n))) {
        let at = cage.position(node);
        let distance = bvh.closest_point(at).map_or(f64::INFINITY, |c| c.distance);
        let outside = |distance: f64| PrepareProblem::JointOutside {
            joint: cage.name(node).to_string(),
            distance,
            percent: 100.0 * distance / diagonal,
        };
        let target = (distance <= MAX_JOINT_FIX * diagonal)
            .then(|| inside_point(skin, at, bone_direction(&cage, node)))
            .flatten();
        match target {
            Some(to) => {
                cage.merged_joints(node)
                    .iter()
                    .for_each(|&j| positions[j] = to);
                moves.push(MovedJoint {
                    joint: cage.name(node).to_string(),
                    from: at.to_array(),
                    to: to.to_array(),
                    outside_by: distance,
                    outside_percent: 100.0 * distance / diagonal,
                });
            }
            None => problems.push(outside(distance)),
        }
    }
    if !problems.is_empty() {
        return Err(PrepareError::new(problems, max_problems).into());
    }
    let parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let names = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    Ok((Skeleton::new(&positions, &parents, names)?, moves))
}

/// The direction of the bone through `node`: the mean of its incoming and outgoing bones.
fn bone_direction(cage: &CageSkeleton, node: usize) -> DVec3 {
    let at = cage.position(node);
    let incoming = cage
        .parent(node)
        .map_or(DVec3::ZERO, |p| (at - cage.position(p)).normalize_or_zero());
    let outgoing: DVec3 = cage
        .children(node)
        .iter()
        .map(|&c| (cage.position(c) - at).normalize_or_zero())
        .sum();
    (incoming + outgoing.normalize_or_zero()).normalize_or(DVec3::Y)
}

/// The middle of the chord of the nearest entry into the skin from `at` (outside it), in the
/// plane across `direction`, or along the line to the nearest skin point.
fn inside_point(skin: &Mesh, at: DVec3, direction: DVec3) -> Option<DVec3> {
    let bvh = skin.bvh();
    let u = direction.any_orthonormal_vector();
    let v = direction.cross(u);
    let chord = |ray: DVec3| -> Option<(f64, DVec3)> {
        let hits = bvh.all_hits(at, ray);
        let entry = hits.iter().position(|h| h.facing < 0.0)?;
        let exit = hits.get(entry + 1)?;
        let mid = (hits[entry].point + exit.point) * 0.5;
        bvh.contains(mid).then_some((hits[entry].t, mid))
    };
    let in_plane = (0..SECTION_RAYS)
        .filter_map(|k| {
            let angle = std::f64::consts::TAU * k as f64 / SECTION_RAYS as f64;
            chord(u * angle.cos() + v * angle.sin())
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    in_plane
        .or_else(|| {
            let nearest = bvh.closest_point(at)?.point;
            chord((nearest - at).normalize_or_zero())
        })
        .map(|(_, mid)| mid)
}
