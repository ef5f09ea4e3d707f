//! `cagecast_skeleton`: a validated rest skeleton (joint positions, parents, names).

use super::{
    boundary, cagecast_status, failure, free_handle, handle, input, mesh::read_points, new_handle,
    out_param,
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
/// - `out_skeleton`: receives the skeleton; the caller owns it and frees it with
///   `cagecast_skeleton_free`. Untouched on failure.
///
/// Fails on cycles, parents out of range, no or several roots, non-finite positions. Thread-safe.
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

/// Frees a skeleton. NULL is accepted and ignored.
#[no_mangle]
pub unsafe extern "C" fn cagecast_skeleton_free(skeleton: *mut cagecast_skeleton) {
    unsafe { free_handle(skeleton) }
}

/// Number of joints (0 for NULL).
#[no_mangle]
pub unsafe extern "C" fn cagecast_skeleton_joint_count(
    skeleton: *const cagecast_skeleton,
) -> usize {
    unsafe { skeleton.as_ref() }.map_or(0, |s| s.skeleton.len())
}

/// Writes the index of the joint called `name` to `out_index`; `CAGECAST_UNKNOWN_END_JOINT`
/// if there is none.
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
        let index = skeleton.find_all(&[&name])?[0];
        *unsafe { out_param(out_index, "out_index") }? = index as u32;
        Ok(())
    })
}
