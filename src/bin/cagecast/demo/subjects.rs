//! The bundled characters and the template's muscle pack, loaded once for the whole demo.

use super::bundled::{self, END_JOINTS};
use crate::inputs;
use cagecast::io::obj::{parse_obj, PolygonMesh};
use cagecast::io::skeleton_json::parse_skeleton_json;
use cagecast::mesh::Mesh;
use cagecast::retarget::Character;
use cagecast::skeleton::{CageSkeleton, Skeleton};
use glam::DVec3;
use std::path::Path;

/// Parses a bundled OBJ file.
fn bundled_obj(file: &str) -> Result<PolygonMesh, String> {
    parse_obj(bundled::file(file)?).map_err(|e| format!("{file}: {e}"))
}

/// A bundled character: its skin as read (polygons, for writing outputs with its faces), as a
/// validated mesh, its rig and the end joints the cage is capped at.
pub struct Subject {
    pub name: String,
    pub polygons: PolygonMesh,
    pub skin: Mesh,
    pub rig: Skeleton,
    pub ends: Vec<usize>,
}

impl Subject {
    /// Reads the bundled `<name>.obj` and `<name>.skeleton.json` (see [`bundled`]).
    pub fn load(name: &str) -> Result<Subject, String> {
        let skin_file = format!("{name}.obj");
        let polygons = bundled_obj(&skin_file)?;
        let skin = inputs::skin_from_polygons(&polygons, Path::new(&skin_file))?;
        let rig_file = format!("{name}.skeleton.json");
        let rig = parse_skeleton_json(bundled::file(&rig_file)?)
            .and_then(|f| {
                Skeleton::new(&f.positions, &f.parents, f.names).map_err(|e| e.to_string())
            })
            .map_err(|e| format!("{rig_file}: {e}"))?;
        let ends = rig
            .find_all(&END_JOINTS)
            .map_err(|e| format!("{name}.skeleton.json: {e}"))?;
        Ok(Subject {
            name: name.to_string(),
            polygons,
            skin,
            rig,
            ends,
        })
    }

    pub fn character(&self) -> Character<'_> {
        Character {
            skin: &self.skin,
            rig: &self.rig,
            end_joints: &self.ends,
            region_end_joints: &self.ends,
        }
    }

    /// The cage skeleton's bones (pairs of joint positions) and joints, to draw.
    pub fn cage_skeleton_lines(&self) -> Result<(Vec<[DVec3; 2]>, Vec<DVec3>), String> {
        let skeleton =
            CageSkeleton::new(&self.rig, &self.ends).map_err(|e| format!("{}: {e}", self.name))?;
        let bones = skeleton
            .bones()
            .iter()
            .map(|&[a, b]| [skeleton.position(a), skeleton.position(b)])
            .collect();
        let joints = (0..skeleton.len())
            .map(|node| skeleton.position(node))
            .collect();
        Ok((bones, joints))
    }
}

/// The template's muscle pack: its polygons and, per muscle object, its name and triangles
/// (each polygon split as a fan from its first corner).
pub struct Muscles {
    pub mesh: PolygonMesh,
    pub objects: Vec<(String, Vec<[u32; 3]>)>,
}

impl Muscles {
    pub const FILE: &'static str = "template_muscles.obj";

    pub fn load() -> Result<Muscles, String> {
        let mesh = bundled_obj(Self::FILE)?;
        let objects = mesh
            .objects
            .iter()
            .map(|object| {
                (
                    object.name.clone(),
                    mesh.fan_triangles(object.first_face..object.first_face + object.face_count),
                )
            })
            .collect();
        Ok(Muscles { mesh, objects })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn muscles_split_into_named_objects_covering_every_face() {
        let muscles = Muscles::load().unwrap();
        assert!(muscles.objects.len() >= 30);
        assert!(muscles.objects.iter().any(|(name, _)| name == "deltoid_l"));
        let quads_and_more: usize = muscles
            .mesh
            .face_counts
            .iter()
            .map(|&c| c as usize - 2)
            .sum();
        assert_eq!(
            muscles.objects.iter().map(|(_, t)| t.len()).sum::<usize>(),
            quads_and_more
        );
    }

    #[test]
    fn the_cage_skeleton_has_bones_between_its_joints() {
        let template = Subject::load("template").unwrap();
        let (bones, joints) = template.cage_skeleton_lines().unwrap();
        assert_eq!(bones.len(), joints.len() - 1, "a tree");
        assert!(bones.iter().flatten().all(|p| joints.contains(p)));
    }
}
