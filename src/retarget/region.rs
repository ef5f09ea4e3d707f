//! The body region the fit is measured on, as in the paper's Table 2: torso, arms and legs.
//! Head, hands and feet are left out: a skin point is in the region unless its nearest bone of
//! the rig lies beyond an end joint (in the subtree of a wrist, ankle or head end joint).

use crate::cage::rays::point_segment_distance;
use crate::skeleton::Skeleton;
use glam::DVec3;

/// Per point: whether it belongs to the torso, arms or legs of `rig` capped at `end_joints`.
pub fn body_region(rig: &Skeleton, end_joints: &[usize], points: &[DVec3]) -> Vec<bool> {
    let beyond = beyond_end_joints(rig, end_joints);
    let bones: Vec<(DVec3, DVec3, bool)> = (0..rig.len())
        .filter_map(|j| {
            rig.parent(j)
                .map(|p| (rig.position(p), rig.position(j), !beyond[p]))
        })
        .collect();
    use rayon::prelude::*;
    points
        .par_iter()
        .with_min_len(256)
        .map(|&p| {
            // The first of the nearest bones, each bone's distance taken once.
            let nearest = bones
                .iter()
                .map(|bone| (point_segment_distance(p, bone.0, bone.1), bone.2))
                .reduce(|best, next| if next.0 < best.0 { next } else { best });
            nearest.is_some_and(|(_, in_region)| in_region)
        })
        .collect()
}

/// Faces of `triangles` whose three corners are all in `vertex_region`.
pub fn face_region(triangles: &[[u32; 3]], vertex_region: &[bool]) -> Vec<bool> {
    triangles
        .iter()
        .map(|t| t.iter().all(|&v| vertex_region[v as usize]))
        .collect()
}

/// Joints that are end joints or below one; each joint's path up is walked once (the walk
/// stops at a joint already decided), so a long chain costs linear time.
fn beyond_end_joints(rig: &Skeleton, end_joints: &[usize]) -> Vec<bool> {
    let mut is_end = vec![false; rig.len()];
    end_joints.iter().for_each(|&e| is_end[e] = true);
    let mut known: Vec<Option<bool>> = vec![None; rig.len()];
    for start in 0..rig.len() {
        let mut path = Vec::new();
        let mut joint = Some(start);
        let answer = loop {
            match joint {
                None => break false,
                Some(k) if is_end[k] => break true,
                Some(k) => match known[k] {
                    Some(a) => break a,
                    None => {
                        path.push(k);
                        joint = rig.parent(k);
                    }
                },
            }
        };
        path.into_iter().for_each(|k| known[k] = Some(answer));
        if is_end[start] {
            known[start] = Some(true);
        }
    }
    known.into_iter().map(|k| k.unwrap_or(false)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample_data::{character, END_JOINTS};

    #[test]
    fn region_drops_head_hands_and_feet() {
        let (skin, rig) = character("template").unwrap();
        let ends = rig.find_all(&END_JOINTS).unwrap();
        let region = body_region(&rig, &ends, skin.positions());
        let inside = region.iter().filter(|&&r| r).count();
        let fraction = inside as f64 / region.len() as f64;
        assert!((0.3..0.9).contains(&fraction), "{fraction}");
        let top = skin
            .positions()
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.y.total_cmp(&b.1.y))
            .unwrap()
            .0;
        let lowest = skin
            .positions()
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.y.total_cmp(&b.1.y))
            .unwrap()
            .0;
        assert!(!region[top], "the top of the head is out");
        assert!(!region[lowest], "the sole is out");
        let belly = skin
            .positions()
            .iter()
            .enumerate()
            .filter(|(_, p)| p.x.abs() < 0.2 && (1.5..2.5).contains(&p.y) && p.z > 0.0)
            .map(|(i, _)| i)
            .next()
            .unwrap();
        assert!(region[belly], "the belly is in");
    }
}
