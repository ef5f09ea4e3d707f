//! `cagecast_mesh`: a validated, triangulated closed surface (a skin).

use super::{
    boundary, cagecast_status, free_handle, handle, input, new_handle, optional_output, out_param,
    output,
};
use crate::mesh::Mesh;
use glam::DVec3;

/// An immutable, validated closed surface. Any number of threads may use a mesh at once (the
/// spherical parameterization a repair caches in it is computed once, under a lock).
#[allow(non_camel_case_types)]
pub struct cagecast_mesh {
    pub(crate) mesh: Mesh,
    /// The spherical parameterization, computed by the first repair that needs it.
    pub(crate) sphere: std::sync::OnceLock<crate::sphere::SphereMap>,
}

/// Reads `count` xyz triples.
pub(crate) unsafe fn read_points(
    ptr: *const f64,
    count: usize,
    name: &str,
) -> Result<Vec<DVec3>, Box<super::Failure>> {
    let flat = unsafe { input(ptr, count.saturating_mul(3), name) }?;
    Ok(flat
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect())
}

/// Creates a mesh from polygons the way DCCs hand them over (Maya's MFnMesh, USD's
/// faceVertexCounts): validates and triangulates it.
///
/// - `positions`: `vertex_count` xyz triples (3 * vertex_count doubles), copied.
/// - `face_counts`: `face_count` corner counts, each >= 3.
/// - `face_indices`: `index_count` zero-based vertex indices, face after face; `index_count`
///   must equal the sum of `face_counts`.
/// - `out_mesh`: receives the new mesh on success. Untouched on failure.
///
/// Surfaces whose faces all point inward are turned outward. The ray tree that cage, repair
/// and binding calls query is built by the first such call, not here (about 10 ms for a
/// 13k-vertex skin); calls on several threads that share the mesh wait for that one build.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`out_mesh` NULL, or an array NULL with
/// a non-zero count); `CAGECAST_INVALID_ARGUMENT` (a count too large to address);
/// `CAGECAST_MALFORMED_MESH` (no faces, counts and indices disagree, a face with < 3
/// corners); `CAGECAST_INDEX_OUT_OF_RANGE`; `CAGECAST_NON_FINITE_VERTEX`;
/// `CAGECAST_DEGENERATE_FACE`; `CAGECAST_OPEN_SURFACE`; `CAGECAST_NON_MANIFOLD_EDGE`;
/// `CAGECAST_INCONSISTENT_ORIENTATION`; `CAGECAST_DISCONNECTED_SURFACE`.
/// Ownership: the arrays are copied; the caller owns the new mesh and frees it with
/// `cagecast_mesh_free`. Aliasing: none (inputs are read-only). Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_create(
    positions: *const f64,
    vertex_count: usize,
    face_counts: *const u32,
    face_count: usize,
    face_indices: *const u32,
    index_count: usize,
    out_mesh: *mut *mut cagecast_mesh,
) -> cagecast_status {
    boundary(|| {
        let out = unsafe { out_param(out_mesh, "out_mesh") }?;
        let points = unsafe { read_points(positions, vertex_count, "positions") }?;
        let counts = unsafe { input(face_counts, face_count, "face_counts") }?;
        let indices = unsafe { input(face_indices, index_count, "face_indices") }?;
        let mesh = Mesh::from_polygons(&points, counts, indices)?;
        *out = new_handle(cagecast_mesh {
            mesh,
            sphere: std::sync::OnceLock::new(),
        });
        Ok(())
    })
}

/// Frees a mesh. Cages built from the mesh stay valid.
///
/// Statuses: none (cannot fail). Ownership: takes back a mesh from `cagecast_mesh_create`;
/// NULL is accepted and ignored. Aliasing: none. Thread safety: no other call may use the
/// mesh during or after this one.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_free(mesh: *mut cagecast_mesh) {
    unsafe { free_handle(mesh) }
}

/// Number of vertex positions the mesh was created with (0 for NULL).
///
/// Statuses: none (cannot fail). Ownership: borrows `mesh` for the call. Aliasing: none.
/// Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_vertex_count(mesh: *const cagecast_mesh) -> usize {
    unsafe { mesh.as_ref() }.map_or(0, |m| m.mesh.positions().len())
}

/// Number of triangles after triangulation (0 for NULL).
///
/// Statuses: none (cannot fail). Ownership: borrows `mesh` for the call. Aliasing: none.
/// Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_triangle_count(mesh: *const cagecast_mesh) -> usize {
    unsafe { mesh.as_ref() }.map_or(0, |m| m.mesh.triangles().len())
}

/// Copies the triangles (3 vertex indices each, outward-oriented) into `out`, which must hold
/// `3 * cagecast_mesh_triangle_count(mesh)` elements (`capacity`). Triangle t came from input
/// polygon `out_polygons[t]` when `out_polygons` is not NULL; it then holds
/// `polygons_capacity >= cagecast_mesh_triangle_count(mesh)` elements.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`mesh` or `out` NULL);
/// `CAGECAST_BUFFER_TOO_SMALL` (either output short; then neither is written). Ownership:
/// borrows `mesh`; the outputs are the caller's. Aliasing: the outputs must not overlap.
/// Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_copy_triangles(
    mesh: *const cagecast_mesh,
    out: *mut u32,
    capacity: usize,
    out_polygons: *mut u32,
    polygons_capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let mesh = &unsafe { handle(mesh, "mesh") }?.mesh;
        let triangles = mesh.triangles();
        let target = unsafe { output(out, capacity, triangles.len() * 3, "out") }?;
        let polygons = unsafe {
            optional_output(
                out_polygons,
                polygons_capacity,
                triangles.len(),
                "out_polygons",
            )
        }?;
        target.copy_from_slice(triangles.as_flattened());
        if let Some(polygons) = polygons {
            polygons.copy_from_slice(mesh.triangle_polygon());
        }
        Ok(())
    })
}

/// Writes the number of handles of the closed surface (0 for a sphere-like skin) to `out_genus`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`mesh` or `out_genus` NULL).
/// Ownership: borrows `mesh`; `out_genus` is the caller's. Aliasing: none. Thread safety:
/// thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_get_genus(
    mesh: *const cagecast_mesh,
    out_genus: *mut u32,
) -> cagecast_status {
    boundary(|| {
        let mesh = &unsafe { handle(mesh, "mesh") }?.mesh;
        *unsafe { out_param(out_genus, "out_genus") }? = mesh.genus() as u32;
        Ok(())
    })
}
