//! `cagecast_mesh_prepare` and `cagecast_prepare_report`: a character's skin as it was
//! exported (split seams, extra parts, holes, non-manifold edges, degenerate or flipped
//! faces) turned into a mesh the cage can be built on, with a report of every change.

use super::{
    boundary, cagecast_status, failure, free_handle, handle, input, mesh::cagecast_mesh,
    mesh::read_points, new_handle, out_param, output,
};
use crate::prepare::{prepare_skin, PrepareOptions, PrepareReport, SkinPolygons};
use std::ffi::c_char;

/// Preparation options. Fill with `cagecast_prepare_options_init` (which sets `struct_size`
/// and the defaults), then change what you need.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cagecast_prepare_options {
    /// `sizeof(struct cagecast_prepare_options)`, set by the init function.
    pub struct_size: u32,
    /// true: fix nothing; the mesh must pass the checks of `cagecast_mesh_create`. Default false.
    pub strict: bool,
    /// Most problems an error message lists, >= 1. Default 20.
    pub max_problems: u32,
    /// Vertices closer than this fraction of the bounding-box diagonal are welded; 0 ..= 0.01.
    /// Default 1e-6.
    pub weld_tolerance: f64,
    /// `inside_point_count` xyz triples the body must enclose: the cage skeleton's joint
    /// positions. Pieces that enclose none (eyeballs, eyelashes) are set aside. NULL with a
    /// count of 0: the piece with the largest enclosed volume is the body. Default NULL, 0.
    pub inside_points: *const f64,
    pub inside_point_count: usize,
}

/// Counts of what preparation changed.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cagecast_prepare_counts {
    /// `sizeof(struct cagecast_prepare_counts)`: set it before calling
    /// `cagecast_prepare_report_counts`.
    pub struct_size: u32,
    /// true when the strict checks ran instead of preparation.
    pub strict: bool,
    /// true when every face was reversed at the end because the surface pointed inward.
    pub turned_outward: bool,
    pub input_vertices: usize,
    pub input_faces: usize,
    /// Vertices of the prepared mesh (cap centres included).
    pub prepared_vertices: usize,
    /// Input vertices welded into another one.
    pub welded_vertices: usize,
    /// Input faces dropped as degenerate.
    pub degenerate_faces: usize,
    /// Edges shared by more than two faces, split into manifold sheets.
    pub non_manifold_edges: usize,
    /// Input vertices copied because several fans met at them.
    pub split_vertices: usize,
    /// Input faces flipped to agree with their neighbours.
    pub flipped_faces: usize,
    /// Pieces set aside (they do not enclose the inside points).
    pub set_aside_parts: usize,
    /// Holes closed with caps that exist only inside cagecast.
    pub holes_closed: usize,
    /// Prepared polygons from this index on are caps (triangles; see
    /// `cagecast_mesh_copy_triangle_polygons`).
    pub first_cap_polygon: usize,
}

/// What `cagecast_mesh_prepare` changed. Immutable; thread-safe to read from any thread.
#[allow(non_camel_case_types)]
pub struct cagecast_prepare_report {
    report: PrepareReport,
}

/// Sets `options` to the defaults and `options->struct_size` to its size.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT (`options` NULL). Ownership: `options` is
/// the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// `options` is NULL or points to writable memory for one `cagecast_prepare_options`.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_options_init(
    options: *mut cagecast_prepare_options,
) -> cagecast_status {
    boundary(|| {
        let out = unsafe { out_param(options, "options") }?;
        let d = PrepareOptions::default();
        *out = cagecast_prepare_options {
            struct_size: std::mem::size_of::<cagecast_prepare_options>() as u32,
            strict: d.strict,
            max_problems: d.max_problems as u32,
            weld_tolerance: d.weld_tolerance,
            inside_points: std::ptr::null(),
            inside_point_count: 0,
        };
        Ok(())
    })
}

/// Prepares a skin given as polygons (as for `cagecast_mesh_create`): welds coinciding
/// vertices, drops degenerate faces, splits non-manifold edges and vertices, orients faces
/// consistently and outward, sets aside pieces that do not enclose `options->inside_points`,
/// and closes holes with caps (which exist only in the prepared mesh).
///
/// - `positions`, `face_counts`, `face_indices`: as for `cagecast_mesh_create`; copied.
/// - `options`: NULL for the defaults, else filled by `cagecast_prepare_options_init`;
///   borrowed for the call (and `options->inside_points` with it).
/// - `out_mesh`: receives the prepared mesh; the caller frees it with `cagecast_mesh_free`.
/// - `out_report`: receives the report; the caller frees it with
///   `cagecast_prepare_report_free`. Both are written only on success.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT; CAGECAST_INVALID_ARGUMENT (wrong
/// `struct_size`, tolerance or max_problems out of range); CAGECAST_MALFORMED_MESH,
/// CAGECAST_INDEX_OUT_OF_RANGE, CAGECAST_NON_FINITE_VERTEX (every such problem is listed in
/// the message, up to max_problems); CAGECAST_NO_BODY (no piece encloses the inside points);
/// CAGECAST_SEVERAL_BODIES (several pieces each enclose some); CAGECAST_HOLE_NOT_CLOSABLE (a
/// cap would cross the skin, or two holes meet at a vertex); CAGECAST_NON_ORIENTABLE_SURFACE;
/// CAGECAST_NON_MANIFOLD_EDGE (an edge the split could not resolve); CAGECAST_INTERNAL_ERROR.
/// With `strict`, the statuses of `cagecast_mesh_create`. Indices in messages are 0-based.
/// Ownership: the inputs are copied; the caller owns `*out_mesh` and `*out_report` (see
/// above). Aliasing: the input arrays may overlap each other; the outputs must not alias them.
/// Thread safety: thread-safe; the inputs may be shared with other readers.
///
/// # Safety
/// Each array holds the number of elements its count gives; `options` is NULL or an
/// initialised `cagecast_prepare_options`; the out-pointers are writable.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_prepare(
    positions: *const f64,
    vertex_count: usize,
    face_counts: *const u32,
    face_count: usize,
    face_indices: *const u32,
    index_count: usize,
    options: *const cagecast_prepare_options,
    out_mesh: *mut *mut cagecast_mesh,
    out_report: *mut *mut cagecast_prepare_report,
) -> cagecast_status {
    boundary(|| {
        let out_mesh = unsafe { out_param(out_mesh, "out_mesh") }?;
        let out_report = unsafe { out_param(out_report, "out_report") }?;
        let options = match unsafe { options.as_ref() } {
            Some(o) => *o,
            None => {
                let mut o = std::mem::MaybeUninit::<cagecast_prepare_options>::uninit();
                unsafe { cagecast_prepare_options_init(o.as_mut_ptr()) };
                unsafe { o.assume_init() }
            }
        };
        if options.struct_size as usize != std::mem::size_of::<cagecast_prepare_options>() {
            return Err(failure(
                cagecast_status::CAGECAST_INVALID_ARGUMENT,
                format!(
                    "options->struct_size is {}, but this library's cagecast_prepare_options has {} bytes; fill it with cagecast_prepare_options_init",
                    options.struct_size,
                    std::mem::size_of::<cagecast_prepare_options>()
                ),
            ));
        }
        let points = unsafe { read_points(positions, vertex_count, "positions") }?;
        let counts = unsafe { input(face_counts, face_count, "face_counts") }?;
        let indices = unsafe { input(face_indices, index_count, "face_indices") }?;
        let inside = unsafe {
            read_points(
                options.inside_points,
                options.inside_point_count,
                "options->inside_points",
            )
        }?;
        let skin = SkinPolygons {
            positions: &points,
            face_counts: counts,
            face_indices: indices,
            groups: &[],
        };
        let prepared = prepare_skin(
            skin,
            &inside,
            &PrepareOptions {
                weld_tolerance: options.weld_tolerance,
                strict: options.strict,
                max_problems: options.max_problems as usize,
            },
        )?;
        *out_mesh = new_handle(cagecast_mesh {
            mesh: prepared.mesh,
            sphere: std::sync::OnceLock::new(),
        });
        *out_report = new_handle(cagecast_prepare_report {
            report: prepared.report,
        });
        Ok(())
    })
}

/// Frees a report. NULL is accepted and ignored.
///
/// Statuses: none (cannot fail). Ownership: takes back a report from
/// `cagecast_mesh_prepare`. Aliasing: the report must not be used afterwards. Thread safety:
/// no other thread may be using the report.
///
/// # Safety
/// `report` is NULL or a report from `cagecast_mesh_prepare` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_report_free(report: *mut cagecast_prepare_report) {
    unsafe { free_handle(report) }
}

/// Writes the report's counts into `counts`, whose `struct_size` the caller sets to
/// `sizeof(struct cagecast_prepare_counts)`.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT; CAGECAST_INVALID_ARGUMENT (wrong
/// `struct_size`; `counts` is then untouched). Ownership: `report` is borrowed; `counts` is
/// the caller's. Aliasing: none. Thread safety: thread-safe (the report is immutable).
///
/// # Safety
/// `report` is NULL or a live report; `counts` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_report_counts(
    report: *const cagecast_prepare_report,
    counts: *mut cagecast_prepare_counts,
) -> cagecast_status {
    boundary(|| {
        let r = &unsafe { handle(report, "report") }?.report;
        let out = unsafe { out_param(counts, "counts") }?;
        let size = std::mem::size_of::<cagecast_prepare_counts>();
        if out.struct_size as usize != size {
            return Err(failure(
                cagecast_status::CAGECAST_INVALID_ARGUMENT,
                format!(
                    "counts->struct_size is {}, but this library's cagecast_prepare_counts has {size} bytes",
                    out.struct_size
                ),
            ));
        }
        *out = cagecast_prepare_counts {
            struct_size: size as u32,
            strict: r.strict,
            turned_outward: r.turned_outward,
            input_vertices: r.input_vertices,
            input_faces: r.input_faces,
            prepared_vertices: r.vertex_source.len(),
            welded_vertices: r.welded_vertices.count,
            degenerate_faces: r.degenerate_faces.count,
            non_manifold_edges: r.non_manifold_edges.count,
            split_vertices: r.split_vertices.count,
            flipped_faces: r.flipped_faces.count,
            set_aside_parts: r.set_aside.len(),
            holes_closed: r.holes_closed.len(),
            first_cap_polygon: r.first_cap_polygon,
        };
        Ok(())
    })
}

/// Copies, for every vertex of the prepared mesh, the input vertex it stands for (0-based;
/// UINT32_MAX for the centre of a cap). `out` must hold `prepared_vertices` elements
/// (`capacity`, counted in elements), else nothing is written.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT; CAGECAST_BUFFER_TOO_SMALL. Ownership:
/// `report` is borrowed; `out` is the caller's. Aliasing: none. Thread safety: thread-safe.
///
/// # Safety
/// `report` is NULL or a live report; `out` holds `capacity` elements.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_report_copy_vertex_source(
    report: *const cagecast_prepare_report,
    out: *mut u32,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let r = &unsafe { handle(report, "report") }?.report;
        let slice = unsafe { output(out, capacity, r.vertex_source.len(), "out") }?;
        slice.copy_from_slice(&r.vertex_source);
        Ok(())
    })
}

/// Copies, for every input vertex, the prepared vertex it became (0-based; UINT32_MAX when
/// it is in a set-aside part, only in dropped faces, or in no face). `out` must hold
/// `input_vertices` elements, else nothing is written.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT; CAGECAST_BUFFER_TOO_SMALL. Ownership:
/// `report` is borrowed; `out` is the caller's. Aliasing: none. Thread safety: thread-safe.
///
/// # Safety
/// `report` is NULL or a live report; `out` holds `capacity` elements.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_report_copy_vertex_target(
    report: *const cagecast_prepare_report,
    out: *mut u32,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let r = &unsafe { handle(report, "report") }?.report;
        let slice = unsafe { output(out, capacity, r.vertex_target.len(), "out") }?;
        slice.copy_from_slice(&r.vertex_target);
        Ok(())
    })
}

/// Length in bytes (without the NUL) of the name of set-aside part `part`; 0 for a NULL
/// report or a part out of range.
///
/// Statuses: none (returns a length). Ownership: `report` is borrowed. Aliasing: none.
/// Thread safety: thread-safe.
///
/// # Safety
/// `report` is NULL or a live report.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_report_set_aside_name_length(
    report: *const cagecast_prepare_report,
    part: usize,
) -> usize {
    unsafe { report.as_ref() }
        .and_then(|r| r.report.set_aside.get(part))
        .map_or(0, |p| p.name.len())
}

/// Describes set-aside part `part` (0 ..< `set_aside_parts`): its face count and an example
/// input face (0-based) go to `out_faces` and `out_example_face`, its name (the faces' range,
/// e.g. "faces 13378..=13701", as the C call has no group names) as a NUL-terminated string
/// into `name`, which holds `name_capacity` chars (at least
/// `cagecast_prepare_report_set_aside_name_length` + 1). Outputs are written only on
/// success.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT; CAGECAST_INVALID_ARGUMENT (`part` out of
/// range); CAGECAST_BUFFER_TOO_SMALL (`name` too small). Ownership: `report` is borrowed; the
/// outputs are the caller's. Aliasing: the outputs must not overlap. Thread safety:
/// thread-safe.
///
/// # Safety
/// `report` is NULL or a live report; each output is NULL or writable; `name` holds
/// `name_capacity` chars.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_report_set_aside_part(
    report: *const cagecast_prepare_report,
    part: usize,
    out_faces: *mut usize,
    out_example_face: *mut u32,
    name: *mut c_char,
    name_capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let r = &unsafe { handle(report, "report") }?.report;
        let faces = unsafe { out_param(out_faces, "out_faces") }?;
        let example = unsafe { out_param(out_example_face, "out_example_face") }?;
        let Some(p) = r.set_aside.get(part) else {
            return Err(failure(
                cagecast_status::CAGECAST_INVALID_ARGUMENT,
                format!(
                    "part {part} is out of range; the report has {} set-aside parts",
                    r.set_aside.len()
                ),
            ));
        };
        let bytes = p.name.as_bytes();
        let text = unsafe { output(name, name_capacity, bytes.len() + 1, "name") }?;
        text.iter_mut()
            .zip(bytes.iter().chain(std::iter::once(&0)))
            .for_each(|(t, &b)| *t = b as c_char);
        *faces = p.faces;
        *example = p.example_face;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::obj::{read_obj, PolygonMesh};
    use std::ptr;

    fn production(name: &str) -> PolygonMesh {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/production")
            .join(name);
        read_obj(&path).unwrap()
    }

    /// Calls `cagecast_mesh_prepare`; the outputs stay NULL on failure.
    fn prepare(
        p: &PolygonMesh,
        options: Option<&cagecast_prepare_options>,
    ) -> (
        cagecast_status,
        *mut cagecast_mesh,
        *mut cagecast_prepare_report,
    ) {
        let flat: Vec<f64> = p.positions.iter().flat_map(|v| v.to_array()).collect();
        let (mut mesh, mut report) = (ptr::null_mut(), ptr::null_mut());
        let status = unsafe {
            cagecast_mesh_prepare(
                flat.as_ptr(),
                p.positions.len(),
                p.face_counts.as_ptr(),
                p.face_counts.len(),
                p.face_indices.as_ptr(),
                p.face_indices.len(),
                options.map_or(ptr::null(), |o| o as *const _),
                &mut mesh,
                &mut report,
            )
        };
        (status, mesh, report)
    }

    fn counts(report: *const cagecast_prepare_report) -> cagecast_prepare_counts {
        let mut counts = std::mem::MaybeUninit::<cagecast_prepare_counts>::zeroed();
        unsafe {
            (*counts.as_mut_ptr()).struct_size =
                std::mem::size_of::<cagecast_prepare_counts>() as u32
        };
        let status = unsafe { cagecast_prepare_report_counts(report, counts.as_mut_ptr()) };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        unsafe { counts.assume_init() }
    }

    #[test]
    fn seams_are_welded_and_the_vertex_map_is_readable() {
        let p = production("template_seams.obj");
        let (status, mesh, report) = prepare(&p, None);
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        let c = counts(report);
        assert_eq!(
            (c.welded_vertices, c.prepared_vertices, c.input_vertices),
            (227, 13_380, 13_607)
        );
        let mut target = vec![0u32; c.input_vertices];
        let status = unsafe {
            cagecast_prepare_report_copy_vertex_target(
                report,
                target.as_mut_ptr(),
                target.len() - 1,
            )
        };
        assert_eq!(status, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
        assert!(target.iter().all(|&t| t == 0), "nothing written on failure");
        let status = unsafe {
            cagecast_prepare_report_copy_vertex_target(report, target.as_mut_ptr(), target.len())
        };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        assert!(target.iter().all(|&t| t < 13_380));
        assert_eq!(target[..13_380], (0..13_380).collect::<Vec<u32>>()[..]);
        let mut source = vec![0u32; c.prepared_vertices];
        let status = unsafe {
            cagecast_prepare_report_copy_vertex_source(report, source.as_mut_ptr(), source.len())
        };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        unsafe {
            cagecast_prepare_report_free(report);
            super::super::cagecast_mesh_free(mesh);
        }
    }

    #[test]
    fn set_aside_parts_are_described() {
        let p = production("template_eyes.obj");
        let (status, mesh, report) = prepare(&p, None);
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        let c = counts(report);
        assert_eq!(c.set_aside_parts, 4);
        let length = unsafe { cagecast_prepare_report_set_aside_name_length(report, 0) };
        let mut name = vec![1 as c_char; length + 1];
        let (mut faces, mut example) = (0usize, 0u32);
        let short = unsafe {
            cagecast_prepare_report_set_aside_part(
                report,
                0,
                &mut faces,
                &mut example,
                name.as_mut_ptr(),
                length,
            )
        };
        assert_eq!(short, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
        assert_eq!(faces, 0);
        let status = unsafe {
            cagecast_prepare_report_set_aside_part(
                report,
                0,
                &mut faces,
                &mut example,
                name.as_mut_ptr(),
                name.len(),
            )
        };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        let text = unsafe { std::ffi::CStr::from_ptr(name.as_ptr()) }
            .to_str()
            .unwrap();
        assert!(text.starts_with("faces 13378"), "{text}");
        assert!(faces > 0 && example == 13_378);
        let out_of_range = unsafe {
            cagecast_prepare_report_set_aside_part(
                report,
                4,
                &mut faces,
                &mut example,
                name.as_mut_ptr(),
                name.len(),
            )
        };
        assert_eq!(out_of_range, cagecast_status::CAGECAST_INVALID_ARGUMENT);
        unsafe {
            cagecast_prepare_report_free(report);
            super::super::cagecast_mesh_free(mesh);
        }
    }

    #[test]
    fn strict_options_and_bad_sizes_refuse_and_write_nothing() {
        let p = production("template_holes.obj");
        let mut options = std::mem::MaybeUninit::<cagecast_prepare_options>::uninit();
        assert_eq!(
            unsafe { cagecast_prepare_options_init(options.as_mut_ptr()) },
            cagecast_status::CAGECAST_OK
        );
        let mut options = unsafe { options.assume_init() };
        options.strict = true;
        let (status, mesh, report) = prepare(&p, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_OPEN_SURFACE);
        assert!(mesh.is_null() && report.is_null());
        options.strict = false;
        options.struct_size -= 8;
        let (status, mesh, report) = prepare(&p, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
        assert!(mesh.is_null() && report.is_null());
        options.struct_size += 8;
        let far = [1e3f64; 3];
        options.inside_points = far.as_ptr();
        options.inside_point_count = 1;
        let eyes = production("template_eyes.obj");
        let (status, mesh, _) = prepare(&eyes, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_NO_BODY);
        assert!(mesh.is_null());
    }
}
