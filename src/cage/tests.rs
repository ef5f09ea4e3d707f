use super::*;
use crate::mesh::Topology;
use crate::sample_data::{character, END_JOINTS};

fn sample_cage(name: &str, d: (u32, u32, u32)) -> (crate::mesh::Mesh, CageSkeleton, Cage) {
    let (skin, rig) = character(name).unwrap();
    let cage_skeleton = CageSkeleton::new(&rig, &rig.find_all(&END_JOINTS).unwrap()).unwrap();
    let cage = build_cage(&skin, &cage_skeleton, &CageOptions::with_density(d.0, d.1, d.2), Progress::none()).unwrap();
    (skin, cage_skeleton, cage)
}

#[test]
fn template_cage_at_842_is_closed_and_has_the_papers_count() {
    let (_skin, _, cage) = sample_cage("template", (8, 4, 2));
    println!("vertices {} triangles {} stats {:?}", cage.positions.len(), cage.triangles.len(), cage.stats);
    let topology = Topology::of_closed_surface(cage.positions.len(), &cage.triangles).unwrap();
    assert_eq!(topology.euler_characteristic(), 2);
    assert_eq!(cage.positions.len(), 508);
}

#[test]
fn print_hubs() {
    let (_skin, rig) = character("template").unwrap();
    let cs = CageSkeleton::new(&rig, &rig.find_all(&END_JOINTS).unwrap()).unwrap();
    for hub in hub::find_hubs(&cs) {
        let names: Vec<_> = hub.nodes.iter().map(|&n| cs.name(n)).collect();
        let links: Vec<_> = hub.links.iter().map(|l| (cs.name(l.inner), cs.name(l.ring_node))).collect();
        println!("hub {names:?} links {links:?}");
    }
}

#[test]
fn print_frames() {
    for name in crate::sample_data::CHARACTERS {
        let (skin, rig) = character(name).unwrap();
        let cs = CageSkeleton::new(&rig, &rig.find_all(&END_JOINTS).unwrap()).unwrap();
        for hub in hub::find_hubs(&cs) {
            let centre = hub::ring_centroid(&cs, &hub);
            let f = hub::HubFrame::new(&cs, &hub, centre);
            println!("{name} inside {} normal {:.3} order {:?} angles {:?}", skin.bvh().contains(centre), f.normal, f.order, f.angles.iter().map(|a| (a.to_degrees() * 10.0).round() / 10.0).collect::<Vec<_>>());
        }
    }
}
