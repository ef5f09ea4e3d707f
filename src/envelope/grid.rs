//! The voxel grid an envelope is built on: cubes of side `voxel` whose centres sample the
//! winding-number field, padded so the outermost layers are outside.

use glam::DVec3;

/// Empty voxel layers around the character on each side.
const PADDING: usize = 2;

/// A regular grid of `dims` voxels; voxel `(i, j, k)` spans `origin + [i, i+1] * voxel` etc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    pub origin: DVec3,
    pub voxel: f64,
    pub dims: [usize; 3],
}

impl Grid {
    /// A grid of cubes of side `voxel` around the box `[lower, upper]`.
    pub fn around(lower: DVec3, upper: DVec3, voxel: f64) -> Grid {
        let extent = upper - lower;
        let dims = extent
            .to_array()
            .map(|e| (e / voxel).ceil() as usize + 1 + 2 * PADDING);
        let size = DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) * voxel;
        Grid {
            origin: 0.5 * (lower + upper) - 0.5 * size,
            voxel,
            dims,
        }
    }

    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    pub fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    pub fn cell(&self, index: usize) -> [usize; 3] {
        let [nx, ny, _] = self.dims;
        [index % nx, (index / nx) % ny, index / (nx * ny)]
    }

    pub fn centre(&self, index: usize) -> DVec3 {
        let [i, j, k] = self.cell(index);
        self.origin + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * self.voxel
    }

    /// The voxel `offset` away from `cell`, or `None` beyond the grid.
    pub fn offset(&self, cell: [usize; 3], offset: [i64; 3]) -> Option<usize> {
        let mut moved = [0usize; 3];
        for axis in 0..3 {
            let c = cell[axis] as i64 + offset[axis];
            if c < 0 || c >= self.dims[axis] as i64 {
                return None;
            }
            moved[axis] = c as usize;
        }
        Some(self.index(moved))
    }

    /// True for voxels on the grid's outer layer.
    pub fn on_border(&self, cell: [usize; 3]) -> bool {
        (0..3).any(|a| cell[a] == 0 || cell[a] + 1 == self.dims[a])
    }

    /// Voxel index range along each axis covering the box `[lower, upper]`.
    pub fn cells_covering(&self, lower: DVec3, upper: DVec3) -> [std::ops::Range<usize>; 3] {
        let to_cell = |p: DVec3| ((p - self.origin) / self.voxel).to_array();
        let (lo, hi) = (to_cell(lower), to_cell(upper));
        [0, 1, 2].map(|a| {
            let start = lo[a].floor().max(0.0) as usize;
            let end = (hi[a].floor() as i64 + 1).clamp(0, self.dims[a] as i64) as usize;
            start.min(end)..end
        })
    }

    /// The lattice point (voxel corner) `corner` with `dims + 1` points per axis.
    pub fn corner_index(&self, [i, j, k]: [usize; 3]) -> usize {
        i + (self.dims[0] + 1) * (j + (self.dims[1] + 1) * k)
    }
}

/// The 6 face neighbours.
pub(crate) const FACE_OFFSETS: [[i64; 3]; 6] = [
    [-1, 0, 0],
    [1, 0, 0],
    [0, -1, 0],
    [0, 1, 0],
    [0, 0, -1],
    [0, 0, 1],
];

/// The 26 neighbours of a voxel.
pub(crate) fn neighbour_offsets() -> impl Iterator<Item = [i64; 3]> {
    (0..27)
        .map(|n| [n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1])
        .filter(|o| *o != [0, 0, 0])
}
