//! Face patterns shared by the cage's segments. Every quad `[a, b, c, d]` (counter-clockwise
//! seen from outside) is split the same way: `[a, b, c]` and `[a, c, d]`.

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

/// A disk: the closed `boundary` loop (counter-clockwise seen from outside), then `inner`
/// rings of the same length each nearer the middle, then a fan to `centre`.
pub fn disk(out: &mut Vec<[u32; 3]>, boundary: &[u32], inner: &[Vec<u32>], centre: u32) {
    let mut outer = boundary;
    for ring in inner {
        strip_inward(out, outer, ring);
        outer = ring;
    }
    let n = outer.len();
    for j in 0..n {
        out.push([outer[j], outer[(j + 1) % n], centre]);
    }
}

/// Quads between a loop and the next ring inside it, both counter-clockwise seen from outside.
fn strip_inward(out: &mut Vec<[u32; 3]>, outer: &[u32], inner: &[u32]) {
    let n = outer.len();
    for j in 0..n {
        let k = (j + 1) % n;
        quad(out, outer[j], outer[k], inner[k], inner[j]);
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
        disk(&mut faces, &reversed, &[], 13);
        let topology = Topology::of_closed_surface(14, &faces).unwrap();
        assert_eq!(topology.euler_characteristic(), 2);
    }

    #[test]
    fn disk_with_inner_rings_closes_against_a_fan() {
        let boundary: Vec<u32> = (0..5).collect();
        let inner = vec![(5..10).collect::<Vec<u32>>(), (10..15).collect()];
        let mut faces = Vec::new();
        disk(&mut faces, &boundary, &inner, 15);
        let reversed: Vec<u32> = boundary.iter().rev().copied().collect();
        disk(&mut faces, &reversed, &[], 16);
        assert_eq!(
            Topology::of_closed_surface(17, &faces)
                .unwrap()
                .euler_characteristic(),
            2
        );
    }
}
