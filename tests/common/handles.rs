//! Skins of genus 1 built from a bundled one: two faces of the skin replaced by a tube
//! between them, as when a modeller welds a hand to a hip or joins two legs.

#![allow(dead_code)]

use super::sample_data::character;
use cagecast::mesh::Mesh;
use cagecast::skeleton::Skeleton;
use glam::DVec3;

/// `triangles` with faces `a` and `b` replaced by a triangular tube from `a`'s hole to
/// `b`'s: one handle more. Each corner of `a` is joined to the corner of `b` that makes the
/// tube's edges shortest, so the tube does not twist.
pub fn tube_between(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    a: usize,
    b: usize,
) -> Vec<[u32; 3]> {
    let near = triangles[a];
    // `b` run the other way round, so the tube's faces turn outwards like the skin's.
    let far = [triangles[b][0], triangles[b][2], triangles[b][1]];
    let length = |shift: usize| -> f64 {
        (0..3)
            .map(|k| positions[near[k] as usize].distance(positions[far[(k + shift) % 3] as usize]))
            .sum()
    };
    let shift = (0..3)
        .min_by(|&x, &y| length(x).total_cmp(&length(y)))
        .unwrap();
    let far = [0, 1, 2].map(|k| far[(k + shift) % 3]);
    let mut joined: Vec<[u32; 3]> = (0..triangles.len())
        .filter(|&f| f != a && f != b)
        .map(|f| triangles[f])
        .collect();
    for k in 0..3 {
        let (p, q) = (near[k], near[(k + 1) % 3]);
        let (r, s) = (far[k], far[(k + 1) % 3]);
        joined.push([p, q, s]);
        joined.push([p, s, r]);
    }
    joined
}

/// The face of `skin` nearest to joint `from`'s bone whose centre is nearest to a face of
/// joint `to`'s bone, and that face: the two ends of the shortest straight tube between the
/// two bones' skin. A face belongs to the bone (parent to child) nearest its centre.
fn nearest_faces(skin: &Mesh, rig: &Skeleton, from: &str, to: &str) -> (usize, usize) {
    let (p, t) = (skin.positions(), skin.triangles());
    let centre = |f: usize| t[f].iter().map(|&v| p[v as usize]).sum::<DVec3>() / 3.0;
    let bones: Vec<(usize, usize)> = (0..rig.len())
        .filter_map(|j| rig.parent(j).map(|parent| (parent, j)))
        .filter(|&(a, b)| rig.position(a) != rig.position(b))
        .collect();
    let distance = |q: DVec3, (a, b): (usize, usize)| {
        let (a, b) = (rig.position(a), rig.position(b));
        let s = ((q - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        q.distance(a.lerp(b, s))
    };
    let bone_of = |f: usize| {
        let c = centre(f);
        bones
            .iter()
            .copied()
            .min_by(|&x, &y| distance(c, x).total_cmp(&distance(c, y)))
            .unwrap()
            .0
    };
    let owners: Vec<usize> = (0..t.len()).map(bone_of).collect();
    let faces_of = |name: &str| -> Vec<usize> {
        let joint = rig.find(name).unwrap();
        (0..t.len()).filter(|&f| owners[f] == joint).collect()
    };
    let (starts, ends) = (faces_of(from), faces_of(to));
    starts
        .iter()
        .flat_map(|&a| ends.iter().map(move |&b| (a, b)))
        .min_by(|x, y| {
            centre(x.0)
                .distance_squared(centre(x.1))
                .total_cmp(&centre(y.0).distance_squared(centre(y.1)))
        })
        .unwrap()
}

/// Bundled character `name` with its thighs joined by a thin tube where they are closest
/// (on the template 1.3% of the diagonal apart, near the crotch): a closed skin of genus 1,
/// so it has no sphere map.
pub fn thighs_joined(name: &str) -> (Mesh, Skeleton) {
    let (skin, rig) = character(name).unwrap();
    let (a, b) = nearest_faces(&skin, &rig, "thigh_l", "thigh_r");
    let triangles = tube_between(skin.positions(), skin.triangles(), a, b);
    (
        Mesh::from_triangles(skin.positions(), &triangles).unwrap(),
        rig,
    )
}
