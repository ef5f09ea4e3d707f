//! `cagecast_binding`: mean value coordinates of a point set with respect to a cage, and the
//! one-shot streaming map.

use super::{
    boundary, cage::cagecast_cage, cagecast_progress_fn, cagecast_status, free_handle, handle,
    mesh::read_points, new_handle, out_param, output, with_progress, CallResult,
};
use crate::mvc::{map_points, Binding};
use glam::DVec3;
use std::ffi::c_void;

/// Stored mean value weights (computed in f64, stored as f32: one row of cage-vertex weights
/// per point). Immutable once created; any number of threads may deform with it at once.
#[allow(non_camel_case_types)]
pub struct cagecast_binding {
    pub(crate) binding: Binding,
}

pub(crate) fn write_points(points: &[DVec3], out: *mut f64, capacity: usize) -> CallResult {
    let target = unsafe { output(out, capacity, points.len() * 3, "out_points") }?;
    for (chunk, p) in target.chunks_exact_mut(3).zip(points) {
        chunk.copy_from_slice(&p.to_array());
    }
    Ok(())
}

/// Binds `point_count` points (xyz triples) to `cage`: computes their mean value coordinates
/// (Ju, Schaefer and Warren 2005) in parallel. Points may lie outside the cage (weights stay
/// finite; some may be negative). Progress stage "bind", possibly from worker threads.
/// Memory: 4 * point_count * cage vertex count bytes (weights are stored as f32).
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`cage` or `out_binding` NULL, or
/// `points` NULL with a non-zero count); `CAGECAST_EMPTY_POINTS`; `CAGECAST_NON_FINITE_POINT`;
/// `CAGECAST_WEIGHTS_UNDEFINED` (a point too far from the cage for f64); `CAGECAST_CANCELLED`.
/// Ownership: the caller owns the new binding (`*out_binding`, written only on success) and
/// frees it with `cagecast_binding_free`; it keeps no reference to `cage` or `points`.
/// Aliasing: none (inputs are read-only). Thread safety: thread-safe, except during a repair
/// of the same cage.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_create(
    cage: *const cagecast_cage,
    points: *const f64,
    point_count: usize,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_binding: *mut *mut cagecast_binding,
) -> cagecast_status {
    boundary(|| {
        let cage = &unsafe { handle(cage, "cage") }?.cage;
        let points = unsafe { read_points(points, point_count, "points") }?;
        let out = unsafe { out_param(out_binding, "out_binding") }?;
        let binding = with_progress(progress, user_data, |p| {
            Binding::new(&cage.positions, &cage.triangles, &points, p)
        })?;
        *out = new_handle(cagecast_binding { binding });
        Ok(())
    })
}

/// Frees a binding.
///
/// Statuses: none (cannot fail). Ownership: takes back a binding from
/// `cagecast_binding_create`; NULL is accepted and ignored. Aliasing: none. Thread safety: no
/// other call may use the binding during or after this one.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_free(binding: *mut cagecast_binding) {
    unsafe { free_handle(binding) }
}

/// Number of bound points (0 for NULL).
///
/// Statuses: none (cannot fail). Ownership: borrows `binding` for the call. Aliasing: none.
/// Thread safety: thread-safe.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_point_count(binding: *const cagecast_binding) -> usize {
    unsafe { binding.as_ref() }.map_or(0, |b| b.binding.point_count())
}

/// Moves the bound points with `target_cage`, which must have the bound cage's triangles.
/// `out_points` must hold 3 * point_count doubles (`capacity` in elements); written only on
/// success.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`binding`, `target_cage` or
/// `out_points` NULL); `CAGECAST_CONNECTIVITY_MISMATCH` (other vertex count or triangles);
/// `CAGECAST_BUFFER_TOO_SMALL`. Ownership: borrows the handles for the call; `out_points` is
/// the caller's. Aliasing: none. Thread safety: thread-safe, except during a repair of
/// `target_cage`.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_deform(
    binding: *const cagecast_binding,
    target_cage: *const cagecast_cage,
    out_points: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let binding = &unsafe { handle(binding, "binding") }?.binding;
        let cage = &unsafe { handle(target_cage, "target_cage") }?.cage;
        let mut moved = vec![DVec3::ZERO; binding.point_count()];
        binding.deform_with_triangles(&cage.positions, &cage.triangles, &mut moved)?;
        write_points(&moved, out_points, capacity)
    })
}

/// Moves the bound points with raw cage positions (`cage_vertex_count` xyz triples, the bound
/// cage's vertex order), e.g. a cage animated in the host. `out_points` as in
/// `cagecast_binding_deform`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`binding` or `out_points` NULL, or
/// `cage_positions` NULL with a non-zero count); `CAGECAST_CONNECTIVITY_MISMATCH` (the count
/// differs from the bound cage's); `CAGECAST_MALFORMED_CAGE` (a NaN or infinite position);
/// `CAGECAST_BUFFER_TOO_SMALL`. Ownership: borrows everything for the call. Aliasing:
/// `out_points` must not overlap `cage_positions`. Thread safety: thread-safe.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_deform_positions(
    binding: *const cagecast_binding,
    cage_positions: *const f64,
    cage_vertex_count: usize,
    out_points: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let binding = &unsafe { handle(binding, "binding") }?.binding;
        let positions =
            unsafe { read_points(cage_positions, cage_vertex_count, "cage_positions") }?;
        let mut moved = vec![DVec3::ZERO; binding.point_count()];
        binding.deform(&positions, &mut moved)?;
        write_points(&moved, out_points, capacity)
    })
}

/// One-shot map of `point_count` points from `template_cage` into `target_cage` (same
/// triangles) without storing weights: memory stays small for any number of points. The
/// result equals bind + deform bit for bit. Progress stage "map". `out_points` holds
/// `capacity` doubles, at least 3 * point_count.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (a cage or `out_points` NULL, or `points`
/// NULL with a non-zero count); `CAGECAST_BUFFER_TOO_SMALL`; `CAGECAST_CONNECTIVITY_MISMATCH`;
/// `CAGECAST_EMPTY_POINTS`; `CAGECAST_NON_FINITE_POINT`; `CAGECAST_WEIGHTS_UNDEFINED`;
/// `CAGECAST_CANCELLED`. Ownership: borrows everything for the call. Aliasing: `out_points`
/// may be `points` (the points are copied first). Thread safety: thread-safe, except during a
/// repair of either cage.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_map_points(
    template_cage: *const cagecast_cage,
    target_cage: *const cagecast_cage,
    points: *const f64,
    point_count: usize,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_points: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let template = &unsafe { handle(template_cage, "template_cage") }?.cage;
        let target = &unsafe { handle(target_cage, "target_cage") }?.cage;
        let points = unsafe { read_points(points, point_count, "points") }?;
        unsafe { output(out_points, capacity, point_count * 3, "out_points") }?;
        crate::retarget::check_same_connectivity(template, target)?;
        let mapped = with_progress(progress, user_data, |p| {
            map_points(
                &template.positions,
                &template.triangles,
                &target.positions,
                &points,
                p,
            )
        })?;
        write_points(&mapped, out_points, capacity)
    })
}
