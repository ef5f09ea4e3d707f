//! Consistent orientation: within each connected piece, faces are flipped so that every glued
//! edge is run one way by one face and the other way by the other. Of the two consistent
//! choices the one that flips fewer faces is taken; which way is outward is decided later, on
//! the closed surface, by its enclosed volume.

use super::manifold::Glue;

/// Faces to flip and the piece each face belongs to.
#[derive(Debug, Clone)]
pub struct Orientation {
    pub flip: Vec<bool>,
    pub component: Vec<u32>,
    pub component_count: usize,
    /// Polygons of pieces that cannot be oriented (a Moebius band): one example per piece.
    pub non_orientable: Vec<u32>,
}

/// Orients `polygon_count` polygons glued by `glue`; see the module documentation.
pub fn orient(polygon_count: usize, glue: &[Glue]) -> Orientation {
    let neighbours = adjacency(polygon_count, glue);
    let mut flip = vec![false; polygon_count];
    let mut component = vec![u32::MAX; polygon_count];
    let mut non_orientable = Vec::new();
    let mut count = 0u32;
    let mut queue = Vec::new();
    for seed in 0..polygon_count {
        if component[seed] != u32::MAX {
            continue;
        }
        let mut members = vec![seed];
        let mut conflict = None;
        component[seed] = count;
        queue.push(seed);
        while let Some(p) = queue.pop() {
            for &(q, same) in &neighbours[p] {
                let wanted = flip[p] ^ same;
                let q = q as usize;
                if component[q] == u32::MAX {
                    component[q] = count;
                    flip[q] = wanted;
                    members.push(q);
                    queue.push(q);
                } else if flip[q] != wanted {
                    conflict.get_or_insert(q as u32);
                }
            }
        }
        if let Some(q) = conflict {
            non_orientable.push(q);
        }
        if 2 * members.iter().filter(|&&p| flip[p]).count() > members.len() {
            members.iter().for_each(|&p| flip[p] = !flip[p]);
        }
        count += 1;
    }
    Orientation {
        flip,
        component,
        component_count: count as usize,
        non_orientable,
    }
}

fn adjacency(polygon_count: usize, glue: &[Glue]) -> Vec<Vec<(u32, bool)>> {
    let mut neighbours = vec![Vec::new(); polygon_count];
    for g in glue {
        neighbours[g.first as usize].push((g.second, g.same_direction));
        neighbours[g.second as usize].push((g.first, g.same_direction));
    }
    neighbours
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glue(first: u32, second: u32, same_direction: bool) -> Glue {
        Glue {
            first,
            second,
            same_direction,
        }
    }

    #[test]
    fn the_minority_is_flipped_in_each_piece() {
        // Piece 0: faces 0, 1, 2 with face 1 disagreeing; piece 1: face 3 alone.
        let o = orient(4, &[glue(0, 1, true), glue(1, 2, true), glue(0, 2, false)]);
        assert_eq!(o.flip, vec![false, true, false, false]);
        assert_eq!(o.component, vec![0, 0, 0, 1]);
        assert_eq!(o.component_count, 2);
        assert!(o.non_orientable.is_empty());
    }

    #[test]
    fn a_moebius_loop_is_named() {
        let o = orient(3, &[glue(0, 1, false), glue(1, 2, false), glue(2, 0, true)]);
        assert_eq!(o.non_orientable.len(), 1);
    }
}
