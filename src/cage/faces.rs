//! Face patterns shared by the cage's segments. Every quad `[a, b, c, d]` (counter-clockwise
//! seen from outside) is split the same way, `[a, b, c]` and `[a, c, d]`, except in a disk
//! given a [`MirrorAxis`]: there one half of the disk is split as the mirror image of the other.

/// Appends the two triangles of a counter-clockwise quad.
pub fn quad(out: &mut Vec<[u32; 3]>, a: u32, b: u32, c: u32, d: u32) {
    out.push([a, b, c]);
    out.push([a, c, d]);
}

/// Quads between two closed rings of equal length, `near[j]` facing `far[j]`. Rings run
/// counter-clockwise around the axis that points from `near` to `far`.
pub fn strip(out: &mut Vec<[u32; 3]>, near: &[u32], far: &[u32]) {
    let n = near.len();
    for j in 0..n {
        let k = (j + 1) % n;
        quad(out, near[j], near[k], far[k], far[j]);
    }
}

/// Fan from a closed ring to a tip beyond it (ring counter-clockwise around the axis towards the tip).
pub fn fan(out: &mut Vec<[u32; 3]>, ring: &[u32], tip: u32) {
    let n = ring.len();
    for j in 0..n {
        out.push([ring[j], ring[(j + 1) % n], tip]);
    }
}

/// A line across a disk that its quads are split symmetrically about: the quads on one side of
/// it are split along the mirror image of the other side's diagonals, so a disk whose vertices
/// are placed symmetrically about the line gets a symmetric surface. Positions count along the
/// loop, and every inner ring is indexed like the loop: position `i` mirrors position
/// `(doubled_position - i) mod n` of a loop of `n`, and the line's other end is half a loop
/// round from `doubled_position / 2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MirrorAxis {
    /// Twice the loop position the line passes through (odd: between two loop vertices).
    pub doubled_position: usize,
    /// The side split as the mirror image: the quads counter-clockwise from the line (seen from
    /// outside) when true, those clockwise from it when false.
    pub mirror_counter_clockwise: bool,
}

impl MirrorAxis {
    /// Whether the quad from loop position `j` to `j + 1` of a loop of `n` is on the mirrored
    /// side. A quad the line runs through (at either end) keeps the common split: neither of
    /// its diagonals is its own mirror image.
    fn mirrors(self, j: usize, n: usize) -> bool {
        let (n, doubled_quad_middle) = (n as i64, 2 * j as i64 + 1);
        let doubled_offset = (doubled_quad_middle - self.doubled_position as i64).rem_euclid(2 * n);
        let signed_offset = if doubled_offset > n {
            doubled_offset - 2 * n
        } else {
            doubled_offset
        };
        if self.mirror_counter_clockwise {
            signed_offset > 0 && signed_offset < n
        } else {
            signed_offset < 0
        }
    }
}

/// A disk: the closed `boundary` loop (counter-clockwise seen from outside), then `inner`
/// rings of the same length each nearer the middle, then a fan to `centre`; its quads split
/// symmetrically about `mirror` when given.
pub fn disk(
    out: &mut Vec<[u32; 3]>,
    boundary: &[u32],
    inner: &[Vec<u32>],
    centre: u32,
    mirror: Option<MirrorAxis>,
) {
    let mut outer = boundary;
    for ring in inner {
        strip_inward(out, outer, ring, mirror);
        outer = ring;
    }
    let n = outer.len();
    for j in 0..n {
        out.push([outer[j], outer[(j + 1) % n], centre]);
    }
}

/// Quads between a loop and the next ring inside it, both counter-clockwise seen from outside.
fn strip_inward(out: &mut Vec<[u32; 3]>, outer: &[u32], inner: &[u32], mirror: Option<MirrorAxis>) {
    let n = outer.len();
    for j in 0..n {
        let k = (j + 1) % n;
        if mirror.is_some_and(|m| m.mirrors(j, n)) {
            quad(out, outer[k], inner[k], inner[j], outer[j]);
        } else {
            quad(out, outer[j], outer[k], inner[k], inner[j]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Topology;

    #[test]
    fn capped_tube_is_a_closed_oriented_sphere() {
        // Two rings of 6 closed by a fan at each end: the far end's fan follows the axis,
        // the near end's disk is seen from outside against the axis, so its loop is reversed.
        let near: Vec<u32> = (0..6).collect();
        let far: Vec<u32> = (6..12).collect();
        let mut faces = Vec::new();
        strip(&mut faces, &near, &far);
        fan(&mut faces, &far, 12);
        let reversed: Vec<u32> = near.iter().rev().copied().collect();
        disk(&mut faces, &reversed, &[], 13, None);
        let topology = Topology::of_closed_surface(14, &faces).unwrap();
        assert_eq!(topology.euler_characteristic(), 2);
    }

    #[test]
    fn disk_with_inner_rings_closes_against_a_fan() {
        let boundary: Vec<u32> = (0..5).collect();
        let inner = vec![(5..10).collect::<Vec<u32>>(), (10..15).collect()];
        let mut faces = Vec::new();
        disk(&mut faces, &boundary, &inner, 15, None);
        let reversed: Vec<u32> = boundary.iter().rev().copied().collect();
        disk(&mut faces, &reversed, &[], 16, None);
        assert_eq!(
            Topology::of_closed_surface(17, &faces)
                .unwrap()
                .euler_characteristic(),
            2
        );
    }
}
