use super::*;
use crate::cage::{build_cage_for_rig, CageOptions};
use crate::mesh::Topology;
use crate::progress::Progress;
use crate::sample_data::{character, END_JOINTS};
use crate::sphere::SphereMap;

fn repaired(name: &str, density: (u32, u32, u32), threads: usize) -> (crate::mesh::Mesh, crate::cage::Cage, crate::cage::Cage, RepairReport) {
    let (skin, rig) = character(name).unwrap();
    let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
    let ends = rig.find_all(&END_JOINTS).unwrap();
    let options = CageOptions::with_density(density.0, density.1, density.2);
    let (_, cage) = build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none()).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let (fixed, report) = pool.install(|| repair_cage(&skin, &sphere, &cage, &RepairOptions::default(), Progress::none())).unwrap();
    (skin, cage, fixed, report)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "slow in a debug build; run with cargo test --release")]
fn repair_removes_3d_intersections_keeps_faces_and_stays_on_the_skin() {
    let (skin, cage, fixed, report) = repaired("fat", (8, 8, 4), 2);
    println!("fat (8,8,4): {report:?}");
    assert!(report.before.intersecting_pairs > 0, "the unrepaired dense cage intersects itself");
    assert_eq!(report.after.intersecting_pairs, 0);
    assert_eq!(report.after.degenerate_faces, 0);
    assert!(report.after.sphere_folds <= report.before.sphere_folds);
    assert_eq!(intersect::intersecting_pairs(&fixed.positions, &fixed.triangles).len(), 0, "an independent recount agrees");
    let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
    assert_eq!(folded_faces(&sphere, &cage).len(), report.before.sphere_folds);
    assert_eq!(folded_faces(&sphere, &fixed).len(), report.after.sphere_folds);
    assert_eq!(fixed.triangles, cage.triangles);
    assert_eq!(Topology::of_closed_surface(fixed.positions.len(), &fixed.triangles).unwrap().euler_characteristic(), 2);
    let tolerance = 1e-9 * skin.diagonal();
    for (p, o) in fixed.positions.iter().zip(&fixed.origins) {
        assert!(skin.bvh().closest_point(*p).unwrap().distance <= tolerance);
        assert!((skin.point_on(o.face, o.barycentric) - *p).length() <= tolerance, "provenance follows the move");
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "slow in a debug build; run with cargo test --release")]
fn repair_is_the_same_on_one_and_two_threads() {
    let (_, _, one, a) = repaired("template", (8, 4, 2), 1);
    let (_, _, two, b) = repaired("template", (8, 4, 2), 2);
    assert_eq!(one.positions, two.positions);
    assert_eq!(a.after, b.after);
}

#[test]
fn a_torus_is_not_genus_zero() {
    let (positions, triangles) = crate::mesh::test_shapes::torus(24, 12, 2.0, 0.6);
    let error = SphereMap::new(&positions, &triangles, Progress::none()).unwrap_err();
    let error = crate::Error::from(error);
    assert!(error.to_string().contains("1 handle"), "{error}");
    assert_eq!(crate::ffi::cagecast_status::of(&error), crate::ffi::cagecast_status::CAGECAST_NOT_GENUS_ZERO);
}
