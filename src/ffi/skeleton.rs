//! `cagecast_skeleton`: a validated rest skeleton (joint positions, parents, names).

use super::{
    boundary, cagecast_status, failure, free_handle, handle, input, mesh::read_points, new_handle,
    out_param, output,
};
use crate::skeleton::Skeleton;
use std::ffi::{c_char, CStr};

/// An immutable, validated joint hierarchy. Thread-safe to read from any number of threads.
#[allow(non_camel_case_types)]
pub struct cagecast_skeleton {
    pub(crate) skeleton: Skeleton,
}

/// Creates a skeleton.
///
/// - `positions`: `joint_count` xyz triples, the joints' rest positions (copied).
/// - `parents`: `joint_count` parent indices, -1 for the single root.
/// - `names`: NULL, or `joint_count` NUL-terminated UTF-8 names (copied); used in messages and
///   by `cagecast_skeleton_find_joint`. Without names joints are called "joint <index>".
/// - `out_skeleton`: receives the skeleton. Untouched on failure.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`out_skeleton` NULL, an array NULL with
/// a non-zero count, or a NULL name); `CAGECAST_INVALID_ARGUMENT` (a count too large to
/// address); `CAGECAST_MALFORMED_SKELETON` (no joints, non-finite positions);
/// `CAGECAST_PARENT_OUT_OF_RANGE`; `CAGECAST_SKELETON_CYCLE`; `CAGECAST_ROOT_COUNT`.
/// Ownership: the arrays and names are copied; the caller owns the new skeleton and frees it
/// with `cagecast_skeleton_free`. Aliasing: none (inputs are read-only). Thread safety:
/// thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_skeleton_create(
    positions: *const f64,
    parents: *const i32,
    joint_count: usize,
    names: *const *const c_char,
    out_skeleton: *mut *mut cagecast_skeleton,
) -> cagecast_status {
    boundary(|| {
        let out = unsafe { out_param(out_skeleton, "out_skeleton") }?;
        let points = unsafe { read_points(positions, joint_count, "positions") }?;
        let parents: Vec<i64> = unsafe { input(parents, joint_count, "parents") }?
            .iter()
            .map(|&p| p as i64)
            .collect();
        let names = if names.is_null() {
            Vec::new()
        } else {
            unsafe { read_names(names, joint_count) }?
        };
        let skeleton = Skeleton::new(&points, &parents, names)?;
        *out = new_handle(cagecast_skeleton { skeleton });
        Ok(())
    })
}

unsafe fn read_names(
    names: *const *const c_char,
    count: usize,
) -> Result<Vec<String>, Box<super::Failure>> {
    let pointers = unsafe { input(names, count, "names") }?;
    pointers
        .iter()
        .enumerate()
        .map(|(j, &p)| {
            if p.is_null() {
                return Err(failure(
                    cagecast_status::CAGECAST_NULL_ARGUMENT,
                    format!("names[{j}] is NULL"),
                ));
            }
            // SAFETY: the caller promises NUL-terminated strings.
            Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
        })
        .collect()
}

/// Frees a skeleton.
///
/// Statuses: none (cannot fail). Ownership: takes back a skeleton from
/// `cagecast_skeleton_create`; NULL is accepted and ignored. Aliasing: none. Thread safety: no
/// other call may use the skeleton during or after this one.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_skeleton_free(skeleton: *mut cagecast_skeleton) {
    unsafe { free_handle(skeleton) }
}

/// Number of joints (0 for NULL).
///
/// Statuses: none (cannot fail). Ownership: borrows `skeleton` for the call. Aliasing: none.
/// Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_skeleton_joint_count(
    skeleton: *const cagecast_skeleton,
) -> usize {
    unsafe { skeleton.as_ref() }.map_or(0, |s| s.skeleton.len())
}

/// Writes the index of the joint called exactly `name` (NUL-terminated UTF-8) to `out_index`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`skeleton`, `name` or `out_index`
/// NULL); `CAGECAST_JOINT_NOT_FOUND` (no joint has that name; the message names it).
/// Ownership: borrows `skeleton` and `name` for the call; `out_index` is the caller's,
/// written only on success. Aliasing: none. Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_skeleton_find_joint(
    skeleton: *const cagecast_skeleton,
    name: *const c_char,
    out_index: *mut u32,
) -> cagecast_status {
    boundary(|| {
        let skeleton = &unsafe { handle(skeleton, "skeleton") }?.skeleton;
        if name.is_null() {
            return Err(failure(
                cagecast_status::CAGECAST_NULL_ARGUMENT,
                "name is NULL",
            ));
        }
        // SAFETY: the caller promises a NUL-terminated string.
        let name = unsafe { CStr::from_ptr(name) }.to_string_lossy();
        let out = unsafe { out_param(out_index, "out_index") }?;
        let index = skeleton.find(&name).ok_or_else(|| {
            failure(
                cagecast_status::CAGECAST_JOINT_NOT_FOUND,
                format!("the skeleton has no joint called '{name}'"),
            )
        })?;
        *out = index as u32;
        Ok(())
    })
}

/// Finds the end joints a humanoid cage is capped at: wrists, ankles and head, from the
/// names of the common conventions (MakeHuman, Mixamo, Unreal, CMU, Rigify) or else from the
/// rig's structure (the five extremities of the tree), as `--end-joints auto` does.
///
/// - `out_joints`: receives the joint indices (0-based), `capacity` elements; 5 suffice.
/// - `out_count`: receives how many were written.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`skeleton`, `out_joints` or
/// `out_count` NULL); `CAGECAST_BUFFER_TOO_SMALL` (`capacity` below the count found);
/// `CAGECAST_BAD_END_JOINTS` (neither names nor structure give five extremities; the
/// message lists the limb ends found). Ownership: borrows `skeleton`; the outputs are the
/// caller's, written only on success. Aliasing: `out_joints` and `out_count` must not
/// overlap. Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_skeleton_find_end_joints(
    skeleton: *const cagecast_skeleton,
    out_joints: *mut u32,
    capacity: usize,
    out_count: *mut usize,
) -> cagecast_status {
    boundary(|| {
        let skeleton = &unsafe { handle(skeleton, "skeleton") }?.skeleton;
        let found = crate::skeleton::end_joints::find_end_joints(skeleton)
            .map_err(|e| failure(cagecast_status::CAGECAST_BAD_END_JOINTS, e.to_string()))?;
        let count = unsafe { out_param(out_count, "out_count") }?;
        let out = unsafe { output(out_joints, capacity, found.joints.len(), "out_joints") }?;
        for (slot, &joint) in out.iter_mut().zip(&found.joints) {
            *slot = joint as u32;
        }
        *count = found.joints.len();
        Ok(())
    })
}
