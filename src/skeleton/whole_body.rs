//! The end joints of a whole-body cage: every limb reaches its tip (the last finger joints,
//! the toes, the head), so the cage holds the hands, feet and head where the paper caps it at
//! the wrists, ankles and neck and leaves the rest to extrapolation.
//!
//! The rule is a property of the rig alone, so every character of one rig gets the same cage
//! faces: the parent of every leaf joint. A rig's leaves mark where its last bones end, on or
//! beyond the skin (the sample rig's `index_03_l_end` at the fingertip, `ball_l_end` at the toe
//! tip, `head_end` above the skull), and the parent's cap reaches the skin there. A joint that
//! lies on the path to another chosen joint is dropped. On the sample rig this gives 13 end
//! joints: the third joint of each finger and thumb (so each hand is a junction of the forearm
//! and five fingers), `ball_l`/`ball_r` (the toes) and `head`.
//!
//! Known limits: a rig whose leaves are real joints inside the body (no end markers) loses its
//! last bones; every leaf counts, so face bones (eyes, jaw) become end joints too. Pass
//! explicit end joints for such rigs.

use super::Skeleton;

/// The whole-body end joints of `skeleton`, ascending.
pub fn whole_body_end_joints(skeleton: &Skeleton) -> Vec<usize> {
    let n = skeleton.len();
    let mut has_child = vec![false; n];
    (0..n)
        .filter_map(|j| skeleton.parent(j))
        .for_each(|p| has_child[p] = true);
    let mut chosen = vec![false; n];
    for leaf in (0..n).filter(|&j| !has_child[j]) {
        chosen[skeleton.parent(leaf).unwrap_or(leaf)] = true;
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
    use crate::sample_data::character;

    #[test]
    fn the_sample_rig_ends_at_the_last_finger_joints_the_toes_and_the_head() {
        let (_, rig) = character("template").unwrap();
        let ends = whole_body_end_joints(&rig);
        let mut names: Vec<String> = ends.iter().map(|&j| rig.name(j).to_string()).collect();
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
    fn each_leaf_gives_its_parent_and_a_joint_on_another_path_is_dropped() {
        // root -> a -> b -> c, a -> d: b (parent of c) is chosen, a (parent of d) is on b's path.
        let positions = [0.0, 1.0, 2.0, 3.0, 4.0].map(|x| glam::DVec3::new(x, 0.0, 0.0));
        let names: Vec<String> = ["root", "a", "b", "c", "d"].map(String::from).to_vec();
        let rig = Skeleton::new(&positions, &[-1, 0, 1, 2, 1], names).unwrap();
        assert_eq!(whole_body_end_joints(&rig), vec![2]);
    }
}
