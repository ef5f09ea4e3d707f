//! The C ABI called from Rust: handles, statuses, last-error messages, no output on failure.

#[path = "common/handles.rs"]
mod handles;
#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::ffi::*;
use sample_data::{character, END_JOINTS};
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;

fn last_error() -> String {
    unsafe { CStr::from_ptr(cagecast_last_error()) }
        .to_string_lossy()
        .into_owned()
}

struct Handles {
    skin: *mut cagecast_mesh,
    skeleton: *mut cagecast_skeleton,
    ends: Vec<u32>,
}

fn handles(name: &str) -> Handles {
    let (skin, rig) = character(name).unwrap();
    handles_of(&skin, &rig)
}

fn handles_of(skin: &cagecast::mesh::Mesh, rig: &cagecast::skeleton::Skeleton) -> Handles {
    let positions: Vec<f64> = skin.positions().iter().flat_map(|p| p.to_array()).collect();
    let indices: Vec<u32> = skin.triangles().iter().flatten().copied().collect();
    let counts = vec![3u32; skin.triangles().len()];
    let mut mesh = ptr::null_mut();
    let status = unsafe {
        cagecast_mesh_create(
            positions.as_ptr(),
            skin.positions().len(),
            counts.as_ptr(),
            counts.len(),
            indices.as_ptr(),
            indices.len(),
            &mut mesh,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    let joints: Vec<f64> = rig.positions().iter().flat_map(|p| p.to_array()).collect();
    let parents: Vec<i32> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i32))
        .collect();
    let names: Vec<CString> = (0..rig.len())
        .map(|j| CString::new(rig.name(j)).unwrap())
        .collect();
    let name_ptrs: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
    let mut skeleton = ptr::null_mut();
    let status = unsafe {
        cagecast_skeleton_create(
            joints.as_ptr(),
            parents.as_ptr(),
            rig.len(),
            name_ptrs.as_ptr(),
            &mut skeleton,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    let ends = END_JOINTS
        .iter()
        .map(|n| {
            let mut index = u32::MAX;
            let name = CString::new(*n).unwrap();
            assert_eq!(
                unsafe { cagecast_skeleton_find_joint(skeleton, name.as_ptr(), &mut index) },
                cagecast_status::CAGECAST_OK
            );
            index
        })
        .collect();
    Handles {
        skin: mesh,
        skeleton,
        ends,
    }
}

fn options() -> cagecast_cage_options {
    let mut options = std::mem::MaybeUninit::<cagecast_cage_options>::zeroed();
    let status = unsafe { cagecast_cage_options_init(options.as_mut_ptr()) };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    unsafe { options.assume_init() }
}

fn build(h: &Handles, density: (u32, u32, u32)) -> *mut cagecast_cage {
    let mut options = options();
    (options.cross_section, options.bone_sections, options.rings) = density;
    let mut cage = ptr::null_mut();
    let status = unsafe {
        cagecast_cage_build(
            h.skin,
            h.skeleton,
            h.ends.as_ptr(),
            h.ends.len(),
            &options,
            None,
            ptr::null_mut(),
            &mut cage,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    cage
}

fn free(h: Handles) {
    unsafe {
        cagecast_mesh_free(h.skin);
        cagecast_skeleton_free(h.skeleton);
    }
}

#[test]
fn bind_deform_and_map_agree_and_reject_other_connectivity() {
    let (template, target) = (handles("template"), handles("fat"));
    let (cage_t, cage_f) = (build(&template, (8, 4, 2)), build(&target, (8, 4, 2)));
    let other = build(&target, (8, 8, 4));
    // A column of points up the body's midline, from the thighs to the chest.
    let points: Vec<f64> = (0..300)
        .flat_map(|i| [0.0, -2.0 + 0.02 * i as f64, 0.05])
        .collect();
    let n = points.len() / 3;
    let mut binding = ptr::null_mut();
    assert_eq!(
        unsafe {
            cagecast_binding_create(
                cage_t,
                points.as_ptr(),
                n,
                None,
                ptr::null_mut(),
                &mut binding,
            )
        },
        cagecast_status::CAGECAST_OK
    );
    assert_eq!(unsafe { cagecast_binding_point_count(binding) }, n);
    let mut deformed = vec![0.0; 3 * n];
    assert_eq!(
        unsafe { cagecast_binding_deform(binding, cage_f, deformed.as_mut_ptr(), deformed.len()) },
        cagecast_status::CAGECAST_OK
    );
    let mut mapped = vec![0.0; 3 * n];
    let status = unsafe {
        cagecast_cage_map_points(
            cage_t,
            cage_f,
            points.as_ptr(),
            n,
            None,
            ptr::null_mut(),
            mapped.as_mut_ptr(),
            mapped.len(),
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    assert_eq!(
        deformed, mapped,
        "streaming map equals bind + deform bit for bit"
    );
    let mut untouched = vec![7.0; 3 * n];
    let status =
        unsafe { cagecast_binding_deform(binding, other, untouched.as_mut_ptr(), untouched.len()) };
    assert_eq!(status, cagecast_status::CAGECAST_CONNECTIVITY_MISMATCH);
    assert!(last_error().contains("triangles"), "{}", last_error());
    assert!(untouched.iter().all(|&v| v == 7.0), "no partial output");
    let status = unsafe {
        cagecast_cage_map_points(
            cage_t,
            other,
            points.as_ptr(),
            n,
            None,
            ptr::null_mut(),
            untouched.as_mut_ptr(),
            untouched.len(),
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_CONNECTIVITY_MISMATCH);
    let short = unsafe { cagecast_binding_deform(binding, cage_f, deformed.as_mut_ptr(), 5) };
    assert_eq!(short, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
    unsafe {
        cagecast_binding_free(binding);
        for c in [cage_t, cage_f, other] {
            cagecast_cage_free(c);
        }
    }
    free(template);
    free(target);
}

unsafe extern "C" fn cancel_at_half(
    _stage: *const c_char,
    fraction: f64,
    _user: *mut c_void,
) -> bool {
    fraction < 0.5
}

#[test]
fn bad_points_and_cancel_have_their_own_statuses() {
    let template = handles("template");
    let cage = build(&template, (8, 4, 2));
    let mut binding = ptr::null_mut();
    let empty = unsafe {
        cagecast_binding_create(cage, ptr::null(), 0, None, ptr::null_mut(), &mut binding)
    };
    assert_eq!(empty, cagecast_status::CAGECAST_EMPTY_POINTS);
    let nan = [0.0, 1.0, 0.0, f64::NAN, 1.0, 0.0];
    let status = unsafe {
        cagecast_binding_create(cage, nan.as_ptr(), 2, None, ptr::null_mut(), &mut binding)
    };
    assert_eq!(status, cagecast_status::CAGECAST_NON_FINITE_POINT);
    assert!(
        last_error().contains('1'),
        "names the point: {}",
        last_error()
    );
    let many: Vec<f64> = (0..20_000)
        .flat_map(|i| [0.0, 1.0 + 1e-5 * i as f64, 0.0])
        .collect();
    let status = unsafe {
        cagecast_binding_create(
            cage,
            many.as_ptr(),
            20_000,
            Some(cancel_at_half),
            ptr::null_mut(),
            &mut binding,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_CANCELLED);
    assert!(binding.is_null(), "no binding on cancel");
    let null_cage = unsafe {
        cagecast_binding_create(
            ptr::null(),
            many.as_ptr(),
            1,
            None,
            ptr::null_mut(),
            &mut binding,
        )
    };
    assert_eq!(null_cage, cagecast_status::CAGECAST_NULL_ARGUMENT);
    let mut stats = cagecast_distance_stats::default();
    assert_eq!(
        unsafe { cagecast_distance_stats_init(&mut stats) },
        cagecast_status::CAGECAST_OK
    );
    let status = unsafe {
        cagecast_mesh_measure_distance(
            template.skin,
            many.as_ptr(),
            3,
            None,
            ptr::null_mut(),
            &mut stats,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    assert!(stats.mean > 0.0 && stats.max >= stats.mean && stats.count == 3);
    unsafe { cagecast_cage_free(cage) };
    free(template);
}

#[test]
fn bad_meshes_get_distinct_statuses_with_messages() {
    let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let tetra: [u32; 12] = [0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2];
    let counts = [3u32; 4];
    let create = |p: &[f64], c: &[u32], i: &[u32]| {
        let mut mesh = ptr::null_mut();
        let status = unsafe {
            cagecast_mesh_create(
                p.as_ptr(),
                p.len() / 3,
                c.as_ptr(),
                c.len(),
                i.as_ptr(),
                i.len(),
                &mut mesh,
            )
        };
        unsafe { cagecast_mesh_free(mesh) };
        (status, mesh.is_null(), last_error())
    };
    assert_eq!(
        create(&positions, &counts, &tetra).0,
        cagecast_status::CAGECAST_OK
    );
    let (status, null, message) = create(&positions, &counts[..3], &tetra[..9]);
    assert_eq!(
        (status, null),
        (cagecast_status::CAGECAST_OPEN_SURFACE, true)
    );
    assert!(message.contains("1 boundary loop"), "{message}");
    let mut nan = positions;
    nan[4] = f64::NAN;
    assert_eq!(
        create(&nan, &counts, &tetra).0,
        cagecast_status::CAGECAST_NON_FINITE_VERTEX
    );
    let mut out_of_range = tetra;
    out_of_range[5] = 40;
    let (status, _, message) = create(&positions, &counts, &out_of_range);
    assert_eq!(status, cagecast_status::CAGECAST_INDEX_OUT_OF_RANGE);
    assert!(message.contains("40"), "{message}");
    let status = unsafe {
        cagecast_mesh_create(
            ptr::null(),
            4,
            counts.as_ptr(),
            4,
            tetra.as_ptr(),
            12,
            &mut ptr::null_mut(),
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_NULL_ARGUMENT);
}

#[test]
fn structs_of_another_size_are_refused_and_left_untouched() {
    let template = handles("template");
    let mut wrong = options();
    wrong.struct_size -= 8;
    let mut cage = ptr::null_mut();
    let status = unsafe {
        cagecast_cage_build(
            template.skin,
            template.skeleton,
            template.ends.as_ptr(),
            template.ends.len(),
            &wrong,
            None,
            ptr::null_mut(),
            &mut cage,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
    assert!(last_error().contains("struct_size"), "{}", last_error());
    assert!(cage.is_null(), "no cage from refused options");

    let cage = build(&template, (8, 4, 2));
    let mut stats = cagecast_cage_stats {
        struct_size: 40,
        ..Default::default()
    };
    let status = unsafe { cagecast_cage_get_stats(cage, &mut stats) };
    assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
    assert_eq!(
        stats.vertex_count, 0,
        "nothing written into a struct of another size"
    );
    assert_eq!(
        unsafe { cagecast_cage_stats_init(&mut stats) },
        cagecast_status::CAGECAST_OK
    );
    assert_eq!(
        stats.struct_size as usize,
        std::mem::size_of::<cagecast_cage_stats>()
    );
    let status = unsafe { cagecast_cage_get_stats(cage, &mut stats) };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    assert_eq!(stats.vertex_count, unsafe {
        cagecast_cage_vertex_count(cage)
    });

    let mut report = cagecast_repair_report::default();
    let status = unsafe {
        cagecast_cage_repair(
            cage,
            template.skin,
            ptr::null(),
            None,
            ptr::null_mut(),
            &mut report,
        )
    };
    assert_eq!(
        status,
        cagecast_status::CAGECAST_INVALID_ARGUMENT,
        "struct_size 0"
    );
    unsafe { cagecast_cage_free(cage) };
    free(template);
}

#[test]
fn unknown_joint_names_get_joint_not_found() {
    let template = handles("template");
    let name = CString::new("tail").unwrap();
    let mut index = 7u32;
    let status =
        unsafe { cagecast_skeleton_find_joint(template.skeleton, name.as_ptr(), &mut index) };
    assert_eq!(status, cagecast_status::CAGECAST_JOINT_NOT_FOUND);
    assert!(last_error().contains("'tail'"), "{}", last_error());
    assert_eq!(index, 7, "untouched on failure");
    free(template);
}

#[test]
fn repair_pair_reports_null_cages_before_comparing_them() {
    let template = handles("template");
    let mut reports = [cagecast_repair_report::default(); 2];
    for report in &mut reports {
        unsafe { cagecast_repair_report_init(report) };
    }
    let [first, second] = &mut reports;
    let status = unsafe {
        cagecast_cage_repair_pair(
            ptr::null_mut(),
            template.skin,
            ptr::null_mut(),
            template.skin,
            ptr::null(),
            None,
            ptr::null_mut(),
            first,
            second,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_NULL_ARGUMENT);
    assert!(
        last_error().contains("template_cage is NULL"),
        "{}",
        last_error()
    );
    let cage = build(&template, (8, 4, 2));
    let status = unsafe {
        cagecast_cage_repair_pair(
            cage,
            template.skin,
            cage,
            template.skin,
            ptr::null(),
            None,
            ptr::null_mut(),
            first,
            second,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
    assert!(last_error().contains("same cage"), "{}", last_error());
    unsafe { cagecast_cage_free(cage) };
    free(template);
}

/// Creates a mesh from triangles; returns the status and the mesh (NULL on failure).
fn triangle_mesh(positions: &[f64], triangles: &[u32]) -> (cagecast_status, *mut cagecast_mesh) {
    let counts = vec![3u32; triangles.len() / 3];
    let mut mesh = ptr::null_mut();
    let status = unsafe {
        cagecast_mesh_create(
            positions.as_ptr(),
            positions.len() / 3,
            counts.as_ptr(),
            counts.len(),
            triangles.as_ptr(),
            triangles.len(),
            &mut mesh,
        )
    };
    (status, mesh)
}

const TETRA_POSITIONS: [f64; 12] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
const TETRA: [u32; 12] = [0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2];

#[test]
fn more_bad_meshes_get_their_statuses() {
    let mut flipped = TETRA;
    flipped.swap(1, 2);
    assert_eq!(
        triangle_mesh(&TETRA_POSITIONS, &flipped).0,
        cagecast_status::CAGECAST_INCONSISTENT_ORIENTATION
    );
    let mut repeated = TETRA;
    repeated[1] = 0;
    assert_eq!(
        triangle_mesh(&TETRA_POSITIONS, &repeated).0,
        cagecast_status::CAGECAST_DEGENERATE_FACE
    );
    let mut two = TETRA_POSITIONS.to_vec();
    two.extend(TETRA_POSITIONS.iter().map(|c| c + 5.0));
    let mut both = TETRA.to_vec();
    both.extend(TETRA.iter().map(|i| i + 4));
    assert_eq!(
        triangle_mesh(&two, &both).0,
        cagecast_status::CAGECAST_DISCONNECTED_SURFACE
    );
}

#[test]
fn version_check_refuses_a_header_of_a_newer_minor() {
    assert_eq!(
        cagecast_version_check(CAGECAST_VERSION_NUMBER),
        cagecast_status::CAGECAST_OK
    );
    assert_eq!(
        cagecast_version_check(CAGECAST_VERSION_NUMBER + 1000),
        cagecast_status::CAGECAST_VERSION_MISMATCH
    );
    assert!(last_error().contains("needs a library"), "{}", last_error());
}

/// A closed torus (genus 1) of `n` x `m` quads, each split in two.
fn torus(n: u32, m: u32) -> (Vec<f64>, Vec<u32>) {
    let mut positions = Vec::new();
    for i in 0..n {
        for j in 0..m {
            let (u, v) = (
                std::f64::consts::TAU * i as f64 / n as f64,
                std::f64::consts::TAU * j as f64 / m as f64,
            );
            let r = 2.0 + 0.5 * v.cos();
            positions.extend([r * u.cos(), r * u.sin(), 0.5 * v.sin()]);
        }
    }
    let at = |i: u32, j: u32| (i % n) * m + j % m;
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..m {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            triangles.extend([a, b, c, a, c, d]);
        }
    }
    (positions, triangles)
}

#[test]
fn geometry_the_method_cannot_handle_gets_its_status() {
    let template = handles("template");
    let cage = build(&template, (8, 4, 2));
    let (positions, triangles) = torus(12, 8);
    let (status, ring) = triangle_mesh(&positions, &triangles);
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    let mut report = cagecast_repair_report::default();
    unsafe { cagecast_repair_report_init(&mut report) };
    let status = unsafe {
        cagecast_cage_repair(cage, ring, ptr::null(), None, ptr::null_mut(), &mut report)
    };
    assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
    assert!(
        last_error().contains("built on another skin"),
        "{}",
        last_error()
    );

    // A skeleton far away from the skin: its joints lie outside it.
    let (_, rig) = character("template").unwrap();
    let joints: Vec<f64> = rig
        .positions()
        .iter()
        .flat_map(|p| (p.to_array()).map(|c| c + 100.0))
        .collect();
    let parents: Vec<i32> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i32))
        .collect();
    let mut far = ptr::null_mut();
    let status = unsafe {
        cagecast_skeleton_create(
            joints.as_ptr(),
            parents.as_ptr(),
            rig.len(),
            ptr::null(),
            &mut far,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    let mut outside = ptr::null_mut();
    let status = unsafe {
        cagecast_cage_build(
            template.skin,
            far,
            template.ends.as_ptr(),
            template.ends.len(),
            ptr::null(),
            None,
            ptr::null_mut(),
            &mut outside,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_JOINT_OUTSIDE_SKIN);

    // Weights undefined far beyond f64 range; a cage position that is not finite.
    let distant = [0.0, 1.0, 0.0, 1e300, 1e300, 1e300];
    let mut binding = ptr::null_mut();
    let status = unsafe {
        cagecast_binding_create(
            cage,
            distant.as_ptr(),
            2,
            None,
            ptr::null_mut(),
            &mut binding,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_WEIGHTS_UNDEFINED);
    let status = unsafe {
        cagecast_binding_create(
            cage,
            distant.as_ptr(),
            1,
            None,
            ptr::null_mut(),
            &mut binding,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    let vertices = unsafe { cagecast_cage_vertex_count(cage) };
    let mut positions = vec![0.0; 3 * vertices];
    unsafe { cagecast_cage_copy_positions(cage, positions.as_mut_ptr(), positions.len()) };
    positions[7] = f64::INFINITY;
    let mut out = [0.0; 3];
    let status = unsafe {
        cagecast_binding_deform_positions(
            binding,
            positions.as_ptr(),
            vertices,
            out.as_mut_ptr(),
            3,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_MALFORMED_CAGE);
    unsafe {
        cagecast_binding_free(binding);
        cagecast_skeleton_free(far);
        cagecast_mesh_free(ring);
        cagecast_cage_free(cage);
    }
    free(template);
}

fn bind_host_cage(
    positions: &[f64],
    triangles: &[u32],
    points: &[f64],
) -> (cagecast_status, *mut cagecast_binding) {
    let mut binding = ptr::null_mut();
    let status = unsafe {
        cagecast_binding_create_for_cage(
            positions.as_ptr(),
            positions.len() / 3,
            triangles.as_ptr(),
            triangles.len() / 3,
            points.as_ptr(),
            points.len() / 3,
            None,
            ptr::null_mut(),
            &mut binding,
        )
    };
    (status, binding)
}

/// All weight rows of a binding.
fn weights_of(binding: *const cagecast_binding) -> Vec<f64> {
    let points = unsafe { cagecast_binding_point_count(binding) };
    let n = unsafe { cagecast_binding_cage_vertex_count(binding) };
    let indices: Vec<u32> = (0..points as u32).collect();
    let mut weights = vec![0.0; points * n];
    let status = unsafe {
        cagecast_binding_copy_weights(
            binding,
            indices.as_ptr(),
            indices.len(),
            weights.as_mut_ptr(),
            weights.len(),
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    weights
}

#[test]
fn a_host_cage_binds_exactly_like_the_built_cage_and_weights_read_back() {
    let template = handles("template");
    let cage = build(&template, (8, 4, 2));
    let vertices = unsafe { cagecast_cage_vertex_count(cage) };
    let triangle_count = unsafe { cagecast_cage_triangle_count(cage) };
    let mut positions = vec![0.0; 3 * vertices];
    let mut triangles = vec![0u32; 3 * triangle_count];
    unsafe {
        cagecast_cage_copy_positions(cage, positions.as_mut_ptr(), positions.len());
        cagecast_cage_copy_triangles(cage, triangles.as_mut_ptr(), triangles.len());
    }
    let points: Vec<f64> = (0..200)
        .flat_map(|i| [0.1, -2.0 + 0.03 * i as f64, 0.05])
        .collect();
    let mut built = ptr::null_mut();
    let status = unsafe {
        cagecast_binding_create(
            cage,
            points.as_ptr(),
            200,
            None,
            ptr::null_mut(),
            &mut built,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK);
    let (status, hosted) = bind_host_cage(&positions, &triangles, &points);
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());

    let (from_built, from_host) = (weights_of(built), weights_of(hosted));
    assert_eq!(from_built.len(), 200 * vertices);
    assert_eq!(from_built, from_host, "the same weights bit for bit");
    let mut deformed = [vec![0.0; 600], vec![0.0; 600]];
    for (binding, out) in [built, hosted].into_iter().zip(&mut deformed) {
        let status = unsafe { cagecast_binding_deform(binding, cage, out.as_mut_ptr(), 600) };
        assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    }
    assert_eq!(deformed[0], deformed[1], "the same deformation bit for bit");
    let mut worst = 0.0f64;
    for row in from_host.chunks_exact(vertices) {
        worst = worst.max((row.iter().sum::<f64>() - 1.0).abs());
    }
    assert!(
        worst <= 1e-12,
        "rows sum to 1 within 1e-12, worst {worst:e}"
    );
    // The rows reproduce the deformation: sum_i w_i c_i.
    let row = &from_host[57 * vertices..58 * vertices];
    for axis in 0..3 {
        let value: f64 = row
            .iter()
            .enumerate()
            .map(|(i, w)| w * positions[3 * i + axis])
            .sum();
        assert!(
            (value - deformed[1][3 * 57 + axis]).abs() <= 1e-12,
            "axis {axis}"
        );
    }

    let mut short = vec![0.0; vertices];
    let bad = [3u32, 200];
    let status = unsafe {
        cagecast_binding_copy_weights(hosted, bad.as_ptr(), 2, short.as_mut_ptr(), 2 * vertices)
    };
    assert_eq!(status, cagecast_status::CAGECAST_INVALID_ARGUMENT);
    assert!(
        last_error().contains("point_indices[1] is 200"),
        "{}",
        last_error()
    );
    let status = unsafe {
        cagecast_binding_copy_weights(hosted, bad.as_ptr(), 1, short.as_mut_ptr(), vertices - 1)
    };
    assert_eq!(status, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
    unsafe {
        cagecast_binding_free(built);
        cagecast_binding_free(hosted);
        cagecast_cage_free(cage);
    }
    free(template);
}

#[test]
fn a_host_cage_that_is_open_non_manifold_or_inside_out_gets_its_own_status() {
    let points = [0.2, 0.2, 0.2];
    let (status, binding) = bind_host_cage(&TETRA_POSITIONS, &TETRA, &points);
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    unsafe { cagecast_binding_free(binding) };

    let status_of = |triangles: &[u32]| {
        let (status, binding) = bind_host_cage(&TETRA_POSITIONS, triangles, &points);
        assert!(binding.is_null(), "no binding on failure");
        (status, last_error())
    };
    let (status, message) = status_of(&TETRA[..9]);
    assert_eq!(
        status,
        cagecast_status::CAGECAST_HOST_CAGE_OPEN,
        "{message}"
    );
    assert!(message.starts_with("host cage:"), "{message}");
    let mut doubled = TETRA.to_vec();
    doubled.extend_from_slice(&[0, 2, 1]);
    assert_eq!(
        status_of(&doubled).0,
        cagecast_status::CAGECAST_HOST_CAGE_NON_MANIFOLD
    );
    let mut one_flipped = TETRA;
    one_flipped.swap(1, 2);
    assert_eq!(
        status_of(&one_flipped).0,
        cagecast_status::CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION
    );
    let mut inside_out = TETRA;
    inside_out.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    let (status, message) = status_of(&inside_out);
    assert_eq!(status, cagecast_status::CAGECAST_HOST_CAGE_INSIDE_OUT);
    assert!(message.contains("inward"), "{message}");
    let mut past = TETRA;
    past[4] = 9;
    assert_eq!(status_of(&past).0, cagecast_status::CAGECAST_MALFORMED_CAGE);
}

/// `cagecast_mesh_prepare` of triangles with the given inside points: its status.
fn prepare_status(positions: &[f64], triangles: &[u32], inside: &[f64]) -> cagecast_status {
    let mut options = std::mem::MaybeUninit::<cagecast_prepare_options>::zeroed();
    assert_eq!(
        unsafe { cagecast_prepare_options_init(options.as_mut_ptr()) },
        cagecast_status::CAGECAST_OK
    );
    let mut options = unsafe { options.assume_init() };
    options.inside_points = inside.as_ptr();
    options.inside_point_count = inside.len() / 3;
    let counts = vec![3u32; triangles.len() / 3];
    let (mut mesh, mut report) = (ptr::null_mut(), ptr::null_mut());
    let status = unsafe {
        cagecast_mesh_prepare(
            positions.as_ptr(),
            positions.len() / 3,
            counts.as_ptr(),
            counts.len(),
            triangles.as_ptr(),
            triangles.len(),
            &options,
            &mut mesh,
            &mut report,
        )
    };
    unsafe {
        cagecast_mesh_free(mesh);
        cagecast_prepare_report_free(report);
    }
    status
}

/// A closed tetrahedron around (0.25, 0.25, 0.25), moved by `offset` along x.
fn tetrahedron(offset: f64, first: u32) -> (Vec<f64>, Vec<u32>) {
    let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        .chunks(3)
        .flat_map(|p| [p[0] + offset, p[1], p[2]])
        .collect();
    let triangles = [0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2]
        .map(|i| i + first)
        .to_vec();
    (positions, triangles)
}

#[test]
fn preparation_that_finds_no_body_or_several_or_a_moebius_band_gets_its_status() {
    let (one, one_triangles) = tetrahedron(0.0, 0);
    let (two, two_triangles) = tetrahedron(3.0, 4);
    let both: Vec<f64> = one.iter().chain(&two).copied().collect();
    let triangles: Vec<u32> = one_triangles
        .iter()
        .chain(&two_triangles)
        .copied()
        .collect();
    // A single piece is always the body; of these two, neither holds the point.
    let far_away = [5.0, 5.0, 5.0];
    assert_eq!(
        prepare_status(&both, &triangles, &far_away),
        cagecast_status::CAGECAST_NO_BODY,
        "{}",
        last_error()
    );
    let inside_each = [0.2, 0.2, 0.2, 3.2, 0.2, 0.2];
    assert_eq!(
        prepare_status(&both, &triangles, &inside_each),
        cagecast_status::CAGECAST_SEVERAL_BODIES,
        "{}",
        last_error()
    );
    // A Moebius band of 8 quads (16 triangles): no consistent orientation exists.
    let n = 8;
    let mut band = Vec::new();
    for i in 0..n {
        let angle = std::f64::consts::TAU * i as f64 / n as f64;
        let twist = angle / 2.0;
        for side in [-0.3, 0.3] {
            let r = 2.0 + side * twist.cos();
            band.extend([r * angle.cos(), r * angle.sin(), side * twist.sin()]);
        }
    }
    let mut band_triangles = Vec::new();
    for i in 0..n as u32 {
        let (a, b) = (2 * i, 2 * i + 1);
        let (c, d) = if i + 1 == n as u32 {
            (1, 0)
        } else {
            (2 * i + 2, 2 * i + 3)
        };
        band_triangles.extend([a, c, b, b, c, d]);
    }
    assert_eq!(
        prepare_status(&band, &band_triangles, &[2.0, 0.0, 0.0]),
        cagecast_status::CAGECAST_NON_ORIENTABLE_SURFACE,
        "{}",
        last_error()
    );
}

#[test]
fn end_joints_are_found_on_the_sample_rig() {
    let h = handles("template");
    let (mut joints, mut count) = ([0u32; 8], 0usize);
    let status = unsafe {
        cagecast_skeleton_find_end_joints(h.skeleton, joints.as_mut_ptr(), joints.len(), &mut count)
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    let mut found = joints[..count].to_vec();
    found.sort_unstable();
    let mut expected = h.ends.clone();
    expected.sort_unstable();
    assert_eq!(found, expected);
    let status = unsafe {
        cagecast_skeleton_find_end_joints(h.skeleton, joints.as_mut_ptr(), 2, &mut count)
    };
    assert_eq!(status, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
    free(h);
}

#[test]
fn whole_body_end_joints_follow_the_hands_and_feet_to_their_tips() {
    let h = handles("template");
    let (_, rig) = character("template").unwrap();
    let (mut joints, mut count) = ([0u32; 32], 0usize);
    let status = unsafe {
        cagecast_skeleton_find_whole_body_end_joints(
            h.skeleton,
            h.ends.as_ptr(),
            h.ends.len(),
            joints.as_mut_ptr(),
            joints.len(),
            &mut count,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    let names: Vec<&str> = joints[..count]
        .iter()
        .map(|&j| rig.name(j as usize))
        .collect();
    assert_eq!(count, 13, "{names:?}");
    assert!(names.contains(&"index_03_l") && names.contains(&"ball_r") && names.contains(&"head"));
    let past = [rig.len() as u32];
    let status = unsafe {
        cagecast_skeleton_find_whole_body_end_joints(
            h.skeleton,
            past.as_ptr(),
            1,
            joints.as_mut_ptr(),
            joints.len(),
            &mut count,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_BAD_END_JOINTS);
    assert!(last_error().contains("end_joints[0]"), "{}", last_error());
    let status = unsafe {
        cagecast_skeleton_find_whole_body_end_joints(
            h.skeleton,
            h.ends.as_ptr(),
            h.ends.len(),
            joints.as_mut_ptr(),
            4,
            &mut count,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
    free(h);
}

/// `cagecast_solid_create` of triangles: its status, the solid freed.
fn solid_status(positions: &[f64], triangles: &[u32]) -> cagecast_status {
    let mut solid = ptr::null_mut();
    let status = unsafe {
        cagecast_solid_create(
            positions.as_ptr(),
            positions.len() / 3,
            triangles.as_ptr(),
            triangles.len() / 3,
            &mut solid,
        )
    };
    unsafe { cagecast_solid_free(solid) };
    status
}

/// `cagecast_envelope_build` of triangles around `joints` at `voxels_per_height`: its
/// status and report, the mesh freed.
fn envelope_status(
    positions: &[f64],
    triangles: &[u32],
    joints: &[f64],
    voxels_per_height: f64,
) -> (cagecast_status, cagecast_envelope_report) {
    let mut options = std::mem::MaybeUninit::<cagecast_envelope_options>::zeroed();
    let mut report = std::mem::MaybeUninit::<cagecast_envelope_report>::zeroed();
    unsafe {
        assert_eq!(
            cagecast_envelope_options_init(options.as_mut_ptr()),
            cagecast_status::CAGECAST_OK
        );
        assert_eq!(
            cagecast_envelope_report_init(report.as_mut_ptr()),
            cagecast_status::CAGECAST_OK
        );
    }
    let (mut options, mut report) = unsafe { (options.assume_init(), report.assume_init()) };
    options.voxels_per_height = voxels_per_height;
    let mut mesh = ptr::null_mut();
    let status = unsafe {
        cagecast_envelope_build(
            positions.as_ptr(),
            positions.len() / 3,
            triangles.as_ptr(),
            triangles.len() / 3,
            joints.as_ptr(),
            joints.len() / 3,
            &options,
            &mut mesh,
            &mut report,
        )
    };
    assert_eq!(status == cagecast_status::CAGECAST_OK, !mesh.is_null());
    unsafe { cagecast_mesh_free(mesh) };
    (status, report)
}

#[test]
fn empty_non_finite_and_flat_soups_get_their_own_statuses() {
    let (tetra, triangles) = tetrahedron(0.0, 0);
    assert_eq!(
        solid_status(&tetra, &triangles),
        cagecast_status::CAGECAST_OK
    );
    assert_eq!(
        solid_status(&tetra, &[]),
        cagecast_status::CAGECAST_EMPTY_SOUP
    );
    assert!(last_error().contains("empty"), "{}", last_error());
    let mut nan = tetra.clone();
    nan[4] = f64::NAN;
    assert_eq!(
        solid_status(&nan, &triangles),
        cagecast_status::CAGECAST_NON_FINITE_VERTEX
    );
    assert!(last_error().contains("vertex 1"), "{}", last_error());
    let flat: Vec<f64> = tetra.chunks(3).flat_map(|p| [p[0], p[1], 0.0]).collect();
    assert_eq!(
        solid_status(&flat, &triangles),
        cagecast_status::CAGECAST_SOUP_WITHOUT_VOLUME
    );
    // The envelope call refuses the same soups with the same statuses.
    assert_eq!(
        envelope_status(&flat, &triangles, &[], 40.0).0,
        cagecast_status::CAGECAST_SOUP_WITHOUT_VOLUME
    );
    assert_eq!(
        envelope_status(&tetra, &[], &[], 40.0).0,
        cagecast_status::CAGECAST_EMPTY_SOUP
    );
}

#[test]
fn envelopes_too_coarse_or_too_fine_for_the_parts_get_their_statuses() {
    let (tetra, triangles) = tetrahedron(0.0, 0);
    let (status, report) = envelope_status(&tetra, &triangles, &[], 40.0);
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    assert_eq!(report.parts, 1);
    // A skeleton 1000 units tall gives voxels of 125 units: none lies inside the unit tetrahedron.
    let tall = [0.0, 0.0, 0.0, 0.0, 1000.0, 0.0];
    assert_eq!(
        envelope_status(&tetra, &triangles, &tall, 8.0).0,
        cagecast_status::CAGECAST_ENVELOPE_NOTHING_INSIDE,
        "{}",
        last_error()
    );
    assert_eq!(
        envelope_status(&tetra, &triangles, &[], 1e6).0,
        cagecast_status::CAGECAST_ENVELOPE_GRID_TOO_LARGE
    );
    assert_eq!(
        envelope_status(&tetra, &triangles, &[], 4.0).0,
        cagecast_status::CAGECAST_INVALID_ARGUMENT
    );
    assert_eq!(
        envelope_status(&tetra, &triangles, &[f64::NAN, 0.0, 0.0], 40.0).0,
        cagecast_status::CAGECAST_NON_FINITE_POINT
    );
}

fn positions_of(cage: *const cagecast_cage) -> Vec<f64> {
    let mut positions = vec![0.0; 3 * unsafe { cagecast_cage_vertex_count(cage) }];
    let status =
        unsafe { cagecast_cage_copy_positions(cage, positions.as_mut_ptr(), positions.len()) };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    positions
}

#[test]
fn a_thread_with_its_own_workers_builds_the_same_cage_and_reads_its_own_errors() {
    let template = handles("template");
    let shared = build(&template, (8, 4, 2));
    let expected = positions_of(shared);
    let on_one_worker = std::thread::scope(|scope| {
        scope
            .spawn(|| {
                let template = handles("template");
                assert_eq!(cagecast_worker_threads_set(1), cagecast_status::CAGECAST_OK);
                let cage = build(&template, (8, 4, 2));
                let positions = positions_of(cage);
                unsafe { cagecast_cage_free(cage) };
                // A failure inside the worker is reported to this thread.
                let status = unsafe {
                    cagecast_cage_build(
                        ptr::null(),
                        template.skeleton,
                        template.ends.as_ptr(),
                        template.ends.len(),
                        &options(),
                        None,
                        ptr::null_mut(),
                        &mut ptr::null_mut(),
                    )
                };
                assert_eq!(status, cagecast_status::CAGECAST_NULL_ARGUMENT);
                assert!(last_error().contains("skin"), "{}", last_error());
                free(template);
                positions
            })
            .join()
            .unwrap()
    });
    assert_eq!(on_one_worker, expected);
    assert_eq!(
        cagecast_worker_threads_get(),
        0,
        "the setting is the thread's own"
    );
    unsafe { cagecast_cage_free(shared) };
    free(template);
}

#[test]
fn a_cage_on_a_skin_with_a_handle_is_repaired_in_3d() {
    let (skin, rig) = handles::thighs_joined("template");
    let joined = handles_of(&skin, &rig);
    let mut genus = 0;
    assert_eq!(
        unsafe { cagecast_mesh_get_genus(joined.skin, &mut genus) },
        cagecast_status::CAGECAST_OK
    );
    assert_eq!(genus, 1);
    let cage = build(&joined, (8, 8, 4));
    let mut report = cagecast_repair_report::default();
    unsafe { cagecast_repair_report_init(&mut report) };
    let status = unsafe {
        cagecast_cage_repair(
            cage,
            joined.skin,
            ptr::null(),
            None,
            ptr::null_mut(),
            &mut report,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    assert!(report.intersecting_pairs_before > 0 && report.sphere_folds_before > 0);
    assert_eq!(report.intersecting_pairs_after, 0);
    assert_eq!(report.sphere_folds_after, 0);
    assert_eq!(report.sphere_smallest_relative_area, 0.0);

    // Repaired together with the template's cage: the template on its sphere map, the
    // joined skin in 3D.
    let template = handles("template");
    let (template_cage, joined_cage) = (build(&template, (8, 8, 4)), build(&joined, (8, 8, 4)));
    let mut reports = [
        cagecast_repair_report::default(),
        cagecast_repair_report::default(),
    ];
    for r in &mut reports {
        unsafe { cagecast_repair_report_init(r) };
    }
    let [template_report, joined_report] = &mut reports;
    let status = unsafe {
        cagecast_cage_repair_pair(
            template_cage,
            template.skin,
            joined_cage,
            joined.skin,
            ptr::null(),
            None,
            ptr::null_mut(),
            template_report,
            joined_report,
        )
    };
    assert_eq!(status, cagecast_status::CAGECAST_OK, "{}", last_error());
    assert!(template_report.sphere_smallest_relative_area > 0.0);
    assert_eq!(joined_report.sphere_smallest_relative_area, 0.0);
    assert_eq!(
        template_report.intersecting_pairs_after + joined_report.intersecting_pairs_after,
        0
    );
    unsafe {
        cagecast_cage_free(cage);
        cagecast_cage_free(template_cage);
        cagecast_cage_free(joined_cage);
    }
    free(template);
    free(joined);
}
