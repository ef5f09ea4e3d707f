//! The primitives of the chosen mesh: bind-space positions, triangles, one group per
//! primitive, and the checks of their skin weights that real exporters often break.

use super::accessors::{check_finite, check_kind, collect};
use super::GltfError;
use crate::io::obj::ObjObject;
use glam::DVec3;
use gltf::accessor::{DataType, Dimensions};

/// Where one primitive's vertices sit in the concatenated vertex array.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PrimitiveSlot {
    pub primitive: usize,
    pub position_accessor: usize,
    pub first_vertex: usize,
    pub vertex_count: usize,
    pub has_normals: bool,
}

/// Every primitive of one mesh, vertices concatenated (primitives that share a POSITION
/// accessor share its vertices).
#[derive(Debug, Clone, Default)]
pub struct MeshGeometry {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub groups: Vec<ObjObject>,
    pub slots: Vec<PrimitiveSlot>,
    pub warnings: Vec<String>,
}

/// `meshes[i] 'name'`.
pub fn mesh_label(mesh: &gltf::Mesh) -> String {
    match mesh.name() {
        Some(name) => format!("meshes[{}] '{name}'", mesh.index()),
        None => format!("meshes[{}]", mesh.index()),
    }
}

/// Reads all primitives of `mesh`; `joints` is the skin's joint count.
pub fn read_mesh(
    mesh: &gltf::Mesh,
    joints: usize,
    buffers: &[Vec<u8>],
) -> Result<MeshGeometry, GltfError> {
    let mut geometry = MeshGeometry::default();
    for primitive in mesh.primitives() {
        read_primitive(mesh, &primitive, joints, buffers, &mut geometry)?;
    }
    Ok(geometry)
}

fn read_primitive(
    mesh: &gltf::Mesh,
    primitive: &gltf::Primitive,
    joints: usize,
    buffers: &[Vec<u8>],
    geometry: &mut MeshGeometry,
) -> Result<(), GltfError> {
    let label = format!("{} primitives[{}]", mesh_label(mesh), primitive.index());
    if primitive.mode() != gltf::mesh::Mode::Triangles {
        return Err(GltfError::NotTriangles {
            primitive: label,
            message: format!(
                "mode {} ({}); only TRIANGLES (4) can be read",
                mode_name(primitive.mode()),
                primitive.mode().as_gl_enum()
            ),
        });
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let slot = vertex_slot(primitive, &reader, &label, geometry)?;
    let indices = read_indices(primitive, &reader, slot.vertex_count, &label)?;
    let first_face = geometry.triangles.len();
    geometry.triangles.extend(
        indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]].map(|i| (slot.first_vertex + i as usize) as u32)),
    );
    geometry.groups.push(ObjObject {
        name: label.clone(),
        first_face,
        face_count: geometry.triangles.len() - first_face,
    });
    check_weights(primitive, &reader, joints, &label, &mut geometry.warnings)?;
    geometry.slots.push(slot);
    Ok(())
}

fn mode_name(mode: gltf::mesh::Mode) -> &'static str {
    use gltf::mesh::Mode::*;
    match mode {
        Points => "POINTS",
        Lines => "LINES",
        LineLoop => "LINE_LOOP",
        LineStrip => "LINE_STRIP",
        Triangles => "TRIANGLES",
        TriangleStrip => "TRIANGLE_STRIP",
        TriangleFan => "TRIANGLE_FAN",
    }
}

fn vertex_slot<'a, 's, F>(
    primitive: &gltf::Primitive<'a>,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    label: &str,
    geometry: &mut MeshGeometry,
) -> Result<PrimitiveSlot, GltfError>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let accessor =
        primitive
            .get(&gltf::Semantic::Positions)
            .ok_or_else(|| GltfError::NotTriangles {
                primitive: label.to_string(),
                message: "has no POSITION attribute".into(),
            })?;
    let has_normals = primitive.get(&gltf::Semantic::Normals).is_some();
    if let Some(shared) = geometry
        .slots
        .iter()
        .find(|s| s.position_accessor == accessor.index())
    {
        return Ok(PrimitiveSlot {
            primitive: primitive.index(),
            has_normals,
            ..shared.clone()
        });
    }
    let what = format!("POSITION of {label}");
    check_kind(&accessor, &[DataType::F32], Dimensions::Vec3, &what)?;
    let positions = collect(&accessor, reader.read_positions(), &what)?;
    check_finite(&accessor, &positions, &what)?;
    let slot = PrimitiveSlot {
        primitive: primitive.index(),
        position_accessor: accessor.index(),
        first_vertex: geometry.positions.len(),
        vertex_count: positions.len(),
        has_normals,
    };
    geometry.positions.extend(
        positions
            .iter()
            .map(|p| DVec3::from_array(p.map(f64::from))),
    );
    Ok(slot)
}

fn read_indices<'a, 's, F>(
    primitive: &gltf::Primitive<'a>,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    vertex_count: usize,
    label: &str,
) -> Result<Vec<u32>, GltfError>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let (indices, accessor) = match primitive.indices() {
        None => ((0..vertex_count as u32).collect::<Vec<_>>(), None),
        Some(accessor) => {
            let what = format!("the indices of {label}");
            let types = [DataType::U8, DataType::U16, DataType::U32];
            check_kind(&accessor, &types, Dimensions::Scalar, &what)?;
            let items = reader.read_indices().map(|i| i.into_u32());
            (collect(&accessor, items, &what)?, Some(accessor.index()))
        }
    };
    if indices.len() % 3 != 0 {
        return Err(GltfError::NotTriangles {
            primitive: label.to_string(),
            message: format!("{} indices do not make whole triangles", indices.len()),
        });
    }
    if let Some(element) = indices.iter().position(|&i| i as usize >= vertex_count) {
        return Err(GltfError::IndexOutOfRange {
            accessor: accessor.unwrap_or(0),
            message: format!(
                "index {} at element {element} (0-based) of {label} is past its {vertex_count} vertices",
                indices[element]
            ),
        });
    }
    Ok(indices)
}

/// Joint indices with weight must name a joint (an error otherwise); weights that do not sum
/// to 1 and joint indices used with zero weight are read with a warning, as viewers do
/// (the Khronos validator's ACCESSOR_WEIGHTS_NON_NORMALIZED and
/// ACCESSOR_JOINTS_USED_ZERO_WEIGHT).
fn check_weights<'a, 's, F>(
    primitive: &gltf::Primitive<'a>,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    joints: usize,
    label: &str,
    warnings: &mut Vec<String>,
) -> Result<(), GltfError>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let mut sums: Vec<f64> = Vec::new();
    let mut zero_weight_uses = 0usize;
    for set in 0.. {
        let (Some(joint_accessor), Some(weight_accessor)) = (
            primitive.get(&gltf::Semantic::Joints(set)),
            primitive.get(&gltf::Semantic::Weights(set)),
        ) else {
            break;
        };
        let what = format!("JOINTS_{set} of {label}");
        let joint_values = collect(
            &joint_accessor,
            reader.read_joints(set).map(|j| j.into_u16()),
            &what,
        )?;
        let weights = collect(
            &weight_accessor,
            reader.read_weights(set).map(|w| w.into_f32()),
            &format!("WEIGHTS_{set} of {label}"),
        )?;
        check_finite(
            &weight_accessor,
            &weights,
            &format!("WEIGHTS_{set} of {label}"),
        )?;
        sums.resize(sums.len().max(weights.len()), 0.0);
        for (element, (j, w)) in joint_values.iter().zip(&weights).enumerate() {
            for (&joint, &weight) in j.iter().zip(w) {
                if weight != 0.0 && joint as usize >= joints {
                    return Err(GltfError::IndexOutOfRange {
                        accessor: joint_accessor.index(),
                        message: format!(
                            "{what}: element {element} (0-based) uses joint {joint}, the skin has {joints}"
                        ),
                    });
                }
                zero_weight_uses += usize::from(weight == 0.0 && joint != 0);
                sums[element] += f64::from(weight);
            }
        }
    }
    if sums.is_empty() {
        warnings.push(format!(
            "{label} has no JOINTS_0/WEIGHTS_0 though its node has a skin"
        ));
    }
    warn_weight_sums(&sums, label, warnings);
    if zero_weight_uses > 0 {
        warnings.push(format!(
            "ACCESSOR_JOINTS_USED_ZERO_WEIGHT: {label} names a joint with zero weight {zero_weight_uses} times (ignored)"
        ));
    }
    Ok(())
}

fn warn_weight_sums(sums: &[f64], label: &str, warnings: &mut Vec<String>) {
    let off: Vec<usize> = (0..sums.len())
        .filter(|&v| (sums[v] - 1.0).abs() > 1e-3)
        .collect();
    if let Some(&first) = off.first() {
        warnings.push(format!(
            "ACCESSOR_WEIGHTS_NON_NORMALIZED: the weights of {} vertices of {label} do not sum to 1 (first: vertex {first} (0-based), sum {:.4}); read as they are",
            off.len(),
            sums[first]
        ));
    }
}
