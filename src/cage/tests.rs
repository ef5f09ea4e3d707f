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
