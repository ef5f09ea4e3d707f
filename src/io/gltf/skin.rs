//! The skeleton of a glTF skin in its bind pose.
//!
//! A skin's inverse bind matrix `IBM_j` takes the mesh's bind space into joint `j`'s local
//! space; skinning places a vertex at `sum_j w_j · W_j · IBM_j · v`, with `W_j` the joint
//! node's world matrix (the mesh node's own transform is ignored, as the specification says).
//! When the node tree rests in the bind pose every `W_j · IBM_j` is the same matrix: the one
//! that takes bind space to world space. cagecast takes that matrix from the skin's root
//! joint, places every vertex and joint with it (joint `j` at `W_root · IBM_root · IBM_j⁻¹ · 0`),
//! and reports the joints whose rest-pose node sits elsewhere.

use super::accessors::{check_finite, check_kind, collect};
use super::nodes::NodeTree;
use super::GltfError;
use glam::{DMat4, DVec3};
use gltf::accessor::{DataType, Dimensions};

/// Joints of a skin in the skin's order, in the bind pose, in world space.
#[derive(Debug, Clone)]
pub struct BindSkeleton {
    pub names: Vec<String>,
    /// Index of the nearest ancestor node that is also a joint, `-1` for a root.
    pub parents: Vec<i64>,
    pub positions: Vec<DVec3>,
    /// Bind space to world space: `W_root · IBM_root`.
    pub bind_to_world: DMat4,
    /// Set when the node tree's rest pose puts joints elsewhere than the bind pose.
    pub rest_differs: Option<RestPoseDifference>,
}

/// How far the node tree's rest pose is from the bind pose.
#[derive(Debug, Clone, PartialEq)]
pub struct RestPoseDifference {
    /// Joints whose rest position differs from the bind position by more than 1e-5 of the
    /// skeleton's size.
    pub joints: usize,
    /// The topmost joint that moved (its parent did not), in the skin's order.
    pub topmost_joint: String,
    /// The largest distance a joint moved (world units).
    pub largest_distance: f64,
}

/// Reads `skin`'s joints, parents and bind-pose positions.
pub fn bind_skeleton(
    skin: &gltf::Skin,
    tree: &NodeTree,
    buffers: &[Vec<u8>],
) -> Result<BindSkeleton, GltfError> {
    let nodes: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    if nodes.is_empty() {
        return Err(GltfError::SkinWithoutJoints {
            skin: skin_label(skin),
        });
    }
    let names: Vec<String> = skin
        .joints()
        .map(|j| {
            j.name()
                .map_or_else(|| format!("node {}", j.index()), str::to_string)
        })
        .collect();
    let parents = nodes
        .iter()
        .map(|&n| {
            tree.nearest_ancestor(n, |a| nodes.contains(&a))
                .map_or(-1, |a| {
                    nodes.iter().position(|&j| j == a).unwrap_or(0) as i64
                })
        })
        .collect::<Vec<_>>();
    let inverse_binds = inverse_bind_matrices(skin, nodes.len(), buffers)?;
    let root = parents.iter().position(|&p| p < 0).unwrap_or(0);
    let bind_to_world = tree.world[nodes[root]] * inverse_binds[root];
    let positions: Vec<DVec3> = inverse_binds
        .iter()
        .map(|ibm| bind_to_world.transform_point3(ibm.inverse().transform_point3(DVec3::ZERO)))
        .collect();
    let rest: Vec<DVec3> = nodes
        .iter()
        .map(|&n| tree.world[n].transform_point3(DVec3::ZERO))
        .collect();
    let rest_differs = rest_difference(&names, &parents, &positions, &rest);
    Ok(BindSkeleton {
        names,
        parents,
        positions,
        bind_to_world,
        rest_differs,
    })
}

/// `skins[i] 'name'`.
pub fn skin_label(skin: &gltf::Skin) -> String {
    match skin.name() {
        Some(name) => format!("skins[{}] '{name}'", skin.index()),
        None => format!("skins[{}]", skin.index()),
    }
}

fn inverse_bind_matrices(
    skin: &gltf::Skin,
    joints: usize,
    buffers: &[Vec<u8>],
) -> Result<Vec<DMat4>, GltfError> {
    let Some(accessor) = skin.inverse_bind_matrices() else {
        return Ok(vec![DMat4::IDENTITY; joints]);
    };
    let what = "the inverse bind matrices";
    check_kind(&accessor, &[DataType::F32], Dimensions::Mat4, what)?;
    let reader = skin.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let matrices = collect(&accessor, reader.read_inverse_bind_matrices(), what)?;
    if matrices.len() != joints {
        return Err(GltfError::BadAccessor {
            accessor: accessor.index(),
            message: format!(
                "{what} are {} for {} joints of {}",
                matrices.len(),
                joints,
                skin_label(skin)
            ),
        });
    }
    let flat: Vec<[f32; 16]> = matrices
        .iter()
        .map(|m| std::array::from_fn(|i| m[i / 4][i % 4]))
        .collect();
    check_finite(&accessor, &flat, what)?;
    let matrices: Vec<DMat4> = matrices
        .iter()
        .map(|m| DMat4::from_cols_array_2d(&m.map(|c| c.map(f64::from))))
        .collect();
    if let Some(j) = matrices.iter().position(|m| m.determinant().abs() < 1e-30) {
        return Err(GltfError::BadAccessor {
            accessor: accessor.index(),
            message: format!("inverse bind matrix {j} (0-based) cannot be inverted"),
        });
    }
    Ok(matrices)
}

fn rest_difference(
    names: &[String],
    parents: &[i64],
    bind: &[DVec3],
    rest: &[DVec3],
) -> Option<RestPoseDifference> {
    let (low, high) = crate::mesh::bounds(bind.iter().copied());
    let tolerance = 1e-5 * (high - low).length().max(f64::MIN_POSITIVE);
    let moved: Vec<bool> = bind
        .iter()
        .zip(rest)
        .map(|(b, r)| b.distance(*r) > tolerance)
        .collect();
    let joints = moved.iter().filter(|&&m| m).count();
    let topmost = (0..moved.len())
        .find(|&j| moved[j] && (parents[j] < 0 || !moved[parents[j] as usize]))
        .or_else(|| moved.iter().position(|&m| m))?;
    let largest_distance = bind
        .iter()
        .zip(rest)
        .map(|(b, r)| b.distance(*r))
        .fold(0.0, f64::max);
    Some(RestPoseDifference {
        joints,
        topmost_joint: names[topmost].clone(),
        largest_distance,
    })
}
