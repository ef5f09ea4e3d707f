//! A uniform grid over the bounding boxes of a cage's faces, for finding the faces whose box
//! overlaps a query box (the candidates of the 3D intersection test).
//!
//! Cells are about the size of the mean face box, so a box meets few cells and a cell holds
//! few faces; one long face only costs the cells it covers. A face in several cells that the
//! query also meets is reported once: in the cell holding the lowest corner of the
//! intersection of the two boxes.

use glam::DVec3;

/// An axis-aligned box, `(low, high)`.
pub type Aabb = (DVec3, DVec3);

/// Most cells per axis, so a degenerate cage (one very long face) cannot ask for a huge grid.
const MAX_CELLS_PER_AXIS: usize = 64;

pub struct FaceGrid {
    low: DVec3,
    cell: f64,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
    /// The cell of each face box's low corner.
    low_cells: Vec<[usize; 3]>,
}

impl FaceGrid {
    pub fn new(boxes: &[Aabb]) -> FaceGrid {
        let (low, high) = boxes
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), b| {
                (l.min(b.0), h.max(b.1))
            });
        let extent = (high - low).max(DVec3::splat(0.0));
        let mean_size = boxes.iter().map(|b| (b.1 - b.0).max_element()).sum::<f64>()
            / boxes.len().max(1) as f64;
        let floor = extent.max_element() / MAX_CELLS_PER_AXIS as f64;
        let cell = mean_size.max(floor);
        let cell = if cell > 0.0 && cell.is_finite() {
            cell
        } else {
            1.0
        };
        let dims =
            [0, 1, 2].map(|a| ((extent[a] / cell).floor() as usize + 1).min(MAX_CELLS_PER_AXIS));
        let mut grid = FaceGrid {
            low: if low.is_finite() { low } else { DVec3::ZERO },
            cell,
            dims,
            cells: vec![Vec::new(); dims[0] * dims[1] * dims[2]],
            low_cells: Vec::with_capacity(boxes.len()),
        };
        for (f, b) in boxes.iter().enumerate() {
            grid.low_cells.push(grid.cell_of(b.0));
            grid.for_each_cell(*b, |cell| cell.push(f as u32));
        }
        grid
    }

    /// Moves face `face` from the cells of its box `old` (the box it was entered with) to those
    /// of `new`. The grid keeps its cells: a box beyond them goes to the border cells, which
    /// [`Self::for_each_overlapping`] still finds, as the cell of a point is clamped alike.
    pub fn update(&mut self, face: u32, old: Aabb, new: Aabb) {
        self.for_each_cell(old, |cell| cell.retain(|&f| f != face));
        self.low_cells[face as usize] = self.cell_of(new.0);
        self.for_each_cell(new, |cell| cell.push(face));
    }

    /// Calls `visit` with every cell that box `b` meets.
    fn for_each_cell(&mut self, b: Aabb, mut visit: impl FnMut(&mut Vec<u32>)) {
        let (from, to) = (self.cell_of(b.0), self.cell_of(b.1));
        for z in from[2]..=to[2] {
            for y in from[1]..=to[1] {
                for x in from[0]..=to[0] {
                    let index = self.index([x, y, z]);
                    visit(&mut self.cells[index]);
                }
            }
        }
    }

    fn cell_of(&self, p: DVec3) -> [usize; 3] {
        [0, 1, 2].map(|a| {
            let c = ((p[a] - self.low[a]) / self.cell).floor();
            if c.is_nan() || c < 0.0 {
                0
            } else {
                (c as usize).min(self.dims[a] - 1)
            }
        })
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Calls `visit` once for every face whose box (in `boxes`, the boxes the grid was built
    /// from) overlaps `query`. The cell of the intersection's low corner, `max(query.0, b.0)`,
    /// is the componentwise maximum of the two low corners' cells (cells are monotone).
    pub fn for_each_overlapping(&self, boxes: &[Aabb], query: Aabb, mut visit: impl FnMut(u32)) {
        let (from, to) = (self.cell_of(query.0), self.cell_of(query.1));
        for z in from[2]..=to[2] {
            for y in from[1]..=to[1] {
                for x in from[0]..=to[0] {
                    for &f in &self.cells[self.index([x, y, z])] {
                        let b = boxes[f as usize];
                        let low = self.low_cells[f as usize];
                        let first = from[0].max(low[0]) == x
                            && from[1].max(low[1]) == y
                            && from[2].max(low[2]) == z;
                        if first && query.0.cmple(b.1).all() && b.0.cmple(query.1).all() {
                            visit(f);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_every_overlapping_box_once() {
        let mut seed = 0x1234_5678u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let boxes: Vec<Aabb> = (0..500)
            .map(|_| {
                let low = DVec3::new(next(), next(), next()) * 10.0;
                let size =
                    DVec3::new(next(), next(), next()) * if next() < 0.05 { 8.0 } else { 0.8 };
                (low, low + size)
            })
            .collect();
        let grid = FaceGrid::new(&boxes);
        for query in boxes.iter().take(100) {
            let mut found = Vec::new();
            grid.for_each_overlapping(&boxes, *query, |f| found.push(f));
            let mut expected: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&f| {
                    query.0.cmple(boxes[f as usize].1).all()
                        && boxes[f as usize].0.cmple(query.1).all()
                })
                .collect();
            found.sort_unstable();
            expected.sort_unstable();
            assert_eq!(found, expected);
        }
    }

    #[test]
    fn updated_boxes_are_found_where_they_moved_to_even_beyond_the_grid() {
        let mut boxes: Vec<Aabb> = (0..200)
            .map(|i| {
                let low = DVec3::new((i % 10) as f64, ((i / 10) % 10) as f64, (i / 100) as f64);
                (low, low + DVec3::splat(0.5))
            })
            .collect();
        let mut grid = FaceGrid::new(&boxes);
        // Faces move by a few cells and some grow, some out of the grid's extent on every side.
        for f in (0..200).step_by(7) {
            let shift = DVec3::new((f % 5) as f64 * 3.0 - 6.0, (f % 3) as f64 * 7.0 - 7.0, 2.5);
            let grown = DVec3::splat((f % 4) as f64 * 2.0);
            let moved = (boxes[f].0 + shift, boxes[f].1 + shift + grown);
            grid.update(f as u32, boxes[f], moved);
            boxes[f] = moved;
        }
        for query in [
            (DVec3::splat(-20.0), DVec3::splat(30.0)),
            (DVec3::new(-9.0, -9.0, 2.0), DVec3::new(1.0, 1.0, 4.0)),
            (DVec3::new(4.0, 8.0, 0.0), DVec3::new(12.0, 14.0, 5.0)),
            (DVec3::new(2.2, 3.2, 0.2), DVec3::new(2.3, 3.3, 0.3)),
        ] {
            let mut found = Vec::new();
            grid.for_each_overlapping(&boxes, query, |f| found.push(f));
            found.sort_unstable();
            let expected: Vec<u32> = (0..boxes.len() as u32)
                .filter(|&f| {
                    query.0.cmple(boxes[f as usize].1).all()
                        && boxes[f as usize].0.cmple(query.1).all()
                })
                .collect();
            assert_eq!(found, expected, "query {query:?}");
        }
    }
}
