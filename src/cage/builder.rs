//! Assembles the cage: chains of cross-sections (with caps), then the junction hubs.
//!
//! Vertex ids are handed out in a fixed structural order (chains in hub and link order, each
//! chain's rings outward, its cap, then each hub's vertices), so the face arrays depend only on
//! the cage skeleton's structure, the link order around each junction and the densities.

use super::faces;
use super::hub::{ring_centroid, Hub, HubFrame};
use super::layout::{BodyLayout, Chain, ChainEnd, Part};
use super::rays::{BoneSegments, CastResult, RayCaster};
use super::{Cage, CageError, CageOptions, CageStats, VertexOrigin, VertexPart};
use crate::progress::Progress;
use crate::raycast::TriangleBvh;
use crate::skeleton::CageSkeleton;
use glam::DVec3;
use rayon::prelude::*;

/// Steps towards the junction centre that a palm ring ray's origin outside the skin takes.
const FLAT_RING_STEPS: usize = 8;
/// Shift steps tried for a junction link's first cross-section, as fractions of its bone.
const SHIFT_STEPS: [f64; 10] = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45];
/// How much nearer another limb's bone may be before a shifted section counts as off its limb.
const OWN_LIMB_SLACK: f64 = 0.05;
/// A finger's first section is on the finger's wall where the skin under each of its rays
/// faces across the bone: the cosine of the skin normal with the bone at most this (60
/// degrees off the bone at least), not up the slope of a web.
const FINGER_WALL_COSINE: f64 = 0.5;
/// A palm's half-angle ray turns towards the silhouette in steps of this angle, at most
/// [`SILHOUETTE_STEPS`] of them, then halves the last step [`SILHOUETTE_HALVINGS`] times.
const SILHOUETTE_STEP_DEGREES: f64 = 5.0;
const SILHOUETTE_STEPS: usize = 9;
const SILHOUETTE_HALVINGS: usize = 12;

/// A cross-section's orthonormal frame: vertex `j` lies in direction `cos(a) u + sin(a) w`,
/// `a = 2 pi j / d_c`, counter-clockwise around `axis`.
#[derive(Debug, Clone, Copy)]
struct Frame {
    axis: DVec3,
    u: DVec3,
    w: DVec3,
}

impl Frame {
    /// The frame around `axis` whose `w` is `towards` made perpendicular to it.
    fn around(axis: DVec3, towards: DVec3) -> Frame {
        let axis = axis.normalize_or(DVec3::Z);
        let w = (towards - axis * towards.dot(axis)).normalize_or(axis.any_orthonormal_vector());
        Frame {
            axis,
            u: w.cross(axis),
            w,
        }
    }

    fn direction(&self, j: u32, count: u32) -> DVec3 {
        let angle = std::f64::consts::TAU * j as f64 / count as f64;
        self.u * angle.cos() + self.w * angle.sin()
    }
}

/// A ring as a junction sees it: ids counter-clockwise around the junction-outward axis.
#[derive(Debug, Clone, Copy)]
struct RingView {
    first: u32,
    /// The chain runs into the junction, so its ring order is reversed.
    reversed: bool,
}

impl RingView {
    fn id(&self, j: u32, count: u32) -> u32 {
        let j = j % count;
        self.first
            + if self.reversed {
                (count - j) % count
            } else {
                j
            }
    }
}

/// One ray to cast for a vertex.
#[derive(Clone, Copy)]
struct Ray<'m> {
    origin: DVec3,
    direction: DVec3,
    across: DVec3,
    allowed: &'m [bool],
    source: usize,
    part: VertexPart,
}

/// One planned cross-section of a chain.
#[derive(Debug, Clone, Copy)]
struct Section {
    centre: DVec3,
    frame: Frame,
    source: usize,
}

pub struct Builder<'a> {
    bvh: &'a TriangleBvh,
    skeleton: &'a CageSkeleton,
    options: &'a CageOptions,
    layout: &'a BodyLayout,
    bones: BoneSegments,
    bone_nodes: Vec<[usize; 2]>,
    /// Per bone, the canonical segment it lies in; per segment, its end nodes.
    segment_of_bone: Vec<usize>,
    segment_ends: Vec<Vec<usize>>,
    /// Per node, the bones that touch it.
    bones_at: Vec<Vec<usize>>,
    hubs: Vec<Hub>,
    /// Per hub and link: the chain that starts (false) or ends (true) there.
    chain_of_link: Vec<Vec<Option<(usize, bool)>>>,
    frames: Vec<Option<HubFrame>>,
    views: Vec<Vec<Option<RingView>>>,
    positions: Vec<DVec3>,
    origins: Vec<VertexOrigin>,
    triangles: Vec<[u32; 3]>,
    stats: CageStats,
}

impl<'a> Builder<'a> {
    pub fn new(
        bvh: &'a TriangleBvh,
        skeleton: &'a CageSkeleton,
        layout: &'a BodyLayout,
        options: &'a CageOptions,
    ) -> Self {
        let bone_nodes = skeleton.bones();
        let segments = bone_nodes
            .iter()
            .map(|&[a, b]| [skeleton.position(a), skeleton.position(b)])
            .collect();
        let hubs = layout.hubs.clone();
        let views = hubs.iter().map(|h| vec![None; h.links.len()]).collect();
        let mut bones_at = vec![Vec::new(); skeleton.len()];
        for (b, &[p, c]) in bone_nodes.iter().enumerate() {
            bones_at[p].push(b);
            bones_at[c].push(b);
        }
        let (segment_of_bone, segment_ends) = segments_of(layout, &bone_nodes, &bones_at);
        let mut chain_of_link: Vec<Vec<Option<(usize, bool)>>> =
            hubs.iter().map(|h| vec![None; h.links.len()]).collect();
        for (c, chain) in layout.chains.iter().enumerate() {
            chain_of_link[chain.hub][chain.link] = Some((c, false));
            if let ChainEnd::Hub { hub, link } = chain.end {
                chain_of_link[hub][link] = Some((c, true));
            }
        }
        Builder {
            bvh,
            skeleton,
            options,
            layout,
            bones: BoneSegments::new(segments),
            bone_nodes,
            segment_of_bone,
            segment_ends,
            bones_at,
            frames: vec![None; hubs.len()],
            chain_of_link,
            hubs,
            views,
            positions: Vec::new(),
            origins: Vec::new(),
            triangles: Vec::new(),
            stats: CageStats::default(),
        }
    }

    pub fn build(mut self, progress: &Progress) -> Result<Cage, CageError> {
        self.frames[0] = Some(HubFrame::new(
            self.skeleton,
            &self.hubs[0],
            self.hub_centre(0),
        ));
        let chains = self.layout.chains.len();
        for (done, chain) in self.layout.chains.iter().enumerate() {
            self.build_chain(chain)?;
            progress.report("cage", 0.5 * (done + 1) as f64 / chains as f64)?;
        }
        for h in 0..self.hubs.len() {
            self.build_hub(h)?;
            progress.report("cage", 0.5 + 0.5 * (h + 1) as f64 / self.hubs.len() as f64)?;
        }
        Ok(Cage {
            positions: self.positions,
            triangles: self.triangles,
            origins: self.origins,
            stats: self.stats,
        })
    }

    fn d_c(&self) -> u32 {
        self.options.cross_section
    }

    /// The centroid of the hub's ring nodes if it is inside the skin, else its first junction.
    fn hub_centre(&self, h: usize) -> DVec3 {
        let centroid = ring_centroid(self.skeleton, &self.hubs[h]);
        if self.bvh.contains(centroid) {
            centroid
        } else {
            self.skeleton.position(self.hubs[h].primary())
        }
    }

    /// Bones of the canonical segments that end at `nodes` or at a node one segment away
    /// from them: the bones a vertex placed from those nodes may land nearest to. With
    /// per-bone sections every bone is its own segment: the bones touching `nodes` or their
    /// neighbours.
    fn bones_near(&self, nodes: &[usize]) -> Vec<bool> {
        let mut near_segment = vec![false; self.segment_ends.len()];
        let mut near_node: Vec<usize> = Vec::new();
        for &n in nodes {
            near_node.push(n);
            for &b in &self.bones_at[n] {
                near_node.extend(&self.segment_ends[self.segment_of_bone[b]]);
            }
        }
        for n in near_node {
            for &b in &self.bones_at[n] {
                near_segment[self.segment_of_bone[b]] = true;
            }
        }
        self.segment_of_bone
            .iter()
            .map(|&s| near_segment[s])
            .collect()
    }

    fn caster(&self) -> RayCaster<'_> {
        RayCaster {
            bvh: self.bvh,
            bones: &self.bones,
            options: self.options.overshoot,
        }
    }

    /// Casts a batch of rays in parallel and adds their vertices in batch order; returns their ids.
    fn cast_all(&mut self, rays: &[Ray]) -> Result<Vec<u32>, CageError> {
        let results = self.cast_rays(rays);
        self.add_vertices(rays, results)
    }

    fn cast_rays(&self, rays: &[Ray]) -> Vec<Option<CastResult>> {
        let caster = self.caster();
        rays.par_iter()
            .map(|r| {
                caster.cast(
                    r.origin,
                    r.direction,
                    r.across,
                    r.part == VertexPart::Section,
                    r.allowed,
                )
            })
            .collect()
    }

    fn add_vertices(
        &mut self,
        rays: &[Ray],
        results: Vec<Option<CastResult>>,
    ) -> Result<Vec<u32>, CageError> {
        rays.iter()
            .zip(results)
            .map(|(ray, cast)| self.add_vertex(ray, cast))
            .collect()
    }

    fn add_vertex(&mut self, ray: &Ray, cast: Option<CastResult>) -> Result<u32, CageError> {
        let cast = cast.ok_or_else(|| CageError::RayMissedSkin {
            joint: self.skeleton.name(ray.source).to_string(),
            part: ray.part,
        })?;
        self.stats.rays_cast += 1;
        self.stats.rays_replaced += usize::from(cast.replaced);
        self.stats.unresolved += usize::from(cast.unresolved);
        let id = self.positions.len() as u32;
        self.positions.push(cast.hit.point);
        self.origins.push(VertexOrigin {
            node: ray.source,
            joint: self.skeleton.joint(ray.source),
            part: ray.part,
            ray_origin: ray.origin,
            ray_direction: cast.direction,
            face: cast.hit.face,
            barycentric: cast.hit.barycentric,
        });
        Ok(id)
    }

    /// Casts every section's rays; returns each section's ring of ids.
    fn cast_sections(&mut self, sections: &[Section]) -> Result<Vec<Vec<u32>>, CageError> {
        let d_c = self.d_c();
        let masks: Vec<Vec<bool>> = sections
            .iter()
            .map(|s| self.bones_near(&[s.source]))
            .collect();
        let rays: Vec<Ray> = sections
            .iter()
            .zip(&masks)
            .flat_map(|(s, mask)| {
                (0..d_c).map(move |j| Ray {
                    origin: s.centre,
                    direction: s.frame.direction(j, d_c),
                    across: s.frame.axis,
                    allowed: mask,
                    source: s.source,
                    part: VertexPart::Section,
                })
            })
            .collect();
        let mut results = self.cast_rays(&rays);
        let caster = self.caster();
        let skipped: usize = sections
            .iter()
            .zip(&masks)
            .zip(results.chunks_mut(d_c as usize))
            .map(|((section, mask), casts)| caster.skip_cavities(section.centre, casts, mask))
            .sum();
        self.stats.rays_through_cavities += skipped;
        let ids = self.add_vertices(&rays, results)?;
        Ok(ids.chunks(d_c as usize).map(<[u32]>::to_vec).collect())
    }

    /// Builds the tube of one chain of the layout, from its hub link outward.
    fn build_chain(&mut self, chain: &Chain) -> Result<(), CageError> {
        let (h, nodes, end) = (chain.hub, &chain.nodes, chain.end);
        let start = self.hubs[h].links[chain.link];
        let before = self.skeleton.position(start.inner);
        let after = match end {
            ChainEnd::Hub { hub, link } => {
                Some(self.skeleton.position(self.hubs[hub].links[link].inner))
            }
            ChainEnd::Cap => None,
        };
        let normal = self.frames[h].as_ref().map_or(DVec3::Z, |f| f.normal);
        let mut sections = self.plan_sections(chain, before, after, normal);
        let end_centre = match end {
            ChainEnd::Hub { hub, .. } => Some(self.hub_centre(hub)),
            ChainEnd::Cap => None,
        };
        self.shift_junction_sections(chain, &mut sections, self.hub_centre(h), end_centre);
        let sources: Vec<usize> = chain.boundaries.iter().map(|&i| nodes[i]).collect();
        self.assign_nearest_sources(&sources, &mut sections);
        if let ChainEnd::Hub { hub, .. } = end {
            if self.skeleton.is_palm(self.hubs[hub].primary()) {
                let palm = HubFrame::new(self.skeleton, &self.hubs[hub], self.hub_centre(hub));
                twist_towards(&mut sections, palm.normal);
            }
        }
        let rings = self.cast_sections(&sections)?;
        for pair in rings.windows(2) {
            faces::strip(&mut self.triangles, &pair[0], &pair[1]);
        }
        self.views[h][chain.link] = Some(RingView {
            first: rings[0][0],
            reversed: false,
        });
        let last = sections[sections.len() - 1];
        let last_ring = rings[rings.len() - 1].clone();
        match end {
            ChainEnd::Cap => self.build_cap(nodes[nodes.len() - 1], &last, &last_ring),
            ChainEnd::Hub { hub, link } => {
                self.views[hub][link] = Some(RingView {
                    first: last_ring[0],
                    reversed: true,
                });
                let mut frame = HubFrame::new(self.skeleton, &self.hubs[hub], self.hub_centre(hub));
                // The junction sees the chain's last ring from the other side: its w is -w.
                if frame.normal.dot(-last.frame.w) < 0.0 {
                    frame = frame.flip(self.skeleton, &self.hubs[hub]);
                }
                self.frames[hub] = Some(frame);
                Ok(())
            }
        }
    }

    /// Sections at every boundary of the chain and `w d_b - 1` more inside each span of
    /// weight `w` between boundaries, spread by arc length along the chain's bones (with
    /// per-bone sections every joint is a boundary: `d_b - 1` inside every bone). Frames are
    /// carried along the chain from the junction plane's normal.
    fn plan_sections(
        &self,
        chain: &Chain,
        before: DVec3,
        after: Option<DVec3>,
        normal: DVec3,
    ) -> Vec<Section> {
        let nodes = &chain.nodes;
        let p: Vec<DVec3> = nodes.iter().map(|&n| self.skeleton.position(n)).collect();
        let m = p.len() - 1;
        let d_b = self.options.bone_sections;
        // A chain's first section is perpendicular to its first bone (the junction side is
        // not part of the limb), inner joints use the bisector, the last section its bone.
        let bisector = |a: DVec3, b: DVec3| a.normalize_or_zero() + b.normalize_or_zero();
        let node_axis = |i: usize| -> DVec3 {
            match (i, after) {
                (0, _) if m > 0 => p[1] - p[0],
                (0, Some(a)) => bisector(p[0] - before, a - p[0]),
                (0, None) => p[0] - before,
                (i, _) if i < m => bisector(p[i] - p[i - 1], p[i + 1] - p[i]),
                (i, _) => p[i] - p[i - 1],
            }
        };
        let intervals: u32 = chain.weights.iter().map(|w| w * d_b).sum();
        let mut sections = Vec::with_capacity(intervals as usize + 1);
        let mut frame = Frame::around(node_axis(0), normal);
        sections.push(Section {
            centre: p[0],
            frame,
            source: nodes[0],
        });
        for (span, &weight) in chain.boundaries.windows(2).zip(&chain.weights) {
            let (from, to) = (span[0], span[1]);
            let count = weight * d_b;
            for (centre, bone) in along_polyline(&p[from..=to], count) {
                frame = Frame::around(p[from + bone + 1] - p[from + bone], frame.w);
                sections.push(Section {
                    centre,
                    frame,
                    source: nodes[from],
                });
            }
            frame = Frame::around(node_axis(to), frame.w);
            sections.push(Section {
                centre: p[to],
                frame,
                source: nodes[to],
            });
        }
        sections
    }

    /// Slides a chain's junction-side sections along their bone until every ray lands on the
    /// chain's own limb, and spreads the first and last bone's inner sections accordingly. Only
    /// links that turn away from the junction are slid (a limb leaving the torso sideways, like
    /// the thighs and arms); a chain that continues the junction's direction (the spine, the
    /// neck) keeps its sections at the joints. `start_centre` and `end_centre` are the centres
    /// of the junctions at the chain's ends.
    fn shift_junction_sections(
        &self,
        chain: &Chain,
        sections: &mut [Section],
        start_centre: DVec3,
        end_centre: Option<DVec3>,
    ) {
        let nodes = &chain.nodes;
        if nodes.len() < 2 {
            return;
        }
        let own = self.chain_bones(nodes);
        let d_b = self.options.bone_sections as usize;
        let first_span = d_b * chain.weights[0] as usize;
        let last_span = d_b * chain.weights[chain.weights.len() - 1] as usize;
        let last = sections.len() - 1;
        let b = &chain.boundaries;
        let p = |i: usize| self.skeleton.position(nodes[i]);
        let from_a_palm = self.skeleton.is_palm(self.hubs[chain.hub].primary());
        if from_a_palm || turns_away(start_centre, p(0), p(b[1])) {
            let start = (sections[0].centre, sections[first_span].centre);
            let t = self.free_shift(&sections[0], start.1 - start.0, &own, from_a_palm);
            respace(
                &mut sections[..=first_span],
                start.0.lerp(start.1, t),
                start.1,
            );
        }
        let m = b.len() - 1;
        if end_centre.is_some_and(|c| turns_away(c, p(b[m]), p(b[m - 1]))) {
            let end = (sections[last].centre, sections[last - last_span].centre);
            let t = self.free_shift(&sections[last], end.1 - end.0, &own, false);
            respace_reversed(
                &mut sections[last - last_span..],
                end.0.lerp(end.1, t),
                end.1,
            );
        }
    }

    /// The direction from the junction centre to a side's centre vertex: the direction
    /// deep inside the side's loop as seen from the centre (in the loop's azimuthal projection
    /// around `normal`, see [`deepest_point`]), so the rings slerped
    /// towards it nest around it. A loop need not be centred on `normal`: a big belly tilts
    /// the spine's sections so that their front dips down to the pelvis, and the loop of the
    /// pelvis front is notched there.
    fn fan_axis(&self, frame: &HubFrame, boundary: &[Spoke], normal: DVec3) -> DVec3 {
        let across = (frame.reference - normal * frame.reference.dot(normal))
            .normalize_or(normal.any_orthonormal_vector());
        let (e1, e2) = (across, normal.cross(across));
        let polygon: Vec<[f64; 2]> = boundary
            .iter()
            .map(|s| {
                let d = (self.positions[s.id as usize] - frame.centre).normalize_or(normal);
                let (polar, azimuth) = (
                    d.dot(normal).clamp(-1.0, 1.0).acos(),
                    d.dot(e2).atan2(d.dot(e1)),
                );
                [polar * azimuth.cos(), polar * azimuth.sin()]
            })
            .collect();
        match deepest_point(&polygon) {
            Some([x, y]) => {
                let (polar, azimuth) = (x.hypot(y), y.atan2(x));
                (normal * polar.cos() + (e1 * azimuth.cos() + e2 * azimuth.sin()) * polar.sin())
                    .normalize_or(normal)
            }
            None => normal,
        }
    }

    /// Whether link `link` of hub `h` continues the junction's direction (the spine, the neck)
    /// instead of turning away from it: the links whose first section
    /// [`Builder::shift_junction_sections`] leaves at its joint (a one-node chain included).
    fn link_continues(&self, h: usize, link: usize) -> bool {
        let p = |n: usize| self.skeleton.position(n);
        let (ring, next) = self.chain_at(h, link);
        next.is_none_or(|next| !turns_away(self.hub_centre(h), p(ring), p(next)))
    }

    /// The ring node of link `link` of hub `h` and the chain's next section boundary from it.
    fn chain_at(&self, h: usize, link: usize) -> (usize, Option<usize>) {
        match self.chain_of_link[h][link] {
            Some((c, false)) => {
                let chain = &self.layout.chains[c];
                let next = chain.boundaries.get(1).map(|&i| chain.nodes[i]);
                (chain.nodes[0], next)
            }
            Some((c, true)) => {
                let chain = &self.layout.chains[c];
                let b = &chain.boundaries;
                let last = b.len() - 1;
                let next = last.checked_sub(1).map(|i| chain.nodes[b[i]]);
                (chain.nodes[b[last]], next)
            }
            None => (self.hubs[h].links[link].ring_node, None),
        }
    }

    /// Each section belongs to the chain joint nearest to its centre (after any shifts); a
    /// section midway between two joints belongs to the first, whatever the rounding.
    fn assign_nearest_sources(&self, nodes: &[usize], sections: &mut [Section]) {
        for section in sections.iter_mut() {
            let distance = |n: usize| (self.skeleton.position(n) - section.centre).length();
            let nearest = nodes
                .iter()
                .map(|&n| distance(n))
                .fold(f64::INFINITY, f64::min);
            if let Some(&first) = nodes
                .iter()
                .find(|&&n| distance(n) <= nearest * (1.0 + 1e-9))
            {
                section.source = first;
            }
        }
    }

    /// The bones of a chain: a bone of the tree with both ends on the path is on it.
    fn chain_bones(&self, nodes: &[usize]) -> Vec<bool> {
        let mut on_chain = vec![false; self.skeleton.len()];
        nodes.iter().for_each(|&n| on_chain[n] = true);
        self.bone_nodes
            .iter()
            .map(|&[a, b]| on_chain[a] && on_chain[b])
            .collect()
    }

    /// The smallest shift (fraction of `along`) at which every ray of `section` lands nearest
    /// to the chain's own bones, and with `on_wall` where the skin faces across the section's
    /// axis ([`FINGER_WALL_COSINE`]); failing that, the shift where most rays do.
    fn free_shift(&self, section: &Section, along: DVec3, own: &[bool], on_wall: bool) -> f64 {
        let caster = self.caster();
        let mut best = (0usize, 0.0);
        let across_the_axis = |face: u32| {
            !on_wall
                || self.bvh.face_normal(face).dot(section.frame.axis).abs() <= FINGER_WALL_COSINE
        };
        for &t in &SHIFT_STEPS {
            let origin = section.centre + along * t;
            let landed = (0..self.d_c())
                .filter(|&j| {
                    let hit = caster.exit(origin, section.frame.direction(j, self.d_c()));
                    hit.is_some_and(|h| {
                        self.bones.belongs(h.point, own, OWN_LIMB_SLACK) && across_the_axis(h.face)
                    })
                })
                .count();
            if landed == self.d_c() as usize {
                return t;
            }
            if landed > best.0 {
                best = (landed, t);
            }
        }
        best.1
    }

    /// A cap at end node `end`: a ring tilted 45 degrees towards the last bone, and a tip.
    fn build_cap(
        &mut self,
        end: usize,
        last: &Section,
        last_ring: &[u32],
    ) -> Result<(), CageError> {
        let origin = self.skeleton.position(end);
        let allowed = self.bones_near(&[end]);
        let frame = last.frame;
        let d_c = self.d_c();
        let mut rays: Vec<Ray> = (0..d_c)
            .map(|j| {
                let radial = frame.direction(j, d_c);
                let direction = radial + frame.axis;
                Ray {
                    origin,
                    direction,
                    across: frame.axis.cross(radial),
                    allowed: &allowed,
                    source: end,
                    part: VertexPart::CapRing,
                }
            })
            .collect();
        rays.push(Ray {
            origin,
            direction: frame.axis,
            across: frame.u,
            allowed: &allowed,
            source: end,
            part: VertexPart::CapTip,
        });
        let mut cap_ring = self.cast_all(&rays)?;
        let tip = cap_ring.pop().unwrap_or_default();
        faces::strip(&mut self.triangles, last_ring, &cap_ring);
        faces::fan(&mut self.triangles, &cap_ring, tip);
        Ok(())
    }

    /// The junction's half-angle vertices, its front and back loops, rings and centres.
    fn build_hub(&mut self, h: usize) -> Result<(), CageError> {
        let frame = self.frames[h]
            .clone()
            .unwrap_or_else(|| HubFrame::new(self.skeleton, &self.hubs[h], self.hub_centre(h)));
        let hub = self.hubs[h].clone();
        let allowed = self.bones_near(&hub.nodes);
        let source = hub.primary();
        let d_c = self.d_c();
        let views: Vec<RingView> = frame
            .order
            .iter()
            .map(|&link| {
                self.views[h][link].unwrap_or(RingView {
                    first: 0,
                    reversed: false,
                })
            })
            .collect();
        let half_angle_rays: Vec<Ray> = (0..frame.order.len())
            .map(|k| {
                let last = self.positions[views[k].id(0, d_c) as usize];
                let first = self.positions[views[(k + 1) % views.len()].id(d_c / 2, d_c) as usize];
                Ray {
                    origin: frame.centre,
                    direction: frame.in_plane(frame.ring_gap_bisector(k, last, first)),
                    across: frame.normal,
                    allowed: &allowed,
                    source,
                    part: VertexPart::JunctionHalfAngle,
                }
            })
            .collect();
        let palm = self.skeleton.is_palm(source);
        let half_angle_rays: Vec<Ray> = if palm {
            (half_angle_rays.iter())
                .map(|r| self.towards_silhouette(r, frame.normal))
                .collect()
        } else {
            half_angle_rays
        };
        let half_angles = self.cast_all(&half_angle_rays)?;
        let [front, back] = self.junction_loops(h, &frame, &views, &half_angles);
        self.build_hub_sides(h, &frame, [&front, &back], &allowed, source, palm)
    }

    /// The front loop of junction `h` (each link's front half ring in `frame.order`, from ring
    /// index `d_c / 2` down to 0, then the half-angle vertex to the next link) and its back
    /// loop (the back half rings and half-angle vertices the other way round), both
    /// counter-clockwise seen from outside.
    fn junction_loops(
        &self,
        h: usize,
        frame: &HubFrame,
        views: &[RingView],
        half_angles: &[u32],
    ) -> [Vec<Spoke>; 2] {
        let d_c = self.d_c();
        let continues: Vec<bool> = frame
            .order
            .iter()
            .map(|&link| self.link_continues(h, link))
            .collect();
        let spoke = |id: u32, own: bool| Spoke {
            id,
            origin: if own {
                self.origins[id as usize].ray_origin
            } else {
                frame.centre
            },
        };
        let mut front = Vec::new();
        let mut back_counter_clockwise = Vec::new();
        for ((view, &half_angle), &own) in views.iter().zip(half_angles).zip(&continues) {
            front.extend((0..=d_c / 2).rev().map(|j| spoke(view.id(j, d_c), own)));
            front.push(spoke(half_angle, false));
            back_counter_clockwise.extend((d_c / 2..=d_c).map(|j| spoke(view.id(j, d_c), own)));
            back_counter_clockwise.push(spoke(half_angle, false));
        }
        let back = back_counter_clockwise.into_iter().rev().collect();
        [front, back]
    }

    /// Fills the front and back sides of junction `h` from its loops, split symmetrically on
    /// a torso junction ([`Builder::torso_mirror_axes`]).
    fn build_hub_sides(
        &mut self,
        h: usize,
        frame: &HubFrame,
        [front, back]: [&[Spoke]; 2],
        allowed: &[bool],
        source: usize,
        palm: bool,
    ) -> Result<(), CageError> {
        let (front_mirror, back_mirror) = self.torso_mirror_axes(h, frame).unzip();
        let sides = [
            (front, frame.normal, front_mirror),
            (back, -frame.normal, back_mirror),
        ];
        for (boundary, normal, mirror) in sides {
            debug_assert_eq!(boundary.len(), self.junction_loop_length(frame));
            let side = JunctionSide {
                boundary,
                normal,
                mirror,
            };
            self.build_hub_side(frame, side, allowed, source, palm)?;
        }
        Ok(())
    }

    /// The length of a junction's front (and back) loop: per link, a half ring of
    /// `d_c / 2 + 1` vertices and a half-angle vertex (see [`Builder::junction_loops`]).
    fn junction_loop_length(&self, frame: &HubFrame) -> usize {
        frame.order.len() * (self.d_c() as usize / 2 + 2)
    }

    /// The lines the front and back disks of a torso junction are split symmetrically about,
    /// or None when no link of junction `h` is a spine link (a palm, an extra junction). The
    /// lines run through the middle of the spine's half ring in each loop (its ray `d_c / 4`
    /// when `d_c` is a multiple of 4, else the middle of the quad between two rays), which lies
    /// in the body's midplane. On both disks the half on the right seen from outside with the
    /// head up is the mirror image of the other (the spine leaves the pelvis upwards and the
    /// chest downwards), so a symmetric body gets a symmetric pelvis and chest when `d_c` is a
    /// multiple of 4; otherwise the quads the lines run through (one per ring strip on the
    /// pelvis, two on the chest) keep the split from their first corner. Split from the first
    /// corner everywhere, slim_female's left breast mapped 0.755% of the diagonal off and her
    /// right one 0.709%; of the two mirror-image choices of half, this one fits the sample
    /// characters better (commit b2c25f2 gives the figures).
    fn torso_mirror_axes(
        &self,
        h: usize,
        frame: &HubFrame,
    ) -> Option<(faces::MirrorAxis, faces::MirrorAxis)> {
        let (k, spine_ends_here) = frame.order.iter().enumerate().find_map(|(k, &link)| {
            let (chain, ends_here) = self.chain_of_link[h][link]?;
            (self.layout.chains[chain].part == Part::Spine).then_some((k, ends_here))
        })?;
        let half = self.d_c() as usize / 2;
        // Link k's block of the front loop starts at k (half + 2); ring index j sits half - j in.
        let doubled_middle = 2 * k * (half + 2) + half;
        let axis = |doubled_position| faces::MirrorAxis {
            doubled_position,
            mirror_counter_clockwise: spine_ends_here,
        };
        // The back loop runs the other way round: position p there is L - 1 - p before.
        let back = 2 * (self.junction_loop_length(frame) - 1) - doubled_middle;
        Some((axis(doubled_middle), axis(back)))
    }

    /// A palm's half-angle ray (in the junction plane) turned towards `normal` or away from it
    /// until it leaves the skin where the skin faces neither way: on the hand's silhouette seen
    /// along `normal`, where the palm and back sides of the cage meet. In the plane the ray
    /// may leave a web on its palm or its back slope, so that the faces of one side reach
    /// over to the other. The ray as it is if no turn of up to
    /// `SILHOUETTE_STEPS * SILHOUETTE_STEP_DEGREES` reaches the silhouette.
    fn towards_silhouette<'r>(&self, ray: &Ray<'r>, normal: DVec3) -> Ray<'r> {
        let caster = self.caster();
        let turned = |angle: f64| Ray {
            direction: ray.direction * angle.cos() + normal * angle.sin(),
            ..*ray
        };
        let facing = |angle: f64| {
            let r = turned(angle);
            let cast = caster.cast(r.origin, r.direction, r.across, false, r.allowed)?;
            Some(self.bvh.face_normal(cast.hit.face).dot(normal) > 0.0)
        };
        let Some(start) = facing(0.0) else {
            return *ray;
        };
        let step = SILHOUETTE_STEP_DEGREES.to_radians() * if start { -1.0 } else { 1.0 };
        let mut same = 0.0;
        for k in 1..=SILHOUETTE_STEPS {
            let angle = step * k as f64;
            match facing(angle) {
                Some(side) if side == start => same = angle,
                Some(_) => {
                    let mut other = angle;
                    for _ in 0..SILHOUETTE_HALVINGS {
                        let middle = 0.5 * (same + other);
                        if facing(middle) == Some(start) {
                            same = middle;
                        } else {
                            other = middle;
                        }
                    }
                    return turned(0.5 * (same + other));
                }
                None => break,
            }
        }
        *ray
    }

    /// Fills one side of a junction: `d_r - 1` rings, then the centre vertex. Each loop vertex
    /// has a spoke of ring rays whose directions are slerped from the loop vertex's towards the
    /// side's axis (see [`Builder::fan_axis`]) and whose origins run from the spoke's origin to
    /// the junction centre. A link that continues the junction (the spine above a pelvis)
    /// starts its spokes at its own section centres: cast from a low junction centre, they
    /// would climb up the flanks past the link's first section and fold over its tube.
    fn build_hub_side(
        &mut self,
        frame: &HubFrame,
        side: JunctionSide,
        allowed: &[bool],
        source: usize,
        palm: bool,
    ) -> Result<(), CageError> {
        let (boundary, normal) = (side.boundary, side.normal);
        let rays = if palm {
            self.flat_side_rays(frame, boundary, normal, allowed, source)
        } else {
            self.fanned_side_rays(frame, boundary, normal, allowed, source)
        };
        let mut ids = self.cast_all(&rays)?;
        let centre = ids.pop().unwrap_or_default();
        let inner: Vec<Vec<u32>> = ids
            .chunks(boundary.len().max(1))
            .map(<[u32]>::to_vec)
            .collect();
        let boundary: Vec<u32> = boundary.iter().map(|s| s.id).collect();
        faces::disk(&mut self.triangles, &boundary, &inner, centre, side.mirror);
        Ok(())
    }

    /// The ring and centre rays of a junction side, fanned from the junction centre: see
    /// [`Builder::build_hub_side`].
    fn fanned_side_rays<'r>(
        &self,
        frame: &HubFrame,
        boundary: &[Spoke],
        normal: DVec3,
        allowed: &'r [bool],
        source: usize,
    ) -> Vec<Ray<'r>> {
        let d_r = self.options.rings;
        let normal = self.fan_axis(frame, boundary, normal);
        let loop_directions: Vec<(DVec3, DVec3)> = boundary
            .iter()
            .map(|s| {
                (
                    s.origin,
                    (self.positions[s.id as usize] - s.origin).normalize_or(normal),
                )
            })
            .collect();
        let mut rays = Vec::with_capacity((d_r as usize - 1) * boundary.len() + 1);
        for level in 1..d_r {
            let t = level as f64 / d_r as f64;
            rays.extend(loop_directions.iter().map(|&(o, d)| Ray {
                origin: o.lerp(frame.centre, t),
                direction: slerp(d, normal, t),
                across: normal.cross(d).normalize_or(frame.reference),
                allowed,
                source,
                part: VertexPart::JunctionRing,
            }));
        }
        rays.push(Ray {
            origin: frame.centre,
            direction: normal,
            across: frame.reference,
            allowed,
            source,
            part: VertexPart::JunctionCentre,
        });
        rays
    }

    /// Where a loop vertex of a palm junction side sits in the junction plane: a vertex of a
    /// link's ring keeps only its offset across the link (in the plane, perpendicular to the
    /// direction from the centre to its section's centre), so each ring half lies on one
    /// segment across its finger and the loop stays simple however the fingers curl; a
    /// half-angle vertex is projected as it is.
    fn flat_loop_point(&self, frame: &HubFrame, spoke: &Spoke, normal: DVec3) -> DVec3 {
        let in_plane = |q: DVec3| q - normal * (q - frame.centre).dot(normal);
        let vertex = self.positions[spoke.id as usize];
        let section = in_plane(spoke.origin);
        let radial = section - frame.centre;
        if radial.length() <= 1e-12 * (1.0 + vertex.distance(frame.centre)) {
            return in_plane(vertex);
        }
        let across = normal.cross(radial).normalize();
        section + across * (vertex - spoke.origin).dot(across)
    }

    /// The ring and centre rays of a side of a palm's junction, cast straight along the side's
    /// normal from points of the junction plane: ring `k` (1 ..= d_r - 1) from the loop placed
    /// in the plane ([`Builder::flat_loop_point`]), smoothed ([`smoothed_loop`]), and shrunk
    /// towards the centre by `1/2 + (k - 1) / (2 (d_r - 1))`, all at least halfway in: the
    /// loop runs over the fingers' first sections, beyond the webs, and the plane nearer to it
    /// lies between the fingers, outside the skin. The loop zig-zags at every web (a finger's
    /// splitting vertex beyond the web, the half-angle vertex at it, nearly on one line from
    /// the centre), and rings shrunk from it as it is pinch there into quads of almost no area
    /// (measured on the five samples' whole-body cages, the smoothing alone: 66-83
    /// intersecting pairs as built at (8,4,2), 4-21 with the smoothed loop; 303-386 and 36-115
    /// at (8,8,4)). A hand is flat, so its back is a height field over that plane
    /// and the rings land nested as they are in the plane, where rays fanned from one centre
    /// would cross between the fingers running side by side. A point of the plane outside the
    /// skin (beside a finger, past a tilted wrist) moves on towards the centre in
    /// [`FLAT_RING_STEPS`] steps until it is inside.
    fn flat_side_rays<'r>(
        &self,
        frame: &HubFrame,
        boundary: &[Spoke],
        normal: DVec3,
        allowed: &'r [bool],
        source: usize,
    ) -> Vec<Ray<'r>> {
        let d_r = self.options.rings;
        let mut rays = Vec::with_capacity((d_r as usize - 1) * boundary.len() + 1);
        let flat_loop: Vec<DVec3> = boundary
            .iter()
            .map(|s| self.flat_loop_point(frame, s, normal))
            .collect();
        let flat_loop = smoothed_loop(flat_loop, PALM_LOOP_SMOOTHING);
        for level in 1..d_r {
            let t = 0.5 + 0.5 * (level - 1) as f64 / (d_r - 1) as f64;
            rays.extend(flat_loop.iter().map(|&from| {
                let origin = (0..=FLAT_RING_STEPS)
                    .map(|k| {
                        let to_centre = k as f64 / FLAT_RING_STEPS as f64;
                        from.lerp(frame.centre, t + (1.0 - t) * to_centre)
                    })
                    .find(|&o| self.bvh.contains(o))
                    .unwrap_or(frame.centre);
                Ray {
                    origin,
                    direction: normal,
                    across: frame.reference,
                    allowed,
                    source,
                    part: VertexPart::JunctionRing,
                }
            }));
        }
        rays.push(Ray {
            origin: frame.centre,
            direction: normal,
            across: frame.reference,
            allowed,
            source,
            part: VertexPart::JunctionCentre,
        });
        rays
    }
}

/// Passes of [`smoothed_loop`] over a palm side's loop before its rings are shrunk from it.
const PALM_LOOP_SMOOTHING: usize = 3;

/// The closed polygon `points` after `passes` of smoothing, each point moved to a quarter of
/// each neighbour plus half of itself: a zig-zag flattens, a smooth loop barely moves.
fn smoothed_loop(mut points: Vec<DVec3>, passes: usize) -> Vec<DVec3> {
    let n = points.len();
    for _ in 0..passes {
        points = (0..n)
            .map(|i| 0.5 * points[i] + 0.25 * (points[(i + n - 1) % n] + points[(i + 1) % n]))
            .collect();
    }
    points
}

/// Samples per axis of the search for the point deepest inside a polygon.
const DEEPEST_POINT_SAMPLES: usize = 64;

/// A point deep inside `polygon`: the mean of the samples of a regular grid over its box that
/// lie inside it (even-odd rule), weighted by the fourth power of their distance to its edges.
/// Unlike the single deepest sample it moves continuously with the polygon, so a rotated
/// character gets the same point. The deepest sample if that mean falls outside (a strongly
/// bent polygon); `None` if no sample is inside.
fn deepest_point(polygon: &[[f64; 2]]) -> Option<[f64; 2]> {
    let (low, high) = polygon.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    let edges = || (0..polygon.len()).map(|i| (polygon[i], polygon[(i + 1) % polygon.len()]));
    let inside = |q: [f64; 2]| {
        edges()
            .filter(|(a, b)| {
                (a[1] > q[1]) != (b[1] > q[1])
                    && q[0] < a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
            })
            .count()
            % 2
            == 1
    };
    let clearance = |q: [f64; 2]| {
        edges()
            .map(|(a, b)| segment_distance(q, a, b))
            .fold(f64::INFINITY, f64::min)
    };
    let step = |k: usize, axis: usize| {
        low[axis] + (high[axis] - low[axis]) * (k as f64 + 0.5) / DEEPEST_POINT_SAMPLES as f64
    };
    let samples: Vec<(f64, [f64; 2])> = (0..DEEPEST_POINT_SAMPLES)
        .flat_map(|i| (0..DEEPEST_POINT_SAMPLES).map(move |j| [step(i, 0), step(j, 1)]))
        .filter(|&q| inside(q))
        .map(|q| (clearance(q), q))
        .collect();
    let weight: f64 = samples.iter().map(|(c, _)| c.powi(4)).sum();
    let mean = samples.iter().fold([0.0; 2], |m, (c, q)| {
        [m[0] + c.powi(4) * q[0], m[1] + c.powi(4) * q[1]]
    });
    let mean = [mean[0] / weight, mean[1] / weight];
    if weight > 0.0 && inside(mean) {
        return Some(mean);
    }
    samples
        .iter()
        .fold(None, |best: Option<(f64, [f64; 2])>, &c| {
            if best.is_some_and(|b| b.0 >= c.0) {
                best
            } else {
                Some(c)
            }
        })
        .map(|(_, q)| q)
}

/// Distance from `q` to the segment `a b` in the plane.
fn segment_distance(q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ab, aq) = ([b[0] - a[0], b[1] - a[1]], [q[0] - a[0], q[1] - a[1]]);
    let length = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if length > 0.0 {
        ((aq[0] * ab[0] + aq[1] * ab[1]) / length).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (aq[0] - t * ab[0]).hypot(aq[1] - t * ab[1])
}

/// A loop vertex of a junction side and the point its spoke of ring rays starts from.
#[derive(Debug, Clone, Copy)]
struct Spoke {
    id: u32,
    origin: DVec3,
}

/// One side of a junction: its loop (counter-clockwise seen from outside), the junction normal
/// towards it and the line its disk is split symmetrically about, if any.
struct JunctionSide<'s> {
    boundary: &'s [Spoke],
    normal: DVec3,
    mirror: Option<faces::MirrorAxis>,
}

/// Whether the bone `ring -> next` turns by more than the absorb angle from the direction
/// `centre -> ring` in which the link leaves its junction.
fn turns_away(centre: DVec3, ring: DVec3, next: DVec3) -> bool {
    let link = (ring - centre).normalize_or_zero();
    let bone = (next - ring).normalize_or_zero();
    link.dot(bone) < super::hub::ABSORB_TURN_DEGREES.to_radians().cos()
}

/// Turns the sections' frames about their axes, by nothing at the first and more towards the
/// last, until the last one's `w` is parallel to `normal` (either way): the ring of a forearm
/// then splits at the palm junction's plane into its back-of-hand and palm halves, as a ring
/// must at any junction, though its frame came along the arm from the chest's plane.
fn twist_towards(sections: &mut [Section], normal: DVec3) {
    let Some(last) = sections.last().map(|s| s.frame) else {
        return;
    };
    let target = normal - last.axis * normal.dot(last.axis);
    if target.length() <= 1e-12 {
        return;
    }
    let target = target * target.dot(last.w).signum();
    let angle = last
        .axis
        .cross(last.w)
        .dot(target)
        .atan2(last.w.dot(target));
    let steps = (sections.len() - 1).max(1) as f64;
    for (i, section) in sections.iter_mut().enumerate() {
        let (sin, cos) = (angle * i as f64 / steps).sin_cos();
        let f = section.frame;
        let w = f.w * cos + f.axis.cross(f.w) * sin;
        section.frame = Frame {
            axis: f.axis,
            u: w.cross(f.axis),
            w,
        };
    }
}

/// Moves the first section to `from` and spreads the following ones evenly up to `to`.
fn respace(sections: &mut [Section], from: DVec3, to: DVec3) {
    let n = (sections.len() - 1) as f64;
    for (i, s) in sections.iter_mut().enumerate() {
        s.centre = from.lerp(to, i as f64 / n);
    }
}

/// Like [`respace`] for a bone that ends at the junction: the last section moves to `from`.
fn respace_reversed(sections: &mut [Section], from: DVec3, to: DVec3) {
    let n = (sections.len() - 1) as f64;
    for (i, s) in sections.iter_mut().rev().enumerate() {
        s.centre = from.lerp(to, i as f64 / n);
    }
}

/// Spherical interpolation of unit vectors.
fn slerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    let cos = a.dot(b).clamp(-1.0, 1.0);
    let angle = cos.acos();
    if angle < 1e-9 {
        return a.lerp(b, t).normalize_or(a);
    }
    let sin = angle.sin();
    if sin < 1e-9 {
        let side = a.any_orthonormal_vector();
        return (a * (std::f64::consts::PI * t).cos() + side * (std::f64::consts::PI * t).sin())
            .normalize();
    }
    (a * ((1.0 - t) * angle).sin() / sin + b * (t * angle).sin() / sin).normalize()
}

/// The `count - 1` points that cut the polyline `p` into `count` pieces of equal arc length,
/// each with the index of the bone (`p[i] -> p[i + 1]`) it lies on. A single bone is cut
/// by plain interpolation, so per-bone sections land exactly where they always did.
fn along_polyline(p: &[DVec3], count: u32) -> Vec<(DVec3, usize)> {
    let bones = p.len() - 1;
    if bones == 1 {
        return (1..count)
            .map(|s| (p[0].lerp(p[1], s as f64 / count as f64), 0))
            .collect();
    }
    let lengths: Vec<f64> = p.windows(2).map(|w| w[0].distance(w[1])).collect();
    let total: f64 = lengths.iter().sum();
    let mut points = Vec::with_capacity(count as usize);
    let (mut bone, mut start) = (0, 0.0);
    for s in 1..count {
        let target = total * s as f64 / count as f64;
        while bone + 1 < bones && start + lengths[bone] < target {
            start += lengths[bone];
            bone += 1;
        }
        let t = if lengths[bone] > 0.0 {
            ((target - start) / lengths[bone]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        points.push((p[bone].lerp(p[bone + 1], t), bone));
    }
    points
}

/// Per bone, the canonical segment of the layout it lies in (bones joined at a chain joint
/// that is not a section boundary share one), and per segment the nodes at its ends.
fn segments_of(
    layout: &BodyLayout,
    bone_nodes: &[[usize; 2]],
    bones_at: &[Vec<usize>],
) -> (Vec<usize>, Vec<Vec<usize>>) {
    let mut inside = vec![false; bones_at.len()];
    for chain in &layout.chains {
        chain.nodes.iter().for_each(|&n| inside[n] = true);
        chain
            .boundaries
            .iter()
            .for_each(|&i| inside[chain.nodes[i]] = false);
    }
    let mut segment_of_bone = vec![usize::MAX; bone_nodes.len()];
    let mut segment_ends = Vec::new();
    for first in 0..bone_nodes.len() {
        if segment_of_bone[first] != usize::MAX {
            continue;
        }
        let id = segment_ends.len();
        let mut ends = Vec::new();
        let mut stack = vec![first];
        segment_of_bone[first] = id;
        while let Some(b) = stack.pop() {
            for n in bone_nodes[b] {
                if !inside[n] {
                    ends.push(n);
                    continue;
                }
                for &next in &bones_at[n] {
                    if segment_of_bone[next] == usize::MAX {
                        segment_of_bone[next] = id;
                        stack.push(next);
                    }
                }
            }
        }
        ends.sort_unstable();
        ends.dedup();
        segment_ends.push(ends);
    }
    (segment_of_bone, segment_ends)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn polygon(n: usize, radius: impl Fn(usize) -> f64) -> Vec<DVec3> {
        (0..n)
            .map(|i| {
                let a = TAU * i as f64 / n as f64;
                radius(i) * DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect()
    }

    fn radii(points: &[DVec3]) -> (f64, f64) {
        points.iter().fold((f64::INFINITY, 0.0), |(lo, hi), p| {
            (lo.min(p.length()), hi.max(p.length()))
        })
    }

    #[test]
    fn smoothing_flattens_a_zig_zag_loop_and_keeps_a_round_one_round() {
        let star = polygon(36, |i| if i % 2 == 0 { 1.0 } else { 0.5 });
        let smoothed = smoothed_loop(star.clone(), PALM_LOOP_SMOOTHING);
        let (lo, hi) = radii(&smoothed);
        assert!(hi - lo < 0.01 * hi, "the zig-zag is gone: radii {lo}..{hi}");
        let centroid = |p: &[DVec3]| p.iter().sum::<DVec3>() / p.len() as f64;
        assert!(centroid(&smoothed).distance(centroid(&star)) < 1e-12);
        let round = polygon(36, |_| 1.0);
        let (lo, hi) = radii(&smoothed_loop(round.clone(), PALM_LOOP_SMOOTHING));
        let shrink = (0.5 + 0.5 * (TAU / 36.0).cos()).powi(PALM_LOOP_SMOOTHING as i32);
        assert!(
            hi - lo < 1e-12 && (lo - shrink).abs() < 1e-12,
            "a round loop stays round, shrunk by {shrink}: {lo}..{hi}"
        );
        assert_eq!(smoothed_loop(round.clone(), 0), round);
    }
}
