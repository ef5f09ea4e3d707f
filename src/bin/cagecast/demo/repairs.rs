//! What the pictures of the repair show (the paper's Figure 10): on one character, the cage
//! faces that fold on the skin's spherical parameterization or cut through another face,
//! before and after the repair, and the regions of the body to zoom on.

use super::subjects::Subject;
use cagecast::cage::Cage;
use cagecast::mesh::Mesh;
use cagecast::progress::Progress;
use cagecast::repair::intersect::intersecting_pairs;
use cagecast::repair::{folded_faces, RepairOptions};
use cagecast::sphere::SphereMap;
use glam::DVec3;

/// The character whose repair is pictured, as in the paper (its fat model's shoulder).
pub const REPAIR_CHARACTER: &str = "fat";

/// The regions zoomed on: a name, the joint the box is placed by, the box centre's offset
/// from it and the box's half size, in dm (the shoulder box reaches down to the armpit).
const REGIONS: [(&str, &str, DVec3, DVec3); 2] = [
    (
        "shoulder",
        "upperarm_l",
        DVec3::new(0.0, -0.7, 0.0),
        DVec3::new(2.0, 2.0, 2.0),
    ),
    ("pelvis", "pelvis", DVec3::ZERO, DVec3::new(2.8, 2.2, 2.8)),
];

/// A cage's problem faces.
pub struct Problems {
    /// Faces that take part in an intersecting pair, ascending.
    pub intersecting: Vec<usize>,
    /// Faces that fold on the sphere, ascending.
    pub folded: Vec<usize>,
    pub intersecting_pairs: usize,
}

impl Problems {
    /// Finds the problems of `cage`, built on `skin`, which `sphere` parameterizes; folds as
    /// the default repair counts them.
    pub fn of(skin: &Mesh, sphere: &SphereMap, cage: &Cage) -> Problems {
        let pairs = intersecting_pairs(&cage.positions, &cage.triangles);
        let mut intersecting: Vec<usize> = pairs.iter().flatten().map(|&f| f as usize).collect();
        intersecting.sort_unstable();
        intersecting.dedup();
        Problems {
            intersecting,
            folded: folded_faces(
                skin,
                sphere,
                cage,
                RepairOptions::default().patch_subdivision,
            ),
            intersecting_pairs: pairs.len(),
        }
    }

    /// "before: 301 folds, 473 pairs" (short enough to sit over a zoomed panel).
    pub fn caption(&self, when: &str) -> String {
        format!(
            "{when}: {} folds, {} pairs",
            self.folded.len(),
            self.intersecting_pairs
        )
    }
}

/// The problems of a character's cage before and after the repair.
pub fn problems_before_and_after(
    subject: &Subject,
    before: &Cage,
    after: &Cage,
) -> Result<(Problems, Problems), String> {
    let sphere = SphereMap::new(
        subject.skin.positions(),
        subject.skin.triangles(),
        Progress::none(),
    )
    .map_err(|e| format!("{}: spherical parameterization: {e}", subject.name))?;
    Ok((
        Problems::of(&subject.skin, &sphere, before),
        Problems::of(&subject.skin, &sphere, after),
    ))
}

/// The boxes to zoom on in `subject`, named; a region whose joint the rig lacks is left out.
pub fn regions(subject: &Subject) -> Vec<(&'static str, (DVec3, DVec3))> {
    REGIONS
        .iter()
        .filter_map(|&(name, joint, offset, half)| {
            let centre = subject.rig.position(subject.rig.find(joint)?) + offset;
            Some((name, (centre - half, centre + half)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagecast::cage::{build_cage_for_rig, CageOptions};

    #[test]
    fn problems_list_the_folded_and_the_intersecting_faces_once() {
        let subject = Subject::load(REPAIR_CHARACTER).unwrap();
        let (_, cage) = build_cage_for_rig(
            &subject.skin,
            &subject.rig,
            &subject.ends,
            &CageOptions::default(),
            Progress::none(),
        )
        .unwrap();
        let sphere = SphereMap::new(
            subject.skin.positions(),
            subject.skin.triangles(),
            Progress::none(),
        )
        .unwrap();
        let problems = Problems::of(&subject.skin, &sphere, &cage);
        assert!(
            !problems.folded.is_empty() && problems.intersecting_pairs > 0,
            "the unrepaired (8,8,4) cage folds"
        );
        for faces in [&problems.intersecting, &problems.folded] {
            assert!(faces.windows(2).all(|w| w[0] < w[1]));
            assert!(faces.iter().all(|&f| f < cage.triangles.len()));
        }
        assert!(problems.intersecting.len() <= 2 * problems.intersecting_pairs);
        assert_eq!(
            problems.caption("before"),
            format!(
                "before: {} folds, {} pairs",
                problems.folded.len(),
                problems.intersecting_pairs
            )
        );
    }

    #[test]
    fn regions_sit_on_the_rig() {
        let subject = Subject::load(REPAIR_CHARACTER).unwrap();
        let boxes = regions(&subject);
        assert_eq!(
            boxes.iter().map(|r| r.0).collect::<Vec<_>>(),
            ["shoulder", "pelvis"]
        );
        let pelvis = subject.rig.position(subject.rig.find("pelvis").unwrap());
        let (lo, hi) = boxes[1].1;
        assert!(lo.cmplt(pelvis).all() && hi.cmpgt(pelvis).all());
    }
}
