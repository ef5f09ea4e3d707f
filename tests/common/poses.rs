//! Posed characters built from a bundled one by a simple skinning (each skin vertex follows
//! the bone nearest to it, blended in near the joint that turns).

#![allow(dead_code)]

use super::sample_data::character;
use cagecast::mesh::Mesh;
use cagecast::skeleton::Skeleton;
use glam::{DMat3, DVec3};

/// Distance from `p` to the bone from joint `a` to joint `b`.
fn bone_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    p.distance(a.lerp(b, t))
}

/// Joints on the subtree of `root` (itself included).
fn subtree(rig: &Skeleton, root: usize) -> Vec<bool> {
    let mut inside = vec![false; rig.len()];
    inside[root] = true;
    for (j, inside_j) in inside.iter_mut().enumerate() {
        let mut up = Some(j);
        while let Some(a) = up {
            if a == root {
                *inside_j = true;
                break;
            }
            up = rig.parent(a);
        }
    }
    inside
}

/// Turns the part of the body below `joint` by `angle` radians about `axis` through the joint:
/// skin vertices whose nearest bone hangs below the joint, blended in over `blend` along the
/// bone so the skin stays in one piece, and the joints below it.
pub fn turn(skin: &Mesh, rig: &Skeleton, joint: &str, axis: DVec3, angle: f64) -> (Mesh, Skeleton) {
    let pivot_joint = rig.find(joint).unwrap();
    let pivot = rig.position(pivot_joint);
    let moving = subtree(rig, pivot_joint);
    let bones: Vec<(usize, usize)> = (0..rig.len())
        .filter_map(|j| rig.parent(j).map(|p| (p, j)))
        .filter(|&(p, j)| rig.position(p) != rig.position(j))
        .collect();
    let child = bones.iter().find(|b| b.0 == pivot_joint).unwrap().1;
    let along = (rig.position(child) - pivot).normalize();
    let blend = 0.3 * rig.position(child).distance(pivot);
    let rotate =
        |p: DVec3, weight: f64| pivot + DMat3::from_axis_angle(axis, angle * weight) * (p - pivot);
    let positions: Vec<DVec3> = skin
        .positions()
        .iter()
        .map(|&p| {
            let nearest = bones
                .iter()
                .min_by(|x, y| {
                    bone_distance(p, rig.position(x.0), rig.position(x.1))
                        .total_cmp(&bone_distance(p, rig.position(y.0), rig.position(y.1)))
                })
                .unwrap();
            if !moving[nearest.1] {
                return p;
            }
            let weight = (((p - pivot).dot(along) + blend) / (2.0 * blend)).clamp(0.0, 1.0);
            rotate(p, weight)
        })
        .collect();
    let joints: Vec<DVec3> = (0..rig.len())
        .map(|j| {
            let p = rig.position(j);
            if moving[j] && j != pivot_joint {
                rotate(p, 1.0)
            } else {
                p
            }
        })
        .collect();
    let parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let names = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    (
        Mesh::from_triangles(&positions, skin.triangles()).unwrap(),
        Skeleton::new(&joints, &parents, names).unwrap(),
    )
}

/// The template with the left arm lowered 40 degrees and the right elbow bent 90 degrees.
pub fn posed_template() -> (Mesh, Skeleton) {
    let (skin, rig) = character("template").unwrap();
    let (skin, rig) = turn(&skin, &rig, "upperarm_l", DVec3::Z, -40f64.to_radians());
    turn(&skin, &rig, "lowerarm_r", DVec3::Z, 90f64.to_radians())
}

/// The template with the left arm lowered and the forearm turned back so that the left hand
/// is pushed into the left thigh: the skin passes through itself there, and the body's
/// volume (arm, hand, thigh, torso) has a handle.
pub fn hand_in_thigh_template() -> (Mesh, Skeleton) {
    let (skin, rig) = character("template").unwrap();
    let (skin, rig) = turn(&skin, &rig, "upperarm_l", DVec3::Z, -42f64.to_radians());
    turn(&skin, &rig, "lowerarm_l", DVec3::X, 46f64.to_radians())
}

/// Writes a character as `NAME.obj` and `NAME.skeleton.json` into `folder` (for the command
/// line); returns the two paths.
pub fn write_character(
    folder: &std::path::Path,
    name: &str,
    skin: &Mesh,
    rig: &Skeleton,
) -> (std::path::PathBuf, std::path::PathBuf) {
    use cagecast::io::obj::{format_obj, triangles_to_polygons};
    let (obj, json) = (
        folder.join(format!("{name}.obj")),
        folder.join(format!("{name}.skeleton.json")),
    );
    let polygons = triangles_to_polygons(skin.positions(), skin.triangles());
    std::fs::write(&obj, format_obj(&polygons, "")).unwrap();
    let joints: Vec<serde_json::Value> = (0..rig.len())
        .map(|j| {
            serde_json::json!({
                "name": rig.name(j),
                "parent": rig.parent(j).map_or(-1, |p| p as i64),
                "position": rig.position(j).to_array(),
            })
        })
        .collect();
    let file = serde_json::json!({ "format": "skeleton/v1", "joints": joints });
    std::fs::write(&json, file.to_string()).unwrap();
    (obj, json)
}
