//! Writing results back as `.glb`: the file as it was read (every node, material, attribute
//! and extension of its JSON kept as written) with new data appended to one binary buffer.
//!
//! - [`GltfCharacter::with_positions_glb`]: the chosen mesh with new positions; primitives
//!   that had normals get normals recomputed from the new positions; every other attribute
//!   (UVs, joints, weights, colours, tangents) is kept as it was.
//! - [`GltfCharacter::with_extra_meshes_glb`]: the character unchanged plus extra meshes,
//!   each on a node of its own placed as the character's skinned mesh node is (same parent,
//!   same local transform, so loaders that skin and loaders that do not both show the parts
//!   where they show the body), skinned with the character's skin, every vertex rigidly
//!   (weight 1) to the nearest of the given joints.
//!
//! Positions come in world space, as read, and are stored in the skin's bind space.
//! Images referenced by a relative URI keep that URI.

use super::{GltfCharacter, GltfError, Source};
use crate::io::normals::vertex_normals;
use glam::{DMat4, DVec3};
use serde_json::{json, Value};

/// A triangle mesh to add to a character, in world space.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraMesh {
    pub name: String,
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    /// Write a NORMAL attribute computed from the positions.
    pub normals: bool,
}

const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

impl GltfCharacter {
    /// The file with the chosen mesh's vertices at `world` (one per vertex of
    /// [`GltfCharacter::skin`]).
    pub fn with_positions_glb(&self, world: &[DVec3]) -> Result<Vec<u8>, GltfError> {
        if world.len() != self.skin.positions.len() {
            return Err(GltfError::Malformed {
                message: format!(
                    "{} positions for a mesh of {} vertices",
                    world.len(),
                    self.skin.positions.len()
                ),
            });
        }
        let mut glb = Builder::new(&self.source);
        let bind = to_bind_space(self.source.bind_to_world, world);
        let triangles: Vec<[u32; 3]> = self
            .skin
            .face_indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        let normals = vertex_normals(&bind, &triangles);
        let mut written: Vec<(usize, usize)> = Vec::new();
        for slot in &self.source.slots {
            let range = slot.first_vertex..slot.first_vertex + slot.vertex_count;
            let position = match written.iter().find(|w| w.0 == slot.position_accessor) {
                Some(&(_, accessor)) => accessor,
                None => {
                    let accessor = glb.vec3_accessor(&bind[range.clone()], true);
                    written.push((slot.position_accessor, accessor));
                    accessor
                }
            };
            let attributes = &mut glb.json["meshes"][self.source.mesh]["primitives"]
                [slot.primitive]["attributes"];
            attributes["POSITION"] = json!(position);
            if slot.has_normals {
                let normal = glb.vec3_accessor(&normals[range], false);
                glb.json["meshes"][self.source.mesh]["primitives"][slot.primitive]["attributes"]
                    ["NORMAL"] = json!(normal);
            }
        }
        glb.finish()
    }

    /// The character with `parts` added, each vertex skinned to the nearest of `joints`
    /// (indices into [`GltfCharacter::skeleton`], i.e. into the skin's joint list).
    pub fn with_extra_meshes_glb(
        &self,
        parts: &[ExtraMesh],
        joints: &[usize],
    ) -> Result<Vec<u8>, GltfError> {
        let joint_positions = &self.skeleton.positions;
        if joints.is_empty() || joints.iter().any(|&j| j >= joint_positions.len()) {
            return Err(GltfError::Malformed {
                message: format!(
                    "joints to skin to must be among the skin's {} joints",
                    joint_positions.len()
                ),
            });
        }
        let mut glb = Builder::new(&self.source);
        for part in parts {
            let nearest: Vec<u16> = part
                .positions
                .iter()
                .map(|&p| nearest_joint(p, joints, joint_positions) as u16)
                .collect();
            glb.add_rigid_mesh(part, &nearest, &self.source);
        }
        glb.finish()
    }
}

fn nearest_joint(p: DVec3, joints: &[usize], positions: &[DVec3]) -> usize {
    joints
        .iter()
        .copied()
        .min_by(|&a, &b| {
            p.distance_squared(positions[a])
                .total_cmp(&p.distance_squared(positions[b]))
        })
        .unwrap_or(0)
}

fn to_bind_space(bind_to_world: DMat4, world: &[DVec3]) -> Vec<DVec3> {
    let inverse = bind_to_world.inverse();
    world.iter().map(|&p| inverse.transform_point3(p)).collect()
}

/// The JSON of the file and one binary buffer that new data is appended to.
struct Builder {
    json: Value,
    bin: Vec<u8>,
}

impl Builder {
    /// Every buffer of the file moved into one, the buffer views pointed at their new offsets.
    fn new(source: &Source) -> Builder {
        let mut json = source.json.clone();
        let mut bin = Vec::new();
        let mut offsets = Vec::with_capacity(source.buffers.len());
        for (index, data) in source.buffers.iter().enumerate() {
            pad(&mut bin, 8, 0);
            offsets.push(bin.len());
            let declared = json["buffers"][index]["byteLength"]
                .as_u64()
                .map_or(data.len(), |l| l as usize);
            bin.extend_from_slice(&data[..declared.min(data.len())]);
        }
        if let Some(views) = json["bufferViews"].as_array_mut() {
            for view in views {
                let buffer = view["buffer"].as_u64().unwrap_or(0) as usize;
                let offset = view["byteOffset"].as_u64().unwrap_or(0) as usize;
                view["buffer"] = json!(0);
                view["byteOffset"] = json!(offset + offsets.get(buffer).copied().unwrap_or(0));
            }
        }
        json["buffers"] = json!([{ "byteLength": 0 }]);
        Builder { json, bin }
    }

    fn push(&mut self, key: &str, value: Value) -> usize {
        if !self.json[key].is_array() {
            self.json[key] = json!([]);
        }
        let list = self.json[key].as_array_mut().expect("made an array above");
        list.push(value);
        list.len() - 1
    }

    /// A buffer view holding `bytes`, 4-byte aligned.
    fn view(&mut self, bytes: &[u8], target: u32) -> usize {
        pad(&mut self.bin, 4, 0);
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.push(
            "bufferViews",
            json!({ "buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "target": target }),
        )
    }

    fn vec3_accessor(&mut self, values: &[DVec3], bounds: bool) -> usize {
        let floats: Vec<[f32; 3]> = values.iter().map(|v| v.as_vec3().to_array()).collect();
        let bytes: Vec<u8> = floats
            .iter()
            .flatten()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let view = self.view(&bytes, ARRAY_BUFFER);
        let mut accessor = json!({ "bufferView": view, "componentType": FLOAT, "count": values.len(), "type": "VEC3" });
        if bounds {
            let (low, high) = floats.iter().fold(
                ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
                |(low, high), p| {
                    (
                        std::array::from_fn(|i| low[i].min(p[i])),
                        std::array::from_fn(|i| high[i].max(p[i])),
                    )
                },
            );
            accessor["min"] = json!(low);
            accessor["max"] = json!(high);
        }
        self.push("accessors", accessor)
    }

    fn vec4_accessor(&mut self, bytes: &[u8], component: u32, count: usize) -> usize {
        let view = self.view(bytes, ARRAY_BUFFER);
        self.push(
            "accessors",
            json!({ "bufferView": view, "componentType": component, "count": count, "type": "VEC4" }),
        )
    }

    /// A mesh of `part` skinned rigidly to `joints` (one per vertex), on a node placed as
    /// the character's skinned mesh node is.
    fn add_rigid_mesh(&mut self, part: &ExtraMesh, joints: &[u16], source: &Source) {
        let attributes = self.rigid_attributes(part, joints, source.bind_to_world);
        let index_bytes: Vec<u8> = part
            .triangles
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let index_view = self.view(&index_bytes, ELEMENT_ARRAY_BUFFER);
        let indices = self.push(
            "accessors",
            json!({ "bufferView": index_view, "componentType": UNSIGNED_INT, "count": part.triangles.len() * 3, "type": "SCALAR" }),
        );
        let mesh = self.push(
            "meshes",
            json!({ "name": part.name, "primitives": [{ "attributes": attributes, "indices": indices, "mode": 4 }] }),
        );
        let mut node = json!({ "name": part.name, "mesh": mesh, "skin": source.skin });
        for key in ["matrix", "translation", "rotation", "scale"] {
            if let Some(value) = source.json["nodes"][source.node].get(key) {
                node[key] = value.clone();
            }
        }
        let node = self.push("nodes", node);
        match source.node_parent {
            Some(parent) => self.add_child(parent, node),
            None => self.add_to_scene(node),
        }
    }

    fn rigid_attributes(
        &mut self,
        part: &ExtraMesh,
        joints: &[u16],
        bind_to_world: DMat4,
    ) -> Value {
        let bind = to_bind_space(bind_to_world, &part.positions);
        let mut attributes = json!({ "POSITION": self.vec3_accessor(&bind, true) });
        if part.normals {
            attributes["NORMAL"] =
                json!(self.vec3_accessor(&vertex_normals(&bind, &part.triangles), false));
        }
        let joint_bytes: Vec<u8> = joints
            .iter()
            .flat_map(|&j| [j, 0, 0, 0])
            .flat_map(u16::to_le_bytes)
            .collect();
        attributes["JOINTS_0"] =
            json!(self.vec4_accessor(&joint_bytes, UNSIGNED_SHORT, joints.len()));
        let weight_bytes: Vec<u8> = joints
            .iter()
            .flat_map(|_| [1f32, 0.0, 0.0, 0.0])
            .flat_map(f32::to_le_bytes)
            .collect();
        attributes["WEIGHTS_0"] = json!(self.vec4_accessor(&weight_bytes, FLOAT, joints.len()));
        attributes
    }

    fn add_child(&mut self, parent: usize, child: usize) {
        let children = &mut self.json["nodes"][parent]["children"];
        if !children.is_array() {
            *children = json!([]);
        }
        children
            .as_array_mut()
            .expect("made an array above")
            .push(json!(child));
    }

    fn add_to_scene(&mut self, node: usize) {
        let scene = self.json["scene"].as_u64().unwrap_or(0) as usize;
        if self.json["scenes"]
            .as_array()
            .is_none_or(|s| s.len() <= scene)
        {
            self.push("scenes", json!({ "nodes": [] }));
        }
        let nodes = &mut self.json["scenes"][scene]["nodes"];
        if !nodes.is_array() {
            *nodes = json!([]);
        }
        nodes
            .as_array_mut()
            .expect("made an array above")
            .push(json!(node));
    }

    /// The GLB bytes: header, JSON chunk padded with spaces, BIN chunk padded with zeros.
    fn finish(mut self) -> Result<Vec<u8>, GltfError> {
        pad(&mut self.bin, 4, 0);
        self.json["buffers"][0]["byteLength"] = json!(self.bin.len());
        let mut text = serde_json::to_vec(&self.json).map_err(|e| GltfError::Malformed {
            message: e.to_string(),
        })?;
        pad(&mut text, 4, b' ');
        let total = 12 + 8 + text.len() + 8 + self.bin.len();
        let total = u32::try_from(total).map_err(|_| GltfError::Malformed {
            message: format!("{total} bytes do not fit a GLB file"),
        })?;
        let mut out = Vec::with_capacity(total as usize);
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&total.to_le_bytes());
        out.extend_from_slice(&(text.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&text);
        out.extend_from_slice(&(self.bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&self.bin);
        Ok(out)
    }
}

fn pad(bytes: &mut Vec<u8>, alignment: usize, fill: u8) {
    while bytes.len() % alignment != 0 {
        bytes.push(fill);
    }
}
