//! glTF 2.0 characters (`.gltf` with its buffers, `.glb`): the skinned mesh and its skin's
//! skeleton, both in the bind pose and in world space (metres, +Y up, as glTF defines them).
//!
//! - The mesh: `--mesh NAME` (a mesh or node name) or, by default, the skinned mesh with the
//!   most vertices; every primitive of it, triangles only, one group per primitive.
//! - The skeleton: the skin's joints in the skin's order; a joint's parent is its nearest
//!   ancestor node that is also a joint; positions from the inverse bind matrices (`skin.rs`
//!   says how bind space reaches world space, node transforms above included).
//! - What real exporters get wrong is read as viewers read it, with a warning in
//!   [`GltfInfo::warnings`] named after the Khronos validator's code.
//! - Anything else wrong is a [`GltfError`] naming the element, status 20-29.
//!
//! [`write`](mod@write) writes the results back: the same file with new positions, or a character with
//! extra rigidly skinned meshes.

mod accessors;
mod buffers;
mod error;
mod nodes;
mod primitives;
mod skin;
pub mod write;

pub use error::GltfError;
pub use skin::RestPoseDifference;

use crate::io::obj::PolygonMesh;
use crate::io::skeleton_json::SkeletonFile;
use glam::{DMat4, DVec3};
use nodes::NodeTree;
use primitives::{mesh_label, MeshGeometry, PrimitiveSlot};
use std::path::Path;

/// Which mesh to read.
#[derive(Debug, Clone, Default)]
pub struct GltfOptions {
    /// A mesh or node name; `None` picks the skinned mesh with the most vertices.
    pub mesh: Option<String>,
}

/// A skinned character read from glTF.
#[derive(Debug, Clone)]
pub struct GltfCharacter {
    /// World-space bind-pose positions, the triangles of every primitive, one object per
    /// primitive (`meshes[0] 'Body' primitives[1]`).
    pub skin: PolygonMesh,
    /// The skin's joints in the skin's order, world-space bind-pose positions.
    pub skeleton: SkeletonFile,
    pub info: GltfInfo,
    source: Source,
}

/// What a report says about the file.
#[derive(Debug, Clone, PartialEq)]
pub struct GltfInfo {
    /// The chosen mesh and the node that skins it, as `meshes[i] 'name'` / `nodes[i] 'name'`.
    pub mesh: String,
    pub node: String,
    pub primitives: usize,
    /// Every other mesh of the file with its vertex count and whether a skin uses it.
    pub other_meshes: Vec<String>,
    /// World units and up axis (glTF's, fixed by the specification).
    pub units: &'static str,
    pub up_axis: &'static str,
    /// Scale and up axis of the file's bind space (the data as stored), e.g. 0.01 and `+Z`
    /// for a centimetre, Z-up armature placed by a node transform.
    pub bind_space_scale: f64,
    pub bind_space_up_axis: &'static str,
    pub rest_differs: Option<RestPoseDifference>,
    pub warnings: Vec<String>,
}

/// What the writer needs to put results back into the file.
#[derive(Debug, Clone)]
struct Source {
    json: serde_json::Value,
    buffers: Vec<Vec<u8>>,
    mesh: usize,
    skin: usize,
    /// The node that skins the mesh, and its parent.
    node: usize,
    node_parent: Option<usize>,
    slots: Vec<PrimitiveSlot>,
    bind_to_world: DMat4,
}

/// Indices of the chosen mesh, its skin and node, and the node's parent.
struct Placement {
    mesh: usize,
    skin: usize,
    node: usize,
    node_parent: Option<usize>,
}

/// Reads a `.gltf` (buffers beside it or in data URIs) or `.glb` file.
pub fn read_gltf(path: &Path, options: &GltfOptions) -> Result<GltfCharacter, GltfError> {
    let bytes = std::fs::read(path).map_err(|e| GltfError::Io {
        message: format!("{}: {e}", path.display()),
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_gltf(&bytes, Some(base), options)
}

/// Parses glTF bytes; `base` is the folder for external buffers (`None`: none allowed).
/// A panic inside the `gltf` crate on a structure it does not check becomes
/// [`GltfError::Malformed`].
pub fn parse_gltf(
    bytes: &[u8],
    base: Option<&Path>,
    options: &GltfOptions,
) -> Result<GltfCharacter, GltfError> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        parse_checked(bytes, base, options)
    }))
    .unwrap_or_else(|panic| {
        let message = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        Err(GltfError::Malformed {
            message: format!("the glTF reader failed: {message}"),
        })
    })
}

fn parse_checked(
    bytes: &[u8],
    base: Option<&Path>,
    options: &GltfOptions,
) -> Result<GltfCharacter, GltfError> {
    let gltf = gltf::Gltf::from_slice(bytes)?;
    let json = raw_json(bytes)?;
    let buffers = buffers::load_buffers(&gltf.document, gltf.blob.clone(), base)?;
    let document = &gltf.document;
    let (node, mesh, skin) = choose_mesh(document, options)?;
    let tree = NodeTree::new(document)?;
    let skeleton = skin::bind_skeleton(&skin, &tree, &buffers)?;
    let mut geometry = primitives::read_mesh(&mesh, skeleton.names.len(), &buffers)?;
    let mut warnings = node_warnings(&node, &tree);
    warnings.append(&mut geometry.warnings);
    let info = GltfInfo {
        mesh: mesh_label(&mesh),
        node: node_label(&node),
        primitives: mesh.primitives().len(),
        other_meshes: other_meshes(document, mesh.index()),
        units: "metres",
        up_axis: "+Y",
        bind_space_scale: skeleton.bind_to_world.determinant().abs().cbrt(),
        bind_space_up_axis: up_axis_of(skeleton.bind_to_world),
        rest_differs: skeleton.rest_differs.clone(),
        warnings,
    };
    let place = Placement {
        mesh: mesh.index(),
        skin: skin.index(),
        node: node.index(),
        node_parent: tree.parents[node.index()],
    };
    Ok(character(geometry, skeleton, info, json, buffers, place))
}

fn character(
    geometry: MeshGeometry,
    skeleton: skin::BindSkeleton,
    info: GltfInfo,
    json: serde_json::Value,
    buffers: Vec<Vec<u8>>,
    place: Placement,
) -> GltfCharacter {
    let world: Vec<DVec3> = geometry
        .positions
        .iter()
        .map(|&p| skeleton.bind_to_world.transform_point3(p))
        .collect();
    let mut skin_mesh = crate::io::obj::triangles_to_polygons(&world, &geometry.triangles);
    skin_mesh.objects = geometry.groups;
    GltfCharacter {
        skin: skin_mesh,
        skeleton: SkeletonFile {
            names: skeleton.names,
            parents: skeleton.parents,
            positions: skeleton.positions,
        },
        info,
        source: Source {
            json,
            buffers,
            mesh: place.mesh,
            skin: place.skin,
            node: place.node,
            node_parent: place.node_parent,
            slots: geometry.slots,
            bind_to_world: skeleton.bind_to_world,
        },
    }
}

/// The node, mesh and skin to read.
fn choose_mesh<'a>(
    document: &'a gltf::Document,
    options: &GltfOptions,
) -> Result<(gltf::Node<'a>, gltf::Mesh<'a>, gltf::Skin<'a>), GltfError> {
    let skinned = || {
        document
            .nodes()
            .filter_map(|n| Some((n.clone(), n.mesh()?, n.skin()?)))
    };
    if let Some(name) = &options.mesh {
        let wanted = document
            .meshes()
            .find(|m| m.name() == Some(name.as_str()))
            .or_else(|| {
                document
                    .nodes()
                    .find(|n| n.name() == Some(name.as_str()))
                    .and_then(|n| n.mesh())
            })
            .ok_or_else(|| GltfError::UnknownMesh {
                name: name.clone(),
                available: document.meshes().map(|m| mesh_label(&m)).collect(),
            })?;
        return skinned()
            .find(|(_, m, _)| m.index() == wanted.index())
            .ok_or_else(|| GltfError::NoSkin {
                message: format!("{} has no skin: no node gives it one", mesh_label(&wanted)),
            });
    }
    skinned()
        .fold(
            None,
            |best: Option<(gltf::Node, gltf::Mesh, gltf::Skin)>, c| match best {
                Some(b) if vertex_count(&b.1) >= vertex_count(&c.1) => Some(b),
                _ => Some(c),
            },
        )
        .ok_or_else(|| GltfError::NoSkin {
            message: format!(
                "no skin: no node has both a mesh and a skin (meshes: {})",
                document
                    .meshes()
                    .map(|m| mesh_label(&m))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })
}

/// Vertices of a mesh as its accessors declare them (primitives sharing one counted once).
fn vertex_count(mesh: &gltf::Mesh) -> usize {
    let mut seen: Vec<usize> = Vec::new();
    mesh.primitives()
        .filter_map(|p| p.get(&gltf::Semantic::Positions))
        .filter(|a| {
            let new = !seen.contains(&a.index());
            seen.push(a.index());
            new
        })
        .map(|a| a.count())
        .sum()
}

fn other_meshes(document: &gltf::Document, chosen: usize) -> Vec<String> {
    document
        .meshes()
        .filter(|m| m.index() != chosen)
        .map(|m| {
            let skinned = document
                .nodes()
                .any(|n| n.skin().is_some() && n.mesh().is_some_and(|nm| nm.index() == m.index()));
            format!(
                "{} ({} vertices, {})",
                mesh_label(&m),
                vertex_count(&m),
                if skinned { "skinned" } else { "not skinned" }
            )
        })
        .collect()
}

fn node_label(node: &gltf::Node) -> String {
    match node.name() {
        Some(name) => format!("nodes[{}] '{name}'", node.index()),
        None => format!("nodes[{}]", node.index()),
    }
}

/// The specification ignores a skinned mesh node's own placement; the Khronos validator
/// warns about both cases.
fn node_warnings(node: &gltf::Node, tree: &NodeTree) -> Vec<String> {
    let mut warnings = Vec::new();
    let label = node_label(node);
    if let Some(parent) = tree.parents[node.index()] {
        warnings.push(format!(
            "NODE_SKINNED_MESH_NON_ROOT: {label} is a child of nodes[{parent}], not a root; its parents' transforms are ignored, as the specification says"
        ));
    }
    let identity = node.transform().matrix() == glam::Mat4::IDENTITY.to_cols_array_2d();
    if !identity {
        warnings.push(format!(
            "NODE_SKINNED_MESH_LOCAL_TRANSFORMS: {label} has its own transform; it is ignored, as the specification says (the skin's joints place the mesh)"
        ));
    }
    warnings
}

/// The file's JSON as written (every field kept), from a `.gltf` or a GLB's JSON chunk.
fn raw_json(bytes: &[u8]) -> Result<serde_json::Value, GltfError> {
    let text = if bytes.starts_with(b"glTF") {
        let length = bytes
            .get(12..16)
            .map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
        bytes.get(20..20 + length).unwrap_or_default()
    } else {
        bytes
    };
    serde_json::from_slice(text).map_err(|e| GltfError::NotGltf {
        message: e.to_string(),
    })
}

/// The bind-space axis that world +Y comes from.
fn up_axis_of(bind_to_world: DMat4) -> &'static str {
    let up = bind_to_world.inverse().transform_vector3(DVec3::Y);
    let axes = [
        (DVec3::X, "+X"),
        (-DVec3::X, "-X"),
        (DVec3::Y, "+Y"),
        (-DVec3::Y, "-Y"),
        (DVec3::Z, "+Z"),
        (-DVec3::Z, "-Z"),
    ];
    axes.iter()
        .max_by(|a, b| up.dot(a.0).total_cmp(&up.dot(b.0)))
        .map_or("+Y", |a| a.1)
}
