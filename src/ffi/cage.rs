//! `cagecast_cage`: a cage built around a skin from its skeleton.

use super::{
    boundary, cagecast_progress_fn, cagecast_status, free_handle, handle, init_struct, input,
    mesh::cagecast_mesh, new_handle, optional_output, out_param, output, sized_input, sized_output,
    skeleton::cagecast_skeleton, with_progress, Extensible,
};
use crate::cage::layout::{BodyLayout, Part, SectionScheme};
use crate::cage::{build_cage_with_layout, Cage, CageOptions, OvershootOptions};
use crate::skeleton::CageSkeleton;
use std::ffi::c_void;

/// A built cage: positions, triangles and the provenance of each vertex. Any number of
/// threads may read a cage at once; `cagecast_cage_repair` and `cagecast_cage_repair_pair`
/// change it in place and need it to themselves.
#[allow(non_camel_case_types)]
pub struct cagecast_cage {
    pub(crate) cage: Cage,
    /// The body part of each cage skeleton node and of each rig joint (see `layout.rs`).
    pub(crate) node_parts: Vec<Part>,
    pub(crate) joint_parts: Vec<Option<Part>>,
}

/// Cage densities and tuning; set up with `cagecast_cage_options_init()` (defaults and
/// `struct_size`), then change fields.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cagecast_cage_options {
    /// `sizeof(struct cagecast_cage_options)`, set by `cagecast_cage_options_init`.
    pub struct_size: u32,
    /// d_c: vertices of each cross-section polygon; even, 4..64. Default 8.
    pub cross_section: u32,
    /// d_b: intervals each bone is cut into by cross-sections; 1..64. Default 8.
    pub bone_sections: u32,
    /// d_r: rings around each junction's front and back centre, counting the outer loop; 1..32. Default 4.
    pub rings: u32,
    /// Over-shooting fix: deflection of the retry rays in degrees, 0..30. Default 6.
    pub overshoot_deflection_degrees: f64,
    /// Over-shooting fix: retry rays per ring, 1..64. Default 8.
    pub overshoot_rays_per_ring: u32,
    /// Over-shooting fix: relative distance from the retry rays' median that marks an outlier. Default 0.3.
    pub overshoot_distance_tolerance: f64,
    /// How chains are cut into cross-sections: 0 (default) `d_b` intervals per canonical body
    /// segment, so rigs of the same body that differ in names, joint order and joints inside
    /// a segment share connectivity; 1 the paper's `d_b` intervals per bone. Other values
    /// are CAGECAST_INVALID_ARGUMENT. (Since 0.3.)
    pub sections: u32,
}

impl From<&cagecast_cage_options> for CageOptions {
    fn from(o: &cagecast_cage_options) -> Self {
        CageOptions {
            cross_section: o.cross_section,
            bone_sections: o.bone_sections,
            rings: o.rings,
            sections: match o.sections {
                0 => SectionScheme::Layout,
                _ => SectionScheme::PerBone,
            },
            overshoot: OvershootOptions {
                deflection_degrees: o.overshoot_deflection_degrees,
                rays_per_ring: o.overshoot_rays_per_ring,
                distance_tolerance: o.overshoot_distance_tolerance,
            },
        }
    }
}

// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_cage_options {}

/// Counts from the construction; set up with `cagecast_cage_stats_init()`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct cagecast_cage_stats {
    /// `sizeof(struct cagecast_cage_stats)`, set by `cagecast_cage_stats_init`.
    pub struct_size: u32,
    pub vertex_count: usize,
    pub triangle_count: usize,
    pub rays_cast: usize,
    /// Vertices whose nominal ray over-shot and was replaced by a deflected ray.
    pub rays_replaced: usize,
    /// Vertices where no ray met the over-shooting criterion.
    pub unresolved: usize,
    /// Section vertices moved on along their ray out of a cavity of the skin (a mouth).
    pub rays_through_cavities: usize,
}

// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_cage_stats {}

/// Fills `options` with the defaults (densities (8, 8, 4), the paper's working choice) and
/// its `struct_size`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`options` NULL). Ownership: `options`
/// is the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_options_init(
    options: *mut cagecast_cage_options,
) -> cagecast_status {
    unsafe { init_struct(options, default_options(), "options") }
}

fn default_options() -> cagecast_cage_options {
    let d = CageOptions::default();
    cagecast_cage_options {
        struct_size: cagecast_cage_options::SIZE,
        cross_section: d.cross_section,
        bone_sections: d.bone_sections,
        rings: d.rings,
        overshoot_deflection_degrees: d.overshoot.deflection_degrees,
        overshoot_rays_per_ring: d.overshoot.rays_per_ring,
        overshoot_distance_tolerance: d.overshoot.distance_tolerance,
        sections: 0,
    }
}

/// Fills `stats` with zeros and its `struct_size`, ready for `cagecast_cage_get_stats`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`stats` NULL). Ownership: `stats` is
/// the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_stats_init(
    stats: *mut cagecast_cage_stats,
) -> cagecast_status {
    let zero = cagecast_cage_stats {
        struct_size: cagecast_cage_stats::SIZE,
        ..Default::default()
    };
    unsafe { init_struct(stats, zero, "stats") }
}

/// Builds the cage of `skin` around `skeleton`.
///
/// - `end_joints`: `end_joint_count` joint indices where the cage is capped (e.g. wrists,
///   ankles, head); the cage skeleton is the union of the paths from the root to them.
/// - `options`: NULL for the defaults, else set up by `cagecast_cage_options_init`.
/// - `progress`, `user_data`: optional callback (NULL for none), called with stage "cage";
///   may be called from worker threads; returning false cancels with `CAGECAST_CANCELLED`.
/// - `out_cage`: receives the cage. Untouched on failure.
///
/// The same skeleton structure and options give the same triangles on every character.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`skin`, `skeleton` or `out_cage` NULL,
/// or `end_joints` NULL with a non-zero count); `CAGECAST_INVALID_ARGUMENT` (an option out of
/// range, or a wrong `options->struct_size`); `CAGECAST_UNKNOWN_END_JOINT` (an end joint index
/// past the joints); `CAGECAST_BAD_END_JOINTS` (none, duplicates, the root, one on another's
/// path, no junction); `CAGECAST_JOINT_OUTSIDE_SKIN`; `CAGECAST_RAY_MISSED_SKIN`;
/// `CAGECAST_CANCELLED`.
/// Ownership: the caller owns the new cage and frees it with `cagecast_cage_free`; it does not
/// borrow `skin` or `skeleton`, which are only read during the call.
/// Aliasing: none (all inputs are read-only). Thread safety: thread-safe; any number of
/// builds may run at once on the same skin and skeleton.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_build(
    skin: *const cagecast_mesh,
    skeleton: *const cagecast_skeleton,
    end_joints: *const u32,
    end_joint_count: usize,
    options: *const cagecast_cage_options,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_cage: *mut *mut cagecast_cage,
) -> cagecast_status {
    boundary(|| {
        let skin = &unsafe { handle(skin, "skin") }?.mesh;
        let skeleton = &unsafe { handle(skeleton, "skeleton") }?.skeleton;
        let ends: Vec<usize> = unsafe { input(end_joints, end_joint_count, "end_joints") }?
            .iter()
            .map(|&e| e as usize)
            .collect();
        let given = unsafe { sized_input(options, "options") }?;
        if given.is_some_and(|o| o.sections > 1) {
            return Err(crate::Error::Argument(
                "options.sections must be 0 (layout) or 1 (per bone)".into(),
            )
            .into());
        }
        let options = given.map_or_else(CageOptions::default, CageOptions::from);
        let out = unsafe { out_param(out_cage, "out_cage") }?;
        let cage_skeleton = CageSkeleton::new(skeleton, &ends)?;
        let layout = BodyLayout::new(&cage_skeleton, skin.positions(), options.sections);
        let cage = with_progress(progress, user_data, |p| {
            build_cage_with_layout(skin, &cage_skeleton, &layout, &options, p)
        })?;
        *out = new_handle(cagecast_cage {
            cage,
            joint_parts: layout.joint_parts(&cage_skeleton),
            node_parts: layout.node_parts,
        });
        Ok(())
    })
}

/// Frees a cage.
///
/// Statuses: none (cannot fail). Ownership: takes back a cage from `cagecast_cage_build`;
/// NULL is accepted and ignored. Aliasing: none. Thread safety: no other call may use the
/// cage during or after this one.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_free(cage: *mut cagecast_cage) {
    unsafe { free_handle(cage) }
}

/// Number of cage vertices (0 for NULL).
///
/// Statuses: none (cannot fail). Ownership: borrows `cage` for the call. Aliasing: none.
/// Thread safety: thread-safe, except during a repair of the same cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_vertex_count(cage: *const cagecast_cage) -> usize {
    unsafe { cage.as_ref() }.map_or(0, |c| c.cage.positions.len())
}

/// Number of cage triangles (0 for NULL).
///
/// Statuses: none (cannot fail). Ownership: borrows `cage` for the call. Aliasing: none.
/// Thread safety: thread-safe, except during a repair of the same cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_triangle_count(cage: *const cagecast_cage) -> usize {
    unsafe { cage.as_ref() }.map_or(0, |c| c.cage.triangles.len())
}

/// Copies the vertex positions as xyz triples into `out`, which must hold
/// `3 * cagecast_cage_vertex_count(cage)` doubles (`capacity` is its size in elements).
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`cage` or `out` NULL);
/// `CAGECAST_BUFFER_TOO_SMALL`. Ownership: borrows `cage`; `out` is the caller's.
/// Aliasing: none. Thread safety: thread-safe, except during a repair of the same cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_copy_positions(
    cage: *const cagecast_cage,
    out: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let cage = &unsafe { handle(cage, "cage") }?.cage;
        let target = unsafe { output(out, capacity, cage.positions.len() * 3, "out") }?;
        for (chunk, p) in target.chunks_exact_mut(3).zip(&cage.positions) {
            chunk.copy_from_slice(&p.to_array());
        }
        Ok(())
    })
}

/// Copies the triangles (3 vertex indices each, counter-clockwise seen from outside) into
/// `out`, which must hold `3 * cagecast_cage_triangle_count(cage)` elements (`capacity`).
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`cage` or `out` NULL);
/// `CAGECAST_BUFFER_TOO_SMALL`. Ownership: borrows `cage`; `out` is the caller's.
/// Aliasing: none. Thread safety: thread-safe, except during a repair of the same cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_copy_triangles(
    cage: *const cagecast_cage,
    out: *mut u32,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let cage = &unsafe { handle(cage, "cage") }?.cage;
        let target = unsafe { output(out, capacity, cage.triangles.len() * 3, "out") }?;
        target.copy_from_slice(cage.triangles.as_flattened());
        Ok(())
    })
}

/// Copies each vertex's provenance. Each output may be NULL to skip it; otherwise, with
/// `n = cagecast_cage_vertex_count(cage)`, each holds its capacity in elements:
/// - `out_joints[i]` (`joints_capacity >= n`): the rig joint index the vertex's ray belongs to;
/// - `out_faces[i]` (`faces_capacity >= n`): the skin triangle it lies on (see
///   `cagecast_mesh_copy_triangles`);
/// - `out_barycentrics[3 i .. 3 i + 3]` (`barycentrics_capacity >= 3 n`): its weights of that
///   triangle's corners.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`cage` NULL);
/// `CAGECAST_BUFFER_TOO_SMALL` (any output short; then none is written). Ownership: borrows
/// `cage`; the outputs are the caller's. Aliasing: the outputs must not overlap. Thread
/// safety: thread-safe, except during a repair of the same cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_copy_sources(
    cage: *const cagecast_cage,
    out_joints: *mut u32,
    joints_capacity: usize,
    out_faces: *mut u32,
    faces_capacity: usize,
    out_barycentrics: *mut f64,
    barycentrics_capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let cage = &unsafe { handle(cage, "cage") }?.cage;
        let n = cage.origins.len();
        let joints = unsafe { optional_output(out_joints, joints_capacity, n, "out_joints") }?;
        let faces = unsafe { optional_output(out_faces, faces_capacity, n, "out_faces") }?;
        let weights = unsafe {
            optional_output(
                out_barycentrics,
                barycentrics_capacity,
                3 * n,
                "out_barycentrics",
            )
        }?;
        if let Some(joints) = joints {
            joints
                .iter_mut()
                .zip(&cage.origins)
                .for_each(|(o, v)| *o = v.joint as u32);
        }
        if let Some(faces) = faces {
            faces
                .iter_mut()
                .zip(&cage.origins)
                .for_each(|(o, v)| *o = v.face);
        }
        if let Some(weights) = weights {
            weights
                .chunks_exact_mut(3)
                .zip(&cage.origins)
                .for_each(|(o, v)| o.copy_from_slice(&v.barycentric));
        }
        Ok(())
    })
}

/// Writes the construction counts to `out_stats`, set up by `cagecast_cage_stats_init`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`cage` or `out_stats` NULL);
/// `CAGECAST_INVALID_ARGUMENT` (wrong `out_stats->struct_size`). Ownership: borrows `cage`;
/// `out_stats` is the caller's. Aliasing: none. Thread safety: thread-safe, except during a
/// repair of the same cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_get_stats(
    cage: *const cagecast_cage,
    out_stats: *mut cagecast_cage_stats,
) -> cagecast_status {
    boundary(|| {
        let cage = &unsafe { handle(cage, "cage") }?.cage;
        *unsafe { sized_output(out_stats, "out_stats") }? = cagecast_cage_stats {
            struct_size: cagecast_cage_stats::SIZE,
            vertex_count: cage.positions.len(),
            triangle_count: cage.triangles.len(),
            rays_cast: cage.stats.rays_cast,
            rays_replaced: cage.stats.rays_replaced,
            unresolved: cage.stats.unresolved,
            rays_through_cavities: cage.stats.rays_through_cavities,
        };
        Ok(())
    })
}
