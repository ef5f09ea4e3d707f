use super::*;
use crate::sample_data::{character, CHARACTERS, END_JOINTS};

fn sample_cage_skeleton(name: &str) -> (Mesh, CageSkeleton) {
    let (skin, rig) = character(name).unwrap();
    let cage_skeleton = CageSkeleton::new(&rig, &rig.find_all(&END_JOINTS).unwrap()).unwrap();
    (skin, cage_skeleton)
}

#[test]
fn sample_rig_junctions_absorb_the_clavicles_but_not_the_hips() {
    let (_, skeleton) = sample_cage_skeleton("template");
    let names = |nodes: &[usize]| {
        nodes
            .iter()
            .map(|&n| skeleton.name(n).to_string())
            .collect::<Vec<_>>()
    };
    let hubs = hub::find_hubs(&skeleton);
    assert_eq!(hubs.len(), 2);
    assert_eq!(names(&hubs[0].nodes), ["pelvis"]);
    assert_eq!(
        names(
            &hubs[0]
                .links
                .iter()
                .map(|l| l.ring_node)
                .collect::<Vec<_>>()
        ),
        ["thigh_l", "thigh_r", "spine_01"]
    );
    assert_eq!(
        names(&hubs[1].nodes),
        ["spine_03", "clavicle_l", "clavicle_r"]
    );
    let chest_links = names(
        &hubs[1]
            .links
            .iter()
            .map(|l| l.ring_node)
            .collect::<Vec<_>>(),
    );
    assert_eq!(
        chest_links,
        ["spine_02", "upperarm_l", "upperarm_r", "neck_01"]
    );
}

#[test]
fn link_order_around_each_junction_is_the_same_on_every_character() {
    let orders: Vec<Vec<Vec<usize>>> = CHARACTERS
        .iter()
        .map(|name| {
            let (skin, skeleton) = sample_cage_skeleton(name);
            hub::find_hubs(&skeleton)
                .iter()
                .map(|h| {
                    let centre = hub::ring_centroid(&skeleton, h);
                    assert!(
                        skin.bvh().contains(centre),
                        "{name}: junction centre inside the skin"
                    );
                    hub::HubFrame::new(&skeleton, h, centre).order
                })
                .collect()
        })
        .collect();
    assert!(orders.iter().all(|o| *o == orders[0]), "{orders:?}");
    assert_eq!(
        orders[0][0],
        vec![0, 1, 2],
        "a 3-link junction follows rig order by construction"
    );
}

#[test]
fn torso_junction_disks_of_a_symmetric_body_are_symmetric() {
    // The template's skin and rig are symmetric about x = 0: the faces of the pelvis's and the
    // chest's front and back disks (those with a ring or centre vertex) must be too, at any
    // d_c that is a multiple of 4. Their vertices mirror each other within 0.1% of the
    // diagonal (at (8,8,4) up to 0.013 units apart on the back of the pelvis, where rays cast
    // from the two sides do not land exactly alike).
    let (skin, skeleton) = sample_cage_skeleton("template");
    for density in [(8, 8, 4), (12, 12, 6)] {
        let options = CageOptions::with_density(density.0, density.1, density.2);
        let cage = build_cage(&skin, &skeleton, &options, Progress::none()).unwrap();
        assert_disk_faces_are_mirrored(&skin, &skeleton, &cage, &format!("{density:?}"));
    }
}

/// Asserts that every face of `cage` with a ring or centre vertex of a junction other than a
/// palm has a mirror image across x = 0 among the faces.
fn assert_disk_faces_are_mirrored(skin: &Mesh, skeleton: &CageSkeleton, cage: &Cage, label: &str) {
    let p = &cage.positions;
    let tolerance = 1e-3 * skin.diagonal();
    let mirror_of = |v: u32| {
        let image = p[v as usize] * DVec3::new(-1.0, 1.0, 1.0);
        let nearest = (0..p.len() as u32).min_by(|&u, &w| {
            (p[u as usize].distance(image)).total_cmp(&p[w as usize].distance(image))
        })?;
        (p[nearest as usize].distance(image) < tolerance).then_some(nearest)
    };
    let faces: std::collections::HashSet<[u32; 3]> = cage.triangles.iter().copied().collect();
    let rotations = |[a, b, c]: [u32; 3]| [[a, b, c], [b, c, a], [c, a, b]];
    let in_disk = |f: &[u32; 3]| {
        f.iter().any(|&v| {
            let origin = cage.origins[v as usize];
            matches!(
                origin.part,
                VertexPart::JunctionRing | VertexPart::JunctionCentre
            ) && !skeleton.is_palm(origin.node)
        })
    };
    let disk_faces: Vec<[u32; 3]> = cage.triangles.iter().copied().filter(in_disk).collect();
    let asymmetric: Vec<[u32; 3]> = disk_faces
        .iter()
        .copied()
        .filter(|&[a, b, c]| {
            let image = [a, b, c].map(mirror_of);
            // A mirror image turns the face over: its corners run the other way round.
            let [Some(a), Some(b), Some(c)] = image else {
                return true;
            };
            !rotations([a, c, b]).iter().any(|f| faces.contains(f))
        })
        .collect();
    assert!(disk_faces.len() > 300, "{} disk faces", disk_faces.len());
    assert!(
        asymmetric.is_empty(),
        "{label}: {} of {} disk faces have no mirror image: {:?}",
        asymmetric.len(),
        disk_faces.len(),
        &asymmetric[..asymmetric.len().min(8)]
    );
}
