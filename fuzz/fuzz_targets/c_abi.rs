//! A sequence of C calls driven by the input: create a mesh and a skeleton from fuzzed
//! arrays (lengths may disagree with the data), build a cage, query it, free everything in
//! any order. Every call must return a status (never abort) and the last error must be a
//! valid C string after a failure. Uses the C functions through the crate's ffi module.
#![no_main]
use cagecast::ffi::*;
use libfuzzer_sys::fuzz_target;
use std::ptr::{null, null_mut};

fuzz_target!(|data: &[u8]| {
    if data.len() < 8 {
        return;
    }
    let floats: Vec<f64> = data
        .chunks(2)
        .map(|c| (c[0] as i8) as f64 / 16.0 + c.get(1).map_or(0.0, |&b| b as f64 / 4096.0))
        .collect();
    let indices: Vec<u32> = data.iter().map(|&b| (b % 16) as u32).collect();
    let counts: Vec<u32> = data.iter().map(|&b| 3 + (b % 2) as u32).collect();
    let vertex_count = (data[0] % 20) as usize;
    let face_count = (data[1] % 16) as usize;
    let index_count = (data[2] as usize).min(indices.len());
    let mut mesh = null_mut();
    unsafe {
        let status = cagecast_mesh_create(
            floats.as_ptr(),
            vertex_count.min(floats.len() / 3),
            counts.as_ptr(),
            face_count.min(counts.len()),
            indices.as_ptr(),
            index_count,
            &mut mesh,
        );
        if status as u32 != 0 {
            assert!(!cagecast_last_error().is_null());
            assert!(mesh.is_null());
        }
        // The C API cannot know the length of `positions`: the call's contract is
        // `joint_count * 3` values, so the harness keeps to it.
        let joints = ((data[3] % 8) as usize).min(floats.len() / 3);
        let parents: Vec<i32> = (0..joints)
            .map(|j| {
                if j == 0 {
                    -1
                } else {
                    data[4 + j % 4] as i32 % j as i32
                }
            })
            .collect();
        let mut skeleton = null_mut();
        let _ = cagecast_skeleton_create(
            floats.as_ptr(),
            if data[4] & 1 == 0 {
                parents.as_ptr()
            } else {
                null()
            },
            joints,
            null(),
            &mut skeleton,
        );
        let ends: Vec<u32> = data.iter().take(5).map(|&b| (b % 8) as u32).collect();
        let mut options = std::mem::MaybeUninit::<cagecast_cage_options>::zeroed();
        assert_eq!(cagecast_cage_options_init(options.as_mut_ptr()) as u32, 0);
        let options = options.assume_init();
        let mut cage = null_mut();
        let status = cagecast_cage_build(
            mesh,
            skeleton,
            ends.as_ptr(),
            (data[5] % 6) as usize,
            if data[6] & 1 == 0 { &options } else { null() },
            None,
            null_mut(),
            &mut cage,
        );
        if status as u32 == 0 {
            let _ = cagecast_cage_vertex_count(cage);
            let _ = cagecast_cage_triangle_count(cage);
        }
        if data[7] & 1 == 0 {
            cagecast_mesh_free(mesh);
            cagecast_skeleton_free(skeleton);
        } else {
            cagecast_skeleton_free(skeleton);
            cagecast_mesh_free(mesh);
        }
        cagecast_cage_free(cage);
    }
});
