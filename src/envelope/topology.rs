//! From the inside voxels to a digital ball: keep the largest 6-connected piece, fill its
//! cavities, then grow a ball inside it from its deepest voxel, deepest voxels first, adding
//! only simple points ([`super::simple_point`]). Voxels that never become simple are the cuts
//! through the handles the field made (a hand resting on a hip): thin places, since they
//! are reached last.

use super::grid::{neighbour_offsets, Grid, FACE_OFFSETS};
use super::simple_point::{is_simple, Block};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};

/// What the topology fix did.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ball {
    /// The ball's voxels.
    pub voxels: Vec<bool>,
    /// Inside voxels in pieces other than the largest, left out.
    pub dropped_voxels: usize,
    /// Outside voxels enclosed by the piece, filled.
    pub filled_voxels: usize,
    /// Inside voxels of the piece left out of the ball: the cuts.
    pub cut_voxels: Vec<usize>,
}

/// The ball inside `inside`; `wall` marks voxels whose centre is within half a voxel of a
/// triangle. `None` when no voxel is inside.
pub(crate) fn genus_zero_ball(grid: &Grid, inside: &[bool], wall: &[bool]) -> Option<Ball> {
    let (enclosed, hollow_voxels) = fill_hollows(grid, inside, wall);
    let (piece, piece_size) = largest_piece(grid, &enclosed)?;
    let dropped_voxels = enclosed.iter().filter(|&&i| i).count() - piece_size;
    let (solid, cavity_voxels) = fill_cavities(grid, &piece);
    let depth = depth_layers(grid, &solid);
    let voxels = close_pockets(grid, &grow_ball(grid, &solid, &depth));
    let cut_voxels = (0..grid.len())
        .filter(|&v| solid[v] && !voxels[v])
        .collect();
    let filled_voxels = hollow_voxels + cavity_voxels;
    Some(Ball {
        voxels,
        dropped_voxels,
        filled_voxels,
        cut_voxels,
    })
}

/// Labels of the connected pieces of `member` under `offsets`; first-found order.
fn flood_fill(
    grid: &Grid,
    member: impl Fn(usize) -> bool,
    offsets: &[[i64; 3]],
) -> (Vec<u32>, Vec<usize>) {
    let mut label = vec![u32::MAX; grid.len()];
    let mut sizes = Vec::new();
    let mut queue = VecDeque::new();
    for start in 0..grid.len() {
        if label[start] != u32::MAX || !member(start) {
            continue;
        }
        let id = sizes.len() as u32;
        label[start] = id;
        queue.push_back(start);
        let mut size = 0;
        while let Some(v) = queue.pop_front() {
            size += 1;
            let cell = grid.cell(v);
            for offset in offsets {
                if let Some(n) = grid.offset(cell, *offset) {
                    if label[n] == u32::MAX && member(n) {
                        label[n] = id;
                        queue.push_back(n);
                    }
                }
            }
        }
        sizes.push(size);
    }
    (label, sizes)
}

/// The largest 6-connected piece of `inside` (the first of equal size) and its size.
fn largest_piece(grid: &Grid, inside: &[bool]) -> Option<(Vec<bool>, usize)> {
    let (label, sizes) = flood_fill(grid, |v| inside[v], &FACE_OFFSETS);
    let (largest, &size) = sizes
        .iter()
        .enumerate()
        .max_by_key(|&(i, s)| (*s, Reverse(i)))?;
    Some((label.iter().map(|&l| l == largest as u32).collect(), size))
}

/// `inside` with the outside voxels filled that no face-to-face path from the border reaches
/// without passing a wall voxel: hollows of shells, even where a shell is thinner than a
/// voxel (a face-to-face step that crosses a triangle has an end within half a voxel of
/// it). A gap between parts with a voxel centre more than half a voxel from both sides
/// stays open.
fn fill_hollows(grid: &Grid, inside: &[bool], wall: &[bool]) -> (Vec<bool>, usize) {
    let open = |v: usize| !inside[v] && !wall[v];
    let (label, sizes) = flood_fill(grid, open, &FACE_OFFSETS);
    let mut reaches_border = vec![false; sizes.len()];
    for v in 0..grid.len() {
        if open(v) && grid.on_border(grid.cell(v)) {
            reaches_border[label[v] as usize] = true;
        }
    }
    let mut filled = 0;
    let enclosed = (0..grid.len())
        .map(|v| {
            let reached = open(v) && reaches_border[label[v] as usize];
            let hollow =
                !inside[v] && !reached && !touches_reached(grid, v, &label, &reaches_border, open);
            filled += usize::from(hollow);
            inside[v] || hollow
        })
        .collect();
    (enclosed, filled)
}

/// True for a wall voxel outside the parts next to (face to face) a voxel the border reaches:
/// it lies on the outer side of the walls, so it stays outside.
fn touches_reached(
    grid: &Grid,
    v: usize,
    label: &[u32],
    reaches_border: &[bool],
    open: impl Fn(usize) -> bool,
) -> bool {
    let cell = grid.cell(v);
    FACE_OFFSETS.iter().any(|o| {
        grid.offset(cell, *o)
            .is_some_and(|n| open(n) && reaches_border[label[n] as usize])
    })
}

/// `ball` without pockets: outside regions that reach the border only through edges or
/// corners (under face-to-face steps they are enclosed), whose boundaries would be separate
/// surfaces touching the outer one at a point. Each round floods the outside once. Every
/// pocket voxel whose addition keeps the ball's topology (a simple point of the ball as it
/// grows, in voxel order) is added. When none is, each pocket is opened: a ball voxel face to
/// face with it and with the outside that the ball can lose without a change of topology is
/// removed. Adding a pocket voxel that is not simple can close a handle (a hand resting on a
/// thigh leaves such a voxel between them), so only when no voxel can be removed are the
/// pockets added anyway.
fn close_pockets(grid: &Grid, ball: &[bool]) -> Vec<bool> {
    let mut ball = ball.to_vec();
    loop {
        let (label, reaches_border) = outside_regions(grid, &ball);
        let pockets: Vec<usize> = (0..grid.len())
            .filter(|&v| !ball[v] && !reaches_border[label[v] as usize])
            .collect();
        if pockets.is_empty() {
            return ball;
        }
        let mut added = false;
        for &v in &pockets {
            if is_simple(&block_around(grid, &ball, v)) {
                ball[v] = true;
                added = true;
            }
        }
        if !added && !open_pockets(grid, &mut ball, &pockets, &label, &reaches_border) {
            pockets.iter().for_each(|&v| ball[v] = true);
        }
    }
}

/// Opens each pocket (a region of `label` that does not reach the border) that holds one of
/// `pockets` by removing a ball voxel face to face with it and with the outside, when the
/// ball can lose that voxel without a change of topology. False when no pocket could be
/// opened.
fn open_pockets(
    grid: &Grid,
    ball: &mut [bool],
    pockets: &[usize],
    label: &[u32],
    reaches_border: &[bool],
) -> bool {
    let mut opened = vec![false; reaches_border.len()];
    for &v in pockets {
        let region = label[v] as usize;
        if opened[region] {
            continue;
        }
        // Voxels removed in this round are outside too, but need not be counted so.
        let outside = |ball: &[bool], n: usize| !ball[n] && reaches_border[label[n] as usize];
        let opening = face_neighbours(grid, v).find(|&y| {
            ball[y]
                && face_neighbours(grid, y).any(|n| outside(ball, n))
                && removable(grid, ball, y)
        });
        if let Some(y) = opening {
            ball[y] = false;
            opened[region] = true;
        }
    }
    opened.contains(&true)
}

/// Whether the ball can lose voxel `v` (one of its own) without a change of topology.
fn removable(grid: &Grid, ball: &mut [bool], v: usize) -> bool {
    ball[v] = false;
    let simple = is_simple(&block_around(grid, ball, v));
    ball[v] = true;
    simple
}

/// Labels of the face-connected regions outside `ball`, and whether each reaches the border.
fn outside_regions(grid: &Grid, ball: &[bool]) -> (Vec<u32>, Vec<bool>) {
    let (label, sizes) = flood_fill(grid, |v| !ball[v], &FACE_OFFSETS);
    let mut reaches_border = vec![false; sizes.len()];
    for v in 0..grid.len() {
        if !ball[v] && grid.on_border(grid.cell(v)) {
            reaches_border[label[v] as usize] = true;
        }
    }
    (label, reaches_border)
}

fn face_neighbours(grid: &Grid, v: usize) -> impl Iterator<Item = usize> + '_ {
    let cell = grid.cell(v);
    FACE_OFFSETS
        .iter()
        .filter_map(move |o| grid.offset(cell, *o))
}

/// `piece` with every 26-connected outside region that does not reach the border filled.
fn fill_cavities(grid: &Grid, piece: &[bool]) -> (Vec<bool>, usize) {
    let offsets: Vec<[i64; 3]> = neighbour_offsets().collect();
    let (label, sizes) = flood_fill(grid, |v| !piece[v], &offsets);
    let mut reaches_border = vec![false; sizes.len()];
    for v in 0..grid.len() {
        if !piece[v] && grid.on_border(grid.cell(v)) {
            reaches_border[label[v] as usize] = true;
        }
    }
    let mut filled = 0;
    let solid = (0..grid.len())
        .map(|v| {
            let enclosed = !piece[v] && !reaches_border[label[v] as usize];
            filled += usize::from(enclosed);
            piece[v] || enclosed
        })
        .collect();
    (solid, filled)
}

/// Steps (face to face) from each voxel of `solid` to the nearest voxel outside it.
fn depth_layers(grid: &Grid, solid: &[bool]) -> Vec<u32> {
    let mut depth = vec![u32::MAX; grid.len()];
    let mut queue = VecDeque::new();
    for v in 0..grid.len() {
        if !solid[v] {
            depth[v] = 0;
            queue.push_back(v);
        }
    }
    while let Some(v) = queue.pop_front() {
        let cell = grid.cell(v);
        for offset in &FACE_OFFSETS {
            if let Some(n) = grid.offset(cell, *offset) {
                if depth[n] == u32::MAX {
                    depth[n] = depth[v] + 1;
                    queue.push_back(n);
                }
            }
        }
    }
    depth
}

/// The 3x3x3 block of `set` around `v` (outside the grid counts as not in the set).
fn block_around(grid: &Grid, set: &[bool], v: usize) -> Block {
    let cell = grid.cell(v);
    std::array::from_fn(|n| {
        let offset = [n as i64 % 3 - 1, (n as i64 / 3) % 3 - 1, n as i64 / 9 - 1];
        grid.offset(cell, offset).is_some_and(|m| set[m])
    })
}

/// Grows a ball inside `solid` from its deepest voxel (lowest index among equals), taking
/// deeper candidates first (then lower index) and only simple ones. Face neighbours of a
/// joining voxel become candidates; one that was not simple is tried again whenever any
/// voxel around it joins.
fn grow_ball(grid: &Grid, solid: &[bool], depth: &[u32]) -> Vec<bool> {
    let mut ball = vec![false; grid.len()];
    let Some(seed) = (0..grid.len())
        .filter(|&v| solid[v])
        .max_by_key(|&v| (depth[v], Reverse(v)))
    else {
        return ball;
    };
    let mut queued = vec![false; grid.len()];
    let mut rejected = vec![false; grid.len()];
    let mut heap = BinaryHeap::new();
    heap.push((depth[seed], Reverse(seed)));
    queued[seed] = true;
    let offsets: Vec<[i64; 3]> = neighbour_offsets().collect();
    while let Some((_, Reverse(v))) = heap.pop() {
        queued[v] = false;
        if ball[v] || (v != seed && !is_simple(&block_around(grid, &ball, v))) {
            rejected[v] = !ball[v];
            continue;
        }
        ball[v] = true;
        let cell = grid.cell(v);
        for offset in &offsets {
            let face = offset.iter().map(|c| c.abs()).sum::<i64>() == 1;
            if let Some(n) = grid.offset(cell, *offset) {
                if solid[n] && !ball[n] && !queued[n] && (face || rejected[n]) {
                    queued[n] = true;
                    heap.push((depth[n], Reverse(n)));
                }
            }
        }
    }
    ball
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A box of voxels with `bumps` voxels on its faces, each with the box voxel under it taken
    /// out: the bump meets the box along edges, the voxel under it is a pocket that meets the
    /// outside only along edges.
    fn box_with_pockets(grid: &Grid, bumps: &[[usize; 3]]) -> (Vec<bool>, Vec<usize>) {
        let mut ball: Vec<bool> = (0..grid.len())
            .map(|v| grid.cell(v).iter().all(|&c| (2..10).contains(&c)))
            .collect();
        let mut pockets = Vec::new();
        for &bump in bumps {
            let inward = bump.map(|c| match c {
                1 => 2,
                10 => 9,
                c => c,
            });
            ball[grid.index(bump)] = true;
            ball[grid.index(inward)] = false;
            pockets.push(grid.index(inward));
        }
        (ball, pockets)
    }

    #[test]
    fn every_pocket_is_closed_in_place_and_the_ball_stays_one_piece() {
        let grid = Grid::around(DVec3::ZERO, DVec3::splat(7.0), 1.0);
        assert_eq!(grid.dims, [12; 3]);
        // Two pockets on each of the six faces.
        let bumps: Vec<[usize; 3]> = [4, 7]
            .into_iter()
            .flat_map(|c| {
                [
                    [1, c, 5],
                    [10, c, 5],
                    [c, 1, 5],
                    [c, 10, 5],
                    [5, c, 1],
                    [c, 5, 10],
                ]
            })
            .collect();
        let (ball, pockets) = box_with_pockets(&grid, &bumps);
        let (label, reaches_border) = outside_regions(&grid, &ball);
        assert!(pockets.iter().all(|&v| !reaches_border[label[v] as usize]));
        let closed = close_pockets(&grid, &ball);
        let (label, reaches_border) = outside_regions(&grid, &closed);
        let left = (0..grid.len())
            .filter(|&v| !closed[v] && !reaches_border[label[v] as usize])
            .count();
        assert_eq!(left, 0, "pocket voxels left");
        let near_a_pocket = |v: usize| {
            pockets.contains(&v) || face_neighbours(&grid, v).any(|n| pockets.contains(&n))
        };
        let elsewhere = (0..grid.len())
            .filter(|&v| closed[v] != ball[v] && !near_a_pocket(v))
            .count();
        assert_eq!(elsewhere, 0, "voxels changed away from the pockets");
        // The ball's voxels connect through faces, edges and corners.
        let offsets: Vec<[i64; 3]> = neighbour_offsets().collect();
        let (_, pieces) = flood_fill(&grid, |v| closed[v], &offsets);
        assert_eq!(pieces.len(), 1, "the ball stays one piece");
    }
}
