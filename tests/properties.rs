//! Property-based tests of invariants (proptest): cages follow rigid motions and uniform
//! scales of their inputs, do not depend on the order joints are listed in, and mean value
//! weights reproduce points anywhere inside random star-shaped cages, on and near their
//! faces, edges and vertices.

#[path = "common/sample_data.rs"]
mod sample_data;

#[path = "common/icosahedron.rs"]
mod icosahedron;

use cagecast::cage::{build_cage_for_rig, Cage, CageOptions};
use cagecast::mesh::Mesh;
use cagecast::mvc::{MvcCage, MvcScratch};
use cagecast::progress::Progress;
use cagecast::skeleton::Skeleton;
use glam::{DMat3, DQuat, DVec3};
use proptest::prelude::*;
use sample_data::{character, END_JOINTS};
use std::sync::OnceLock;

fn template() -> &'static (Mesh, Skeleton) {
    static TEMPLATE: OnceLock<(Mesh, Skeleton)> = OnceLock::new();
    TEMPLATE.get_or_init(|| character("template").unwrap())
}

fn rig_positions(rig: &Skeleton) -> Vec<DVec3> {
    (0..rig.len()).map(|j| rig.position(j)).collect()
}

fn rig_parents(rig: &Skeleton) -> Vec<i64> {
    (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect()
}

fn rig_names(rig: &Skeleton) -> Vec<String> {
    (0..rig.len()).map(|j| rig.name(j).to_string()).collect()
}

fn cage_of(skin: &Mesh, rig: &Skeleton) -> Cage {
    let ends = rig.find_all(&END_JOINTS).unwrap();
    let options = CageOptions::with_density(8, 2, 2);
    build_cage_for_rig(skin, rig, &ends, &options, Progress::none())
        .unwrap()
        .1
}

fn reference_cage() -> &'static Cage {
    static CAGE: OnceLock<Cage> = OnceLock::new();
    CAGE.get_or_init(|| {
        let (skin, rig) = template();
        cage_of(skin, rig)
    })
}

fn rotation() -> impl Strategy<Value = DQuat> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("a direction", |(a, b, c, d)| {
            a * a + b * b + c * c + d * d > 0.01
        })
        .prop_map(|(a, b, c, d)| DQuat::from_xyzw(a, b, c, d).normalize())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// A rigid motion and a uniform scale (1e-6..1e6) of skin and rig give the same faces
    /// and the moved cage vertices.
    #[test]
    fn rigid_motions_and_uniform_scales_move_the_cage_with_the_character(
        rotation in rotation(),
        log_scale in -6.0..6.0f64,
        shift in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
    ) {
        let (skin, rig) = template();
        let scale = 10f64.powf(log_scale);
        let shift = DVec3::new(shift.0, shift.1, shift.2) * 10.0 * scale;
        let matrix = DMat3::from_quat(rotation) * scale;
        let moved = |p: DVec3| matrix * p + shift;
        let moved_skin = Mesh::from_triangles(
            &skin.positions().iter().map(|&p| moved(p)).collect::<Vec<_>>(),
            skin.triangles(),
        ).unwrap();
        let moved_rig = Skeleton::new(
            &rig_positions(rig).into_iter().map(moved).collect::<Vec<_>>(),
            &rig_parents(rig),
            rig_names(rig),
        ).unwrap();
        let reference = reference_cage();
        let cage = cage_of(&moved_skin, &moved_rig);
        prop_assert_eq!(&cage.triangles, &reference.triangles);
        let tolerance = 1e-6 * skin.diagonal() * scale;
        for (p, q) in cage.positions.iter().zip(&reference.positions) {
            prop_assert!((*p - moved(*q)).length() <= tolerance, "{} vs {}", p, moved(*q));
        }
    }

    /// Listing the joints in another order (parents still before children) gives the same
    /// cage.
    #[test]
    fn joint_list_order_does_not_change_the_cage(seed in any::<u64>()) {
        let (skin, rig) = template();
        let order = parents_first_permutation(rig, seed);
        let mut new_index = vec![0; rig.len()];
        order.iter().enumerate().for_each(|(new, &old)| new_index[old] = new);
        let positions: Vec<DVec3> = order.iter().map(|&j| rig.position(j)).collect();
        let parents: Vec<i64> = order
            .iter()
            .map(|&j| rig.parent(j).map_or(-1, |p| new_index[p] as i64))
            .collect();
        let names: Vec<String> = order.iter().map(|&j| rig.name(j).to_string()).collect();
        let permuted = Skeleton::new(&positions, &parents, names).unwrap();
        let cage = cage_of(skin, &permuted);
        let reference = reference_cage();
        prop_assert_eq!(&cage.triangles, &reference.triangles);
        prop_assert_eq!(&cage.positions, &reference.positions);
    }
}

/// A random order of the joints in which every parent comes before its children.
fn parents_first_permutation(rig: &Skeleton, mut seed: u64) -> Vec<usize> {
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) as usize
    };
    let mut placed = vec![false; rig.len()];
    let mut order = Vec::with_capacity(rig.len());
    while order.len() < rig.len() {
        let ready: Vec<usize> = (0..rig.len())
            .filter(|&j| !placed[j] && rig.parent(j).is_none_or(|p| placed[p]))
            .collect();
        let pick = ready[next() % ready.len()];
        placed[pick] = true;
        order.push(pick);
    }
    order
}

/// Where on a triangle a test point sits before it is moved off the surface.
#[derive(Debug, Clone, Copy)]
enum Feature {
    Face,
    Edge,
    Vertex,
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Random star-shaped cages (an icosahedron with random vertex radii, so with reflex
    /// edges): points inside, and points on a face, an edge or a vertex moved 1e-6..1e-14
    /// diagonals off along the face normal to either side, reproduce to 1e-9 of the diagonal
    /// with finite weights summing to 1.
    #[test]
    fn weights_reproduce_points_inside_and_near_random_star_cages(
        radii in proptest::collection::vec(0.4..1.6f64, 12),
        triangle in 0..20usize,
        (s, t) in (0.0..1.0f64, 0.0..1.0f64),
        feature in prop_oneof![Just(Feature::Face), Just(Feature::Edge), Just(Feature::Vertex)],
        exponent in 6..=14i32,
        side in prop_oneof![Just(1.0), Just(-1.0)],
        depth in 0.0..1.0f64,
    ) {
        let (mut positions, triangles) = icosahedron::icosahedron();
        positions.iter_mut().zip(&radii).for_each(|(p, r)| *p *= *r);
        let cage = MvcCage::new(&positions, &triangles).unwrap();
        let mut scratch = MvcScratch::new(&cage);
        let mut weights = vec![0.0; positions.len()];
        let lo = positions.iter().fold(DVec3::INFINITY, |a, p| a.min(*p));
        let hi = positions.iter().fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
        let diagonal = (hi - lo).length();
        let [a, b, c] = triangles[triangle].map(|i| positions[i as usize]);
        let (s, t) = if s + t > 1.0 { (1.0 - s, 1.0 - t) } else { (s, t) };
        let on_surface = match feature {
            Feature::Face => a + (b - a) * s + (c - a) * t,
            Feature::Edge => a.lerp(b, s),
            Feature::Vertex => a,
        };
        let normal = (b - a).cross(c - a).normalize();
        let points = [
            on_surface * depth,
            on_surface,
            on_surface + normal * (side * 10f64.powi(-exponent) * diagonal),
        ];
        for x in points {
            cage.weights(x, &mut scratch, &mut weights).unwrap();
            prop_assert!(weights.iter().all(|w| w.is_finite()));
            let sum: f64 = weights.iter().sum();
            prop_assert!((sum - 1.0).abs() <= 1e-12, "sum {} at {}", sum, x);
            let image: DVec3 = weights.iter().zip(&positions).map(|(w, p)| *p * *w).sum();
            let error = (image - x).length() / diagonal;
            prop_assert!(error <= 1e-9, "reproduction {:e} diagonals at {} ({:?})", error, x, feature);
        }
    }
}
