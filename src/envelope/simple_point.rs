//! Simple points of digital topology with 6-connected objects and 26-connected background
//! (Bertrand and Malandain, "A new characterization of three-dimensional simple points",
//! 1994): adding voxel `x` to the object changes neither the number of object or background
//! components nor the number of tunnels exactly when
//! - one 6-component of the object in the 18-neighbourhood of `x` is 6-adjacent to `x`, and
//! - the background in the 26-neighbourhood of `x` is one 26-component.

/// Whether each of the 27 voxels of a 3x3x3 block (index `dx + 3 dy + 9 dz`, centre 13)
/// belongs to the object.
pub(crate) type Block = [bool; 27];

const CENTRE: usize = 13;

/// True when adding the centre of `block` to the object keeps its topology.
pub(crate) fn is_simple(block: &Block) -> bool {
    object_components_at_centre(block) == 1 && background_components(block) == 1
}

fn coordinates(n: usize) -> [i32; 3] {
    [
        (n % 3) as i32 - 1,
        ((n / 3) % 3) as i32 - 1,
        (n / 9) as i32 - 1,
    ]
}

/// Nonzero coordinates: 1 for face neighbours, 2 for edge, 3 for corner neighbours.
fn order(n: usize) -> i32 {
    coordinates(n).iter().map(|c| c.abs()).sum()
}

/// For each block position, the positions adjacent to it: `[0]` face-adjacent (6), `[1]`
/// adjacent in any way (26).
fn neighbours() -> &'static [[Vec<usize>; 2]; 27] {
    static TABLE: std::sync::OnceLock<[[Vec<usize>; 2]; 27]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|a| {
            let adjacent = |b: usize, max_order: i32| {
                let (p, q) = (coordinates(a), coordinates(b));
                let d = [0, 1, 2].map(|k| (p[k] - q[k]).abs());
                a != b && d.iter().all(|&x| x <= 1) && d.iter().sum::<i32>() <= max_order
            };
            [1, 3].map(|max_order| (0..27).filter(|&b| adjacent(b, max_order)).collect())
        })
    })
}

/// Number of 6-components of the object in the 18-neighbourhood that contain a face neighbour.
fn object_components_at_centre(block: &Block) -> usize {
    let member = |n: usize| n != CENTRE && block[n] && order(n) <= 2;
    let mut label = [usize::MAX; 27];
    let mut count = 0;
    for start in (0..27).filter(|&n| member(n) && order(n) == 1) {
        if label[start] == usize::MAX {
            flood(start, count, &mut label, 0, member);
            count += 1;
        }
    }
    count
}

/// Number of 26-components of the background in the 26-neighbourhood.
fn background_components(block: &Block) -> usize {
    let member = |n: usize| n != CENTRE && !block[n];
    let mut label = [usize::MAX; 27];
    let mut count = 0;
    for start in (0..27).filter(|&n| member(n)) {
        if label[start] == usize::MAX {
            flood(start, count, &mut label, 1, member);
            count += 1;
        }
    }
    count
}

/// Labels with `value` every member reachable from `start` (`adjacency` 0: 6, 1: 26).
fn flood(
    start: usize,
    value: usize,
    label: &mut [usize; 27],
    adjacency: usize,
    member: impl Fn(usize) -> bool,
) {
    let table = neighbours();
    let mut stack = [0usize; 27];
    let mut top = 1;
    stack[0] = start;
    label[start] = value;
    while top > 0 {
        top -= 1;
        let a = stack[top];
        for &b in &table[a][adjacency] {
            if label[b] == usize::MAX && member(b) {
                label[b] = value;
                stack[top] = b;
                top += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block_of(cells: &[[i32; 3]]) -> Block {
        let mut block = [false; 27];
        for c in cells {
            block[((c[0] + 1) + 3 * (c[1] + 1) + 9 * (c[2] + 1)) as usize] = true;
        }
        block
    }

    #[test]
    fn growing_a_flat_side_is_simple() {
        assert!(is_simple(&block_of(&[[-1, 0, 0], [-1, 1, 0], [-1, 0, 1]])));
    }

    #[test]
    fn joining_two_pieces_or_an_isolated_voxel_is_not_simple() {
        assert!(!is_simple(&block_of(&[[-1, 0, 0], [1, 0, 0]])));
        assert!(!is_simple(&block_of(&[])));
        // Touching the object only at a corner joins nothing under 6-adjacency.
        assert!(!is_simple(&block_of(&[[-1, -1, -1]])));
    }

    #[test]
    fn closing_a_ring_or_a_cavity_is_not_simple() {
        let ring: Vec<[i32; 3]> = [
            [-1, -1],
            [-1, 0],
            [-1, 1],
            [0, 1],
            [1, 1],
            [1, 0],
            [1, -1],
            [0, -1],
        ]
        .iter()
        .map(|&[x, y]| [x, y, 0])
        .collect();
        // Filling the middle of a ring closes its tunnel; the middle of a "C" is a disk.
        assert!(!is_simple(&block_of(&ring)));
        assert!(is_simple(&block_of(&ring[..7])));
        let all_but_centre: Vec<[i32; 3]> =
            (0..27).filter(|&n| n != CENTRE).map(coordinates).collect();
        assert!(!is_simple(&block_of(&all_but_centre)));
    }
}
