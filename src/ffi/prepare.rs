//! `cagecast_mesh_prepare` and `cagecast_prepare_report`: a character's skin as it was
//! exported (split seams, extra parts, holes, non-manifold edges, degenerate or flipped
//! faces) turned into a mesh the cage can be built on, with a report of every change.

use super::envelope::{cagecast_envelope_report, envelope_failure, report_of};
use super::{
    boundary, cagecast_status, failure, free_handle, handle, input, mesh::cagecast_mesh,
    mesh::read_points, new_handle, out_param, output, Extensible, Failure,
};
use crate::envelope::{build_envelope, EnvelopeOptions, EnvelopeReport};
use crate::mesh::Mesh;
use crate::prepare::{prepare_skin, PrepareOptions, PrepareReport, SkinPolygons};
use glam::DVec3;
use std::ffi::c_char;

/// When `cagecast_mesh_prepare` builds the genus-0 envelope of the skin's parts (see
/// `cagecast_envelope_build`) instead of preparing the skin itself; the codes of
/// `cagecast_prepare_options::envelope`, as the CLI's `--envelope off|auto|on`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum cagecast_envelope_mode {
    /// Never: a skin preparation cannot make one closed surface is an error; a closed skin
    /// with handles (genus > 0) is returned as it is, and its cages are repaired in 3D.
    CAGECAST_ENVELOPE_OFF = 0,
    /// When preparation fails or leaves a surface of genus above 0 (never with `strict`).
    CAGECAST_ENVELOPE_AUTO = 1,
    /// Always.
    CAGECAST_ENVELOPE_ON = 2,
}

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
    /// Added in ABI 1.1 (a caller built against 1.0 passes the smaller `struct_size` and gets
    /// the defaults below). A `cagecast_envelope_mode` code. Default
    /// `CAGECAST_ENVELOPE_OFF` (preparation only, as in 1.0).
    pub envelope: u32,
    /// Added in ABI 1.1. Envelope resolution: voxels along the largest extent of
    /// `inside_points` (the parts' own extent without them); at least 8. Default 160.
    pub envelope_voxels_per_height: f64,
}

/// `struct_size` of `cagecast_prepare_options` in ABI 1.0, before the envelope fields.
const OPTIONS_SIZE_1_0: usize = std::mem::offset_of!(cagecast_prepare_options, envelope);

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
    /// How the envelope was built, when the mesh is one.
    envelope: Option<EnvelopeReport>,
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
            envelope: cagecast_envelope_mode::CAGECAST_ENVELOPE_OFF as u32,
            envelope_voxels_per_height: EnvelopeOptions::default().voxels_per_height,
        };
        Ok(())
    })
}

/// The caller's options: the defaults, overwritten by the first `struct_size` bytes of
/// `options` (this library's size, or the 1.0 size without the envelope fields).
unsafe fn read_options(
    options: *const cagecast_prepare_options,
) -> Result<cagecast_prepare_options, Box<Failure>> {
    let mut read = std::mem::MaybeUninit::<cagecast_prepare_options>::uninit();
    unsafe { cagecast_prepare_options_init(read.as_mut_ptr()) };
    let mut read = unsafe { read.assume_init() };
    if options.is_null() {
        return Ok(read);
    }
    let full = std::mem::size_of::<cagecast_prepare_options>();
    // SAFETY: not NULL, and every size of the struct starts with the u32 `struct_size`.
    let size = unsafe { options.cast::<u32>().read_unaligned() } as usize;
    if size != full && size != OPTIONS_SIZE_1_0 {
        return Err(failure(
            cagecast_status::CAGECAST_INVALID_ARGUMENT,
            format!(
                "options->struct_size is {size}, but this library's cagecast_prepare_options has {full} bytes (or {OPTIONS_SIZE_1_0} from ABI 1.0); fill it with cagecast_prepare_options_init"
            ),
        ));
    }
    // SAFETY: the caller's struct holds `size` bytes, which are at most ours.
    unsafe {
        std::ptr::copy_nonoverlapping(
            options.cast::<u8>(),
            (&mut read as *mut cagecast_prepare_options).cast::<u8>(),
            size,
        )
    };
    read.struct_size = full as u32;
    Ok(read)
}

/// The envelope mode of `options`, `auto` turned `off` by `strict`.
fn envelope_mode(
    options: &cagecast_prepare_options,
) -> Result<cagecast_envelope_mode, Box<Failure>> {
    use cagecast_envelope_mode::*;
    let mode = match options.envelope {
        0 => CAGECAST_ENVELOPE_OFF,
        1 if options.strict => CAGECAST_ENVELOPE_OFF,
        1 => CAGECAST_ENVELOPE_AUTO,
        2 => CAGECAST_ENVELOPE_ON,
        other => {
            return Err(failure(
                cagecast_status::CAGECAST_INVALID_ARGUMENT,
                format!(
                "options->envelope is {other}, not a cagecast_envelope_mode (0 off, 1 auto, 2 on)"
            ),
            ))
        }
    };
    Ok(mode)
}

/// Fan triangles of the polygons, or `None` when the counts do not match the indices.
fn fan_triangles(face_counts: &[u32], face_indices: &[u32]) -> Option<Vec<[u32; 3]>> {
    let total: usize = face_counts.iter().map(|&c| c as usize).sum();
    if total != face_indices.len() || face_counts.iter().any(|&c| c < 3) {
        return None;
    }
    let mut triangles = Vec::with_capacity(total);
    let mut start = 0;
    for &count in face_counts {
        let corners = &face_indices[start..start + count as usize];
        start += count as usize;
        triangles.extend((1..corners.len() - 1).map(|i| [corners[0], corners[i], corners[i + 1]]));
    }
    Some(triangles)
}

/// The envelope of the polygons' parts as the prepared mesh, with a report that maps no
/// vertex (the envelope's vertices stand for none of the caller's).
fn envelope_of(
    points: &[DVec3],
    counts: &[u32],
    indices: &[u32],
    joints: &[DVec3],
    voxels_per_height: f64,
) -> Result<(Mesh, cagecast_prepare_report), Box<Failure>> {
    let Some(triangles) = fan_triangles(counts, indices) else {
        return Err(failure(
            cagecast_status::CAGECAST_MALFORMED_MESH,
            format!(
                "face_counts sum to {} corners (each at least 3) but face_indices has {}",
                counts.iter().map(|&c| c as u64).sum::<u64>(),
                indices.len()
            ),
        ));
    };
    let options = EnvelopeOptions { voxels_per_height };
    let envelope =
        build_envelope(points, &triangles, joints, &options).map_err(|e| envelope_failure(&e))?;
    let report = PrepareReport {
        input_vertices: points.len(),
        input_faces: counts.len(),
        vertex_source: vec![u32::MAX; envelope.mesh.positions().len()],
        vertex_target: vec![u32::MAX; points.len()],
        polygon_source: vec![u32::MAX; envelope.mesh.triangles().len()],
        first_cap_polygon: envelope.mesh.triangles().len(),
        ..PrepareReport::default()
    };
    let report = cagecast_prepare_report {
        report,
        envelope: Some(envelope.report),
    };
    Ok((envelope.mesh, report))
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
///
/// With `options->envelope` "on", or "auto" (see `cagecast_envelope_mode`) when
/// preparation fails or leaves a surface of genus above 0 (not with `strict`), the prepared
/// mesh is the genus-0 envelope of the polygons' parts (`cagecast_envelope_build`, at
/// `options->envelope_voxels_per_height` along the inside points' extent), and
/// `cagecast_prepare_report_envelope` says so. It adds the statuses of
/// `cagecast_envelope_build` (CAGECAST_EMPTY_SOUP, CAGECAST_SOUP_WITHOUT_VOLUME,
/// CAGECAST_ENVELOPE_NOTHING_INSIDE, CAGECAST_ENVELOPE_GRID_TOO_LARGE,
/// CAGECAST_ENVELOPE_FAILED, CAGECAST_INVALID_ARGUMENT for an unknown mode or a resolution
/// below 8); with `auto` after preparation failed, an envelope that fails too returns the
/// preparation's status, both reasons in the message.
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
        let options = unsafe { read_options(options) }?;
        let mode = envelope_mode(&options)?;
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
        let envelope = |why: Option<Box<Failure>>| {
            envelope_of(
                &points,
                counts,
                indices,
                &inside,
                options.envelope_voxels_per_height,
            )
            .map_err(|e| match why {
                // `auto` after preparation failed: its status and message name the
                // problem in the caller's terms.
                Some(mut problem) => {
                    problem.message = format!(
                        "{}; nor can an envelope be built: {}",
                        problem.message, e.message
                    );
                    problem
                }
                None => e,
            })
        };
        let (mesh, report) = if mode == cagecast_envelope_mode::CAGECAST_ENVELOPE_ON {
            envelope(None)?
        } else {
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
            );
            let auto = mode == cagecast_envelope_mode::CAGECAST_ENVELOPE_AUTO;
            match prepared {
                Ok(p) if !auto || p.mesh.genus() == 0 => (
                    p.mesh,
                    cagecast_prepare_report {
                        report: p.report,
                        envelope: None,
                    },
                ),
                Ok(_) => envelope(None)?,
                Err(e) if auto => envelope(Some(Box::new(Failure::from(e))))?,
                Err(e) => return Err(e.into()),
            }
        };
        *out_mesh = new_handle(cagecast_mesh {
            mesh,
            sphere: std::sync::OnceLock::new(),
        });
        *out_report = new_handle(report);
        Ok(())
    })
}

/// Whether the prepared mesh is the envelope of the skin's parts (`options->envelope`), and
/// if so how it was built: `*out_used` receives the answer; `out_envelope` (NULL, or
/// initialised by `cagecast_envelope_report_init`) receives the envelope's resolution,
/// distance to the parts and time when one was used, and zeros (with its size) otherwise.
/// When an envelope was used, the report's counts give the input sizes and
/// `prepared_vertices`, nothing else; the vertex maps hold UINT32_MAX everywhere.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT (`report` or `out_used` NULL);
/// CAGECAST_INVALID_ARGUMENT (a wrong `out_envelope->struct_size`; nothing is written).
/// Ownership: `report` is borrowed; the outputs are the caller's. Aliasing: the outputs must
/// not overlap. Thread safety: thread-safe (the report is immutable).
///
/// # Safety
/// `report` is NULL or a live report; `out_used` is NULL or writable; `out_envelope` is NULL
/// or initialised by `cagecast_envelope_report_init`.
#[no_mangle]
pub unsafe extern "C" fn cagecast_prepare_report_envelope(
    report: *const cagecast_prepare_report,
    out_used: *mut bool,
    out_envelope: *mut cagecast_envelope_report,
) -> cagecast_status {
    boundary(|| {
        let r = unsafe { handle(report, "report") }?;
        let used = unsafe { out_param(out_used, "out_used") }?;
        let slot = unsafe { super::sized_optional_output(out_envelope, "out_envelope") }?;
        if let Some(slot) = slot {
            *slot = r.envelope.as_ref().map_or(
                cagecast_envelope_report {
                    struct_size: cagecast_envelope_report::SIZE,
                    ..Default::default()
                },
                report_of,
            );
        }
        *used = r.envelope.is_some();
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
        prepare_raw(p, options.map_or(ptr::null(), |o| o as *const _))
    }

    /// [`prepare`] with options that may be smaller than this library's struct.
    fn prepare_raw(
        p: &PolygonMesh,
        options: *const cagecast_prepare_options,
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
                options,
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

    fn default_options() -> cagecast_prepare_options {
        let mut options = std::mem::MaybeUninit::<cagecast_prepare_options>::uninit();
        assert_eq!(
            unsafe { cagecast_prepare_options_init(options.as_mut_ptr()) },
            cagecast_status::CAGECAST_OK
        );
        unsafe { options.assume_init() }
    }

    /// The robot of boxes (`test_characters::robot`) as polygons, and its rig's joints.
    fn robot_polygons() -> (PolygonMesh, Vec<f64>) {
        let rig = crate::envelope::test_characters::sample_rig("template");
        let soup = crate::envelope::test_characters::robot(&rig);
        let polygons = PolygonMesh {
            positions: soup.positions,
            face_counts: vec![3; soup.triangles.len()],
            face_indices: soup.triangles.iter().flatten().copied().collect(),
            ..PolygonMesh::default()
        };
        let joints = rig.positions().iter().flat_map(|p| p.to_array()).collect();
        (polygons, joints)
    }

    fn envelope_used(report: *const cagecast_prepare_report) -> (bool, cagecast_envelope_report) {
        let mut envelope = cagecast_envelope_report::default();
        assert_eq!(
            unsafe { super::super::envelope::cagecast_envelope_report_init(&mut envelope) },
            cagecast_status::CAGECAST_OK
        );
        let mut used = false;
        let status = unsafe { cagecast_prepare_report_envelope(report, &mut used, &mut envelope) };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        (used, envelope)
    }

    #[test]
    fn a_caller_of_the_1_0_options_size_gets_preparation_only() {
        assert_eq!(OPTIONS_SIZE_1_0, 40);
        let p = production("template_seams.obj");
        let mut options = default_options();
        options.struct_size = OPTIONS_SIZE_1_0 as u32;
        options.envelope = cagecast_envelope_mode::CAGECAST_ENVELOPE_ON as u32;
        // Only the first 40 bytes exist, as for a caller built against the 1.0 header.
        let mut words = vec![0u64; OPTIONS_SIZE_1_0 / 8];
        unsafe {
            ptr::copy_nonoverlapping(
                (&options as *const cagecast_prepare_options).cast::<u8>(),
                words.as_mut_ptr().cast::<u8>(),
                OPTIONS_SIZE_1_0,
            )
        };
        let (status, mesh, report) = prepare_raw(&p, words.as_ptr().cast());
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        assert_eq!(counts(report).welded_vertices, 227);
        assert!(!envelope_used(report).0);
        unsafe {
            cagecast_prepare_report_free(report);
            super::super::cagecast_mesh_free(mesh);
        }
    }

    #[test]
    fn auto_builds_the_envelope_of_a_robot_that_preparation_refuses_and_off_refuses_it() {
        let (robot, joints) = robot_polygons();
        let mut options = default_options();
        options.inside_points = joints.as_ptr();
        options.inside_point_count = joints.len() / 3;
        options.envelope_voxels_per_height = 60.0;
        let (status, mesh, report) = prepare(&robot, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_SEVERAL_BODIES);
        assert!(mesh.is_null() && report.is_null());
        options.envelope = cagecast_envelope_mode::CAGECAST_ENVELOPE_AUTO as u32;
        let (status, mesh, report) = prepare(&robot, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        let (used, envelope) = envelope_used(report);
        assert!(used);
        let height = 17.0; // the sample rig's height, in its decimetres, roughly
        assert!((envelope.voxel_size - height / 60.0).abs() < 0.05 * height / 60.0);
        assert!(envelope.distance_max > 0.0 && envelope.distance_max < 2.0 * envelope.voxel_size);
        assert!(envelope.seconds > 0.0);
        let c = counts(report);
        assert_eq!(c.input_vertices, robot.positions.len());
        let prepared = unsafe { &*mesh }.mesh.positions().len();
        assert_eq!(c.prepared_vertices, prepared);
        assert_eq!(unsafe { &*mesh }.mesh.genus(), 0);
        unsafe {
            cagecast_prepare_report_free(report);
            super::super::cagecast_mesh_free(mesh);
        }
        options.strict = true;
        let (status, _, _) = prepare(&robot, Some(&options));
        assert_ne!(
            status,
            cagecast_status::CAGECAST_OK,
            "strict turns auto off"
        );
    }

    #[test]
    fn on_wraps_a_good_skin_too_and_unknown_modes_are_refused() {
        let skin = production("template_seams.obj");
        let mut options = default_options();
        options.envelope = cagecast_envelope_mode::CAGECAST_ENVELOPE_AUTO as u32;
        let (status, mesh, report) = prepare(&skin, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        assert!(
            !envelope_used(report).0,
            "auto keeps a skin preparation fixes"
        );
        unsafe {
            cagecast_prepare_report_free(report);
            super::super::cagecast_mesh_free(mesh);
        }
        options.envelope = cagecast_envelope_mode::CAGECAST_ENVELOPE_ON as u32;
        options.envelope_voxels_per_height = 40.0;
        let (status, mesh, report) = prepare(&skin, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        assert!(envelope_used(report).0);
        unsafe {
            cagecast_prepare_report_free(report);
            super::super::cagecast_mesh_free(mesh);
        }
        options.envelope = 7;
        let (status, mesh, _) = prepare(&skin, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
        assert!(mesh.is_null());
        options.envelope = cagecast_envelope_mode::CAGECAST_ENVELOPE_ON as u32;
        options.envelope_voxels_per_height = 2.0;
        let (status, _, _) = prepare(&skin, Some(&options));
        assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
    }
}
