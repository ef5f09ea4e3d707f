//! The parts' sharp corners kept inside the envelope. Surface nets place each vertex at the
//! mean of its crossings, so a convex corner of a part (a box's) is cut off by up to a voxel
//! and lies outside the envelope; a retarget then carries it outside the target's envelope
//! too. Each corner — a part vertex with a closed fan whose angle deficit is at least
//! [`SHARP_DEFICIT`] — left outside takes the nearest envelope vertex within [`REACH`] voxels
//! with it: that vertex goes [`MARGIN`] voxels beyond the corner along its normal (a few
//! rounds, for corners that share a vertex). Every other vertex keeps its surface-net place,
//! so the envelope is no looser away from corners. Corners near a cut are left outside:
//! covering them would close the cut in 3D.

use super::grid::Grid;
use super::surface::Surface;
use crate::io::normals::area_weighted_normals;
use crate::raycast::TriangleBvh;
use glam::DVec3;
use rayon::prelude::*;
use std::collections::HashMap;

/// Smallest angle deficit (2 pi minus the angles around the vertex, radians) of a corner: a
/// box corner has pi / 2; the sharpest vertex of the template skin (a fingertip) has 1.0, and
/// covering such vertices of a real skin (or the crumpled ones of a posed skin) only roughens
/// its envelope.
const SHARP_DEFICIT: f64 = 1.45;
/// Farthest a corner may be from the envelope vertex that covers it, in voxels.
const REACH: f64 = 1.5;
/// How far beyond the corner the covering vertex goes, in voxels.
const MARGIN: f64 = 0.25;
/// Corners this close to a cut voxel (in voxels along each axis) are left uncovered.
const CUT_CLEARANCE: usize = 3;
/// Rounds of covering (a corner whose nearest vertex went to another corner takes the next).
const ROUNDS: usize = 3;

/// Moves envelope vertices of `surface` over the sharp corners of the parts (`positions`,
/// `triangles`) it leaves outside; `cut[v]` marks the voxels cut to keep the envelope genus 0.
/// Returns the number of vertices moved.
pub(crate) fn cover_corners(
    surface: &mut Surface,
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    grid: &Grid,
    cut: &[bool],
) -> usize {
    let mut corners: Vec<DVec3> = sharp_vertices(positions, triangles)
        .into_iter()
        .map(|v| positions[v])
        .filter(|&p| !next_to_cut(grid, cut, p))
        .collect();
    if corners.is_empty() {
        return 0;
    }
    let normals = vertex_normals(surface);
    let mut moved = vec![false; surface.positions.len()];
    for _ in 0..ROUNDS {
        let Ok(bvh) = TriangleBvh::new(&surface.positions, &surface.triangles) else {
            break;
        };
        let outside: Vec<bool> = corners.par_iter().map(|&p| !bvh.contains(p)).collect();
        corners = corners
            .iter()
            .zip(&outside)
            .filter(|(_, &out)| out)
            .map(|(&p, _)| p)
            .collect();
        if corners.is_empty() {
            break;
        }
        let claims = claims(&bvh, surface, &corners, &moved, grid.voxel);
        if claims.is_empty() {
            break;
        }
        for (vertex, corner) in claims {
            let normal = normals[vertex];
            surface.positions[vertex] = corner + normal * (MARGIN * grid.voxel);
            moved[vertex] = true;
        }
    }
    moved.iter().filter(|&&m| m).count()
}

/// For each envelope vertex not yet `moved` that is the nearest corner of the face nearest
/// to some of `corners` (within reach), the farthest of those corners; in vertex order.
fn claims(
    bvh: &TriangleBvh,
    surface: &Surface,
    corners: &[DVec3],
    moved: &[bool],
    voxel: f64,
) -> Vec<(usize, DVec3)> {
    let nearest: Vec<Option<usize>> = corners
        .par_iter()
        .map(|&p| {
            let hit = bvh.closest_point_within(p, REACH * voxel)?;
            surface.triangles[hit.face as usize]
                .iter()
                .map(|&v| v as usize)
                .filter(|&v| !moved[v] && surface.positions[v].distance(p) <= REACH * voxel)
                .min_by(|&a, &b| {
                    let (da, db) = (
                        surface.positions[a].distance_squared(p),
                        surface.positions[b].distance_squared(p),
                    );
                    da.total_cmp(&db).then(a.cmp(&b))
                })
        })
        .collect();
    let mut best: HashMap<usize, (f64, DVec3)> = HashMap::new();
    for (&p, vertex) in corners.iter().zip(nearest) {
        let Some(vertex) = vertex else { continue };
        let out = p.distance_squared(surface.positions[vertex]);
        let entry = best.entry(vertex).or_insert((out, p));
        if out > entry.0 {
            *entry = (out, p);
        }
    }
    let mut claims: Vec<(usize, DVec3)> = best.into_iter().map(|(v, (_, p))| (v, p)).collect();
    claims.sort_by_key(|&(v, _)| v);
    claims
}

/// Vertices whose triangles close around them with an angle deficit of at least
/// [`SHARP_DEFICIT`], in index order.
fn sharp_vertices(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<usize> {
    let mut angles = vec![0.0; positions.len()];
    let mut edges: HashMap<[u32; 2], u32> = HashMap::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            let [pa, pb, pc] = [a, b, c].map(|v| positions[v as usize]);
            angles[a as usize] += (pb - pa).angle_between(pc - pa);
            *edges.entry([a.min(b), a.max(b)]).or_insert(0) += 1;
        }
    }
    let mut open = vec![false; positions.len()];
    for (edge, &count) in &edges {
        if count < 2 {
            edge.iter().for_each(|&v| open[v as usize] = true);
        }
    }
    let convex = convex_vertices(positions, triangles);
    (0..positions.len())
        .filter(|&v| convex[v] && !open[v] && std::f64::consts::TAU - angles[v] >= SHARP_DEFICIT)
        .collect()
}

/// Per vertex: whether it is used and all its neighbours lie behind it, against its
/// area-weighted normal (the tip of a convex cone, as a box corner; not a crease or a fold
/// of a skin that passes through itself).
fn convex_vertices(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<bool> {
    let normals = area_weighted_normals(positions, triangles);
    let mut convex = vec![false; positions.len()];
    triangles
        .iter()
        .flatten()
        .for_each(|&v| convex[v as usize] = true);
    for t in triangles {
        for k in 0..3 {
            let v = t[k] as usize;
            let p = positions[v];
            let behind = [t[(k + 1) % 3], t[(k + 2) % 3]]
                .iter()
                .all(|&n| (positions[n as usize] - p).dot(normals[v]) < 0.0);
            convex[v] &= behind;
        }
    }
    convex
}

/// True when a voxel within [`CUT_CLEARANCE`] voxels (along each axis) of the one holding
/// `p` was cut.
fn next_to_cut(grid: &Grid, cut: &[bool], p: DVec3) -> bool {
    let cell = ((p - grid.origin) / grid.voxel).floor();
    let inside = (0..3).all(|a| cell[a] >= 0.0 && (cell[a] as usize) < grid.dims[a]);
    if !inside {
        return false;
    }
    let cell = [cell.x as usize, cell.y as usize, cell.z as usize];
    let reach = CUT_CLEARANCE as i64;
    let side = 2 * reach + 1;
    (0..side.pow(3))
        .map(|n| {
            [
                n % side - reach,
                (n / side) % side - reach,
                n / (side * side) - reach,
            ]
        })
        .filter_map(|o| grid.offset(cell, o))
        .any(|v| cut[v])
}

/// Area-weighted unit normals of the surface's vertices (outward).
fn vertex_normals(surface: &Surface) -> Vec<DVec3> {
    area_weighted_normals(&surface.positions, &surface.triangles)
        .iter()
        .map(|n| n.normalize_or_zero())
        .collect()
}
