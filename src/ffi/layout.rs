//! The body layout of a built cage, for hosts: the part of each cage vertex and of each rig
//! joint (see `cagecast_part`). Two cages whose parts match vertex for vertex correspond,
//! whatever their rigs' names and joint order, and bind through the existing calls.

use super::{boundary, cage::cagecast_cage, cagecast_status, handle, output};
use crate::cage::layout::Part;

/// Body part codes written by `cagecast_cage_copy_vertex_parts` and
/// `cagecast_cage_copy_joint_parts`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum cagecast_part {
    CAGECAST_PART_PELVIS = 0,
    CAGECAST_PART_CHEST = 1,
    CAGECAST_PART_SPINE = 2,
    /// The neck and the head.
    CAGECAST_PART_NECK = 3,
    CAGECAST_PART_LEFT_ARM = 4,
    CAGECAST_PART_RIGHT_ARM = 5,
    CAGECAST_PART_LEFT_LEG = 6,
    CAGECAST_PART_RIGHT_LEG = 7,
    /// A limb beyond the humanoid parts (a tail, an extra arm) or a further junction.
    CAGECAST_PART_EXTRA = 8,
    /// A rig joint that is not on the cage skeleton (fingers, toes, face bones).
    CAGECAST_PART_NONE = 255,
}

fn code(part: Option<Part>) -> u32 {
    use cagecast_part::*;
    let code = match part {
        None => CAGECAST_PART_NONE,
        Some(Part::Pelvis) => CAGECAST_PART_PELVIS,
        Some(Part::Chest) => CAGECAST_PART_CHEST,
        Some(Part::Spine) => CAGECAST_PART_SPINE,
        Some(Part::Neck) => CAGECAST_PART_NECK,
        Some(Part::LeftArm) => CAGECAST_PART_LEFT_ARM,
        Some(Part::RightArm) => CAGECAST_PART_RIGHT_ARM,
        Some(Part::LeftLeg) => CAGECAST_PART_LEFT_LEG,
        Some(Part::RightLeg) => CAGECAST_PART_RIGHT_LEG,
        Some(Part::Extra) => CAGECAST_PART_EXTRA,
    };
    code as u32
}

/// Number of joints of the rig the cage was built from (0 for NULL): the size of
/// `cagecast_cage_copy_joint_parts`'s output.
///
/// Statuses: none (returns a count). Ownership: borrows `cage`. Aliasing: none. Thread
/// safety: thread-safe.
///
/// # Safety
/// `cage` is NULL or a live cage of this library.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_joint_count(cage: *const cagecast_cage) -> usize {
    unsafe { cage.as_ref() }.map_or(0, |c| c.joint_parts.len())
}

/// Copies the body part (a `cagecast_part` code) of each cage vertex into `out`, which must
/// hold `cagecast_cage_vertex_count(cage)` elements (`capacity`, in elements).
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT (`cage` or `out` NULL);
/// CAGECAST_BUFFER_TOO_SMALL. Ownership: `cage` is borrowed for the call; `out` is the
/// caller's, written only on success. Aliasing: `out` must not alias the cage. Thread
/// safety: thread-safe.
///
/// # Safety
/// `cage` is NULL or a live cage of this library; `out` holds `capacity` elements.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_copy_vertex_parts(
    cage: *const cagecast_cage,
    out: *mut u32,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let cage = unsafe { handle(cage, "cage") }?;
        let target = unsafe { output(out, capacity, cage.cage.origins.len(), "out") }?;
        for (o, origin) in target.iter_mut().zip(&cage.cage.origins) {
            *o = code(cage.node_parts.get(origin.node).copied());
        }
        Ok(())
    })
}

/// Copies the body part (a `cagecast_part` code) of each joint of the rig the cage was built
/// from into `out` (0-based joint indices), which must hold `cagecast_cage_joint_count(cage)`
/// elements; joints off the cage skeleton get CAGECAST_PART_NONE.
///
/// Statuses: CAGECAST_OK; CAGECAST_NULL_ARGUMENT (`cage` or `out` NULL);
/// CAGECAST_BUFFER_TOO_SMALL. Ownership: `cage` is borrowed for the call; `out` is the
/// caller's, written only on success. Aliasing: `out` must not alias the cage. Thread
/// safety: thread-safe.
///
/// # Safety
/// `cage` is NULL or a live cage of this library; `out` holds `capacity` elements.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_copy_joint_parts(
    cage: *const cagecast_cage,
    out: *mut u32,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let cage = unsafe { handle(cage, "cage") }?;
        let target = unsafe { output(out, capacity, cage.joint_parts.len(), "out") }?;
        for (o, &part) in target.iter_mut().zip(&cage.joint_parts) {
            *o = code(part);
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cage::layout::{BodyLayout, SectionScheme};
    use crate::cage::{build_cage, CageOptions};
    use crate::progress::Progress;
    use crate::sample_data::{character, END_JOINTS};
    use crate::skeleton::CageSkeleton;

    #[test]
    fn a_host_reads_the_part_of_every_vertex_and_joint() {
        let (skin, rig) = character("template").unwrap();
        let ends = rig.find_all(&END_JOINTS).unwrap();
        let skeleton = CageSkeleton::new(&rig, &ends).unwrap();
        let options = CageOptions::with_density(4, 1, 1);
        let cage = build_cage(&skin, &skeleton, &options, Progress::none()).unwrap();
        let layout = BodyLayout::new(&skeleton, skin.positions(), SectionScheme::Layout);
        let handle = cagecast_cage {
            cage,
            joint_parts: layout.joint_parts(&skeleton),
            node_parts: layout.node_parts,
        };
        let n = unsafe { cagecast_cage_joint_count(&handle) };
        assert_eq!(n, rig.len());
        let mut joints = vec![0u32; n];
        let status = unsafe { cagecast_cage_copy_joint_parts(&handle, joints.as_mut_ptr(), n) };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        let at = |name: &str| joints[rig.find(name).unwrap()];
        assert_eq!(at("hand_l"), cagecast_part::CAGECAST_PART_LEFT_ARM as u32);
        assert_eq!(at("calf_r"), cagecast_part::CAGECAST_PART_RIGHT_LEG as u32);
        assert_eq!(at("pelvis"), cagecast_part::CAGECAST_PART_PELVIS as u32);
        assert_eq!(at("index_01_l"), cagecast_part::CAGECAST_PART_NONE as u32);
        let v = handle.cage.positions.len();
        let mut parts = vec![0u32; v];
        let short = unsafe { cagecast_cage_copy_vertex_parts(&handle, parts.as_mut_ptr(), v - 1) };
        assert_eq!(short, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
        assert!(parts.iter().all(|&p| p == 0), "untouched on failure");
        let status = unsafe { cagecast_cage_copy_vertex_parts(&handle, parts.as_mut_ptr(), v) };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        for part in [4u32, 5, 6, 7, 2, 3, 0, 1] {
            assert!(parts.contains(&part), "some vertex belongs to part {part}");
        }
    }
}
