//! The end joints of a whole-body cage: each hand and foot is followed to its tips (the last
//! finger joints, the toes), so the cage holds the hands and feet where the paper caps it at the
//! wrists and ankles and leaves the rest to extrapolation. The head keeps its end joint: its cap
//! already closes above the skull, and its children are face bones (eyes, jaw), not limbs.
//!
//! The rule is a property of the rig alone, so every character of one rig gets the same cage
//! faces. Within the subtree of a hand or foot end joint, the tips are the parents of its
//! leaves: a rig's leaves mark where its last bones end, on or beyond the skin (the sample rig's
//! `index_03_l_end` at the fingertip, `ball_l_end` at the toe tip). A tip that lies on the path
//! to another tip is dropped. On the sample rig this gives 13 end joints: the third joint of
//! each finger and thumb (so each hand is a junction of the forearm and five fingers),
//! `ball_l`/`ball_r` (the toes) and `head`.
//!
//! An end joint is the head when its name is one of the head names of the common conventions
//! ([`super::end_joints::is_head_name`]); on a rig without such names every end joint is
//! followed to its tips. Known limit: a rig whose leaves are real joints inside the body (no end
//! markers) loses its last bones; pass explicit end joints for such rigs.

use super::end_joints::{is_ancestor_or_self, is_head_name};
use super::Skeleton;

/// The whole-body end joints of `skeleton` that extend the wrist/ankle/head `end_joints`,
/// ascending.
pub fn whole_body_end_joints(skeleton: &Skeleton, end_joints: &[usize]) -> Vec<usize> {
    let n = skeleton.len();
    let mut has_child = vec![false; n];
    (0..n)
        .filter_map(|j| skeleton.parent(j))
        .for_each(|p| has_child[p] = true);
    let mut chosen = vec![false; n];
    for &end in end_joints {
        if is_head_name(skeleton.name(end)) {
            chosen[end] = true;
            continue;
        }
        let leaves = (0..n).filter(|&j| !has_child[j] && is_ancestor_or_self(skeleton, end, j));
        for leaf in leaves {
            let tip = skeleton
                .parent(leaf)
                .filter(|_| leaf != end)
                .unwrap_or(leaf);
            chosen[tip] = true;
        }
    }
    let mut on_a_path = vec![false; n];
    for j in (0..n).filter(|&j| chosen[j]) {
        let mut up = skeleton.parent(j);
        while let Some(a) = up {
            on_a_path[a] = true;
            up = skeleton.parent(a);
        }
    }
    (0..n).filter(|&j| chosen[j] && !on_a_path[j]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::end_joints::find_end_joints;
    use glam::DVec3;

    #[test]
    fn the_sample_rig_ends_at_the_last_finger_joints_the_toes_and_the_head() {
        let (_, rig) = crate::sample_data::character("template").unwrap();
        let ends = find_end_joints(&rig).unwrap().joints;
        let whole = whole_body_end_joints(&rig, &ends);
        let mut names: Vec<String> = whole.iter().map(|&j| rig.name(j).to_string()).collect();
        names.sort_unstable();
        let mut expected: Vec<String> = ["ball_l", "ball_r", "head"].map(String::from).to_vec();
        for finger in ["index", "middle", "pinky", "ring", "thumb"] {
            for side in ["l", "r"] {
                expected.push(format!("{finger}_03_{side}"));
            }
        }
        expected.sort_unstable();
        assert_eq!(names, expected);
    }

    #[test]
    fn each_leaf_gives_its_parent_and_a_tip_on_another_tips_path_is_dropped() {
        // root -> hand -> b -> c, hand -> d: b (parent of leaf c) is a tip; hand (parent of
        // leaf d) lies on b's path.
        let positions = [0.0, 1.0, 2.0, 3.0, 4.0].map(|x| DVec3::new(x, 0.0, 0.0));
        let names: Vec<String> = ["root", "hand", "b", "c", "d"].map(String::from).to_vec();
        let rig = Skeleton::new(&positions, &[-1, 0, 1, 2, 1], names).unwrap();
        assert_eq!(whole_body_end_joints(&rig, &[1]), vec![2]);
    }

    #[test]
    fn the_head_keeps_its_end_joint_even_with_face_bones_below_it() {
        // root -> head -> eye -> eye_end: the head is not followed to the eye.
        let positions = [0.0, 1.0, 2.0, 3.0].map(|x| DVec3::new(x, 0.0, 0.0));
        let names: Vec<String> = ["root", "Head", "eye", "eye_end"]
            .map(String::from)
            .to_vec();
        let rig = Skeleton::new(&positions, &[-1, 0, 1, 2], names).unwrap();
        assert_eq!(whole_body_end_joints(&rig, &[1]), vec![1]);
    }
}
