//! Skinned glTF characters built inside the tests from data/makehuman (OBJ + skeleton JSON),
//! with the placements and breakages real exporters produce. Not part of the library.
#![allow(dead_code)]

use cagecast::io::obj::read_obj;
use cagecast::io::skeleton_json::read_skeleton_json;
use cagecast::mesh::Mesh;
use glam::{DMat4, DVec3};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

pub fn data(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// A character in world space: f32-exact positions, triangles, joints.
#[derive(Clone)]
pub struct Character {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub names: Vec<String>,
    pub parents: Vec<i64>,
    pub joints: Vec<DVec3>,
}

fn f32_exact(p: DVec3) -> DVec3 {
    p.as_vec3().as_dvec3()
}

/// A bundled MakeHuman character, triangulated as cagecast triangulates its OBJ, every
/// coordinate rounded to f32 (what glTF stores).
pub fn makehuman(name: &str) -> Character {
    let polygons = read_obj(&data(&format!("data/makehuman/{name}.obj"))).unwrap();
    let positions: Vec<DVec3> = polygons.positions.iter().map(|&p| f32_exact(p)).collect();
    let mesh =
        Mesh::from_polygons(&positions, &polygons.face_counts, &polygons.face_indices).unwrap();
    let rig = read_skeleton_json(&data(&format!("data/makehuman/{name}.skeleton.json"))).unwrap();
    Character {
        positions,
        triangles: mesh.triangles().to_vec(),
        names: rig.names,
        parents: rig.parents,
        joints: rig.positions.iter().map(|&p| f32_exact(p)).collect(),
    }
}

/// How the file lays the character out.
#[derive(Clone)]
pub struct Layout {
    /// An `Armature` root node with this matrix; joints, and the mesh node when
    /// `mesh_under_armature`, below it; the data stored in its space.
    pub armature: Option<DMat4>,
    pub mesh_under_armature: bool,
    /// Triangle ranges of the primitives (all sharing one POSITION accessor when
    /// `shared_positions`, else each with its own vertices).
    pub primitives: Vec<std::ops::Range<usize>>,
    pub shared_positions: bool,
}

impl Layout {
    pub fn plain(character: &Character) -> Layout {
        Layout {
            armature: None,
            mesh_under_armature: false,
            primitives: std::iter::once(0..character.triangles.len()).collect(),
            shared_positions: true,
        }
    }
}

/// A glTF document being built: its JSON and one binary buffer.
pub struct Doc {
    pub json: Value,
    pub bin: Vec<u8>,
}

impl Doc {
    /// The character as one skinned mesh named `body`, every vertex weighted 1 to its
    /// nearest joint.
    pub fn skinned(c: &Character, layout: &Layout) -> Doc {
        let mut doc = Doc {
            json: json!({ "asset": { "version": "2.0" }, "scene": 0, "scenes": [{ "nodes": [] }],
                          "nodes": [], "meshes": [], "accessors": [], "bufferViews": [], "buffers": [] }),
            bin: Vec::new(),
        };
        let to_armature = layout.armature.map_or(DMat4::IDENTITY, |a| a.inverse());
        let stored: Vec<DVec3> = c
            .positions
            .iter()
            .map(|&p| to_armature.transform_point3(p))
            .collect();
        let joints: Vec<DVec3> = c
            .joints
            .iter()
            .map(|&p| to_armature.transform_point3(p))
            .collect();
        let joint_nodes = doc.joint_nodes(c, &joints);
        let nearest: Vec<u16> = c
            .positions
            .iter()
            .map(|&p| nearest(p, &c.joints) as u16)
            .collect();
        let ibm: Vec<f32> = joints
            .iter()
            .flat_map(|&j| DMat4::from_translation(-j).as_mat4().to_cols_array())
            .collect();
        let ibm_accessor = doc.accessor(&f32_bytes(&ibm), 5126, joints.len(), "MAT4");
        doc.json["skins"] = json!([{ "joints": joint_nodes, "inverseBindMatrices": ibm_accessor }]);
        let primitives = doc.primitives(c, layout, &stored, &nearest);
        doc.json["meshes"] = json!([{ "name": "body", "primitives": primitives }]);
        let body = doc.node(json!({ "name": "body", "mesh": 0, "skin": 0 }));
        let roots = doc.place(layout, joint_nodes[root(c)], body);
        doc.json["scenes"][0]["nodes"] = json!(roots);
        doc
    }

    fn joint_nodes(&mut self, c: &Character, joints: &[DVec3]) -> Vec<usize> {
        let nodes: Vec<usize> = (0..c.names.len())
            .map(|j| {
                let parent = (c.parents[j] >= 0).then(|| joints[c.parents[j] as usize]);
                let local = joints[j] - parent.unwrap_or(DVec3::ZERO);
                self.node(json!({ "name": c.names[j], "translation": local.to_array() }))
            })
            .collect();
        for j in 0..c.names.len() {
            if c.parents[j] >= 0 {
                let parent = nodes[c.parents[j] as usize];
                self.add_child(parent, nodes[j]);
            }
        }
        nodes
    }

    fn primitives(
        &mut self,
        c: &Character,
        layout: &Layout,
        stored: &[DVec3],
        nearest: &[u16],
    ) -> Vec<Value> {
        let shared = layout
            .shared_positions
            .then(|| self.vertex_attributes(stored, nearest));
        layout
            .primitives
            .iter()
            .map(|range| {
                let triangles = &c.triangles[range.clone()];
                let (attributes, indices) = match &shared {
                    Some(attributes) => (
                        attributes.clone(),
                        triangles.iter().flatten().copied().collect::<Vec<u32>>(),
                    ),
                    None => {
                        let mut used: Vec<u32> = triangles.iter().flatten().copied().collect();
                        used.sort_unstable();
                        used.dedup();
                        let local = |i: u32| used.binary_search(&i).unwrap() as u32;
                        let positions: Vec<DVec3> =
                            used.iter().map(|&i| stored[i as usize]).collect();
                        let joints: Vec<u16> = used.iter().map(|&i| nearest[i as usize]).collect();
                        (
                            self.vertex_attributes(&positions, &joints),
                            triangles.iter().flatten().map(|&i| local(i)).collect(),
                        )
                    }
                };
                let index_bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
                let index_accessor = self.accessor(&index_bytes, 5125, indices.len(), "SCALAR");
                json!({ "attributes": attributes, "indices": index_accessor, "mode": 4 })
            })
            .collect()
    }

    fn vertex_attributes(&mut self, positions: &[DVec3], joints: &[u16]) -> Value {
        let floats: Vec<f32> = positions
            .iter()
            .flat_map(|p| p.as_vec3().to_array())
            .collect();
        let position = self.accessor(&f32_bytes(&floats), 5126, positions.len(), "VEC3");
        let (low, high) = cagecast::mesh::bounds(positions.iter().copied());
        self.json["accessors"][position]["min"] = json!(low.as_vec3().to_array());
        self.json["accessors"][position]["max"] = json!(high.as_vec3().to_array());
        let joint_bytes: Vec<u8> = joints
            .iter()
            .flat_map(|&j| [j, 0, 0, 0])
            .flat_map(u16::to_le_bytes)
            .collect();
        let weights: Vec<f32> = joints.iter().flat_map(|_| [1.0, 0.0, 0.0, 0.0]).collect();
        json!({
            "POSITION": position,
            "JOINTS_0": self.accessor(&joint_bytes, 5123, joints.len(), "VEC4"),
            "WEIGHTS_0": self.accessor(&f32_bytes(&weights), 5126, joints.len(), "VEC4"),
        })
    }

    /// The scene roots: the Armature (holding the root joint and maybe the mesh node), or
    /// the root joint and the mesh node.
    fn place(&mut self, layout: &Layout, root_joint: usize, body: usize) -> Vec<usize> {
        let Some(armature) = layout.armature else {
            return vec![root_joint, body];
        };
        let node =
            self.node(json!({ "name": "Armature", "matrix": armature.as_mat4().to_cols_array() }));
        self.add_child(node, root_joint);
        if layout.mesh_under_armature {
            self.add_child(node, body);
            vec![node]
        } else {
            vec![node, body]
        }
    }

    pub fn node(&mut self, node: Value) -> usize {
        let nodes = self.json["nodes"].as_array_mut().unwrap();
        nodes.push(node);
        nodes.len() - 1
    }

    pub fn add_child(&mut self, parent: usize, child: usize) {
        let children = &mut self.json["nodes"][parent]["children"];
        if !children.is_array() {
            *children = json!([]);
        }
        children.as_array_mut().unwrap().push(json!(child));
    }

    /// A buffer view and an accessor over `bytes`; returns the accessor index.
    pub fn accessor(&mut self, bytes: &[u8], component: u32, count: usize, kind: &str) -> usize {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let views = self.json["bufferViews"].as_array_mut().unwrap();
        views.push(json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() }));
        let view = views.len() - 1;
        self.bin.extend_from_slice(bytes);
        let accessors = self.json["accessors"].as_array_mut().unwrap();
        accessors.push(
            json!({ "bufferView": view, "componentType": component, "count": count, "type": kind }),
        );
        accessors.len() - 1
    }

    /// Overwrites the f32 at `element` * `width` + `component` of an accessor's data.
    pub fn set_f32(
        &mut self,
        accessor: usize,
        width: usize,
        element: usize,
        component: usize,
        value: f32,
    ) {
        let view = self.json["accessors"][accessor]["bufferView"]
            .as_u64()
            .unwrap() as usize;
        let offset = self.json["bufferViews"][view]["byteOffset"]
            .as_u64()
            .unwrap() as usize;
        let at = offset + 4 * (element * width + component);
        self.bin[at..at + 4].copy_from_slice(&value.to_le_bytes());
    }

    /// Overwrites the u32 index at `element` of an index accessor.
    pub fn set_u32(&mut self, accessor: usize, element: usize, value: u32) {
        let view = self.json["accessors"][accessor]["bufferView"]
            .as_u64()
            .unwrap() as usize;
        let offset = self.json["bufferViews"][view]["byteOffset"]
            .as_u64()
            .unwrap() as usize;
        let at = offset + 4 * element;
        self.bin[at..at + 4].copy_from_slice(&value.to_le_bytes());
    }

    /// The document as GLB bytes.
    pub fn glb(&self) -> Vec<u8> {
        let mut json = self.json.clone();
        json["buffers"] = json!([{ "byteLength": self.bin.len() }]);
        let mut text = serde_json::to_vec(&json).unwrap();
        while text.len() % 4 != 0 {
            text.push(b' ');
        }
        let mut bin = self.bin.clone();
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        let mut out = Vec::new();
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&((28 + text.len() + bin.len()) as u32).to_le_bytes());
        out.extend_from_slice(&(text.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&text);
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
        out
    }

    /// The document as `.gltf` JSON whose buffer is the file `uri` (not written here).
    pub fn gltf_with_external_buffer(&self, uri: &str) -> Vec<u8> {
        let mut json = self.json.clone();
        json["buffers"] = json!([{ "byteLength": self.bin.len(), "uri": uri }]);
        serde_json::to_vec(&json).unwrap()
    }
}

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn nearest(p: DVec3, joints: &[DVec3]) -> usize {
    (0..joints.len())
        .min_by(|&a, &b| {
            p.distance_squared(joints[a])
                .total_cmp(&p.distance_squared(joints[b]))
        })
        .unwrap()
}

fn root(c: &Character) -> usize {
    c.parents.iter().position(|&p| p < 0).unwrap()
}
