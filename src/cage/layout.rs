//! The body layout between the rig and the cage: which canonical part of a humanoid body each
//! chain of the cage skeleton is (spine, neck and head, left and right arm, left and right leg,
//! extra limbs), found from the geometry alone, never from joint names or the joint order.
//!
//! - The **pelvis** is the hub ([`super::hub`]) at the cage root; the **spine** is its chain to
//!   another hub, the **chest** (the longest such chain when there are several).
//! - "Up" runs from the pelvis to the chest. The **legs** are the two pelvis chains ending in a
//!   cap whose tips lie lowest along up, below the pelvis; the **neck** is the chest chain whose
//!   tip lies highest, above the chest; the **arms** are the two other capped chest chains whose
//!   tips lie farthest from the up axis.
//! - Left and right: the line between the feet (or, without legs, the hands) gives the
//!   left-right axis up to its sign; the body faces where the skin below the ankles reaches
//!   (the feet point forward), and left is up x front, as for a person seen from behind.
//! - Everything else (a tail, extra arms, chains between further hubs) is an extra limb,
//!   ordered around the up axis from the front.
//!
//! The layout orders the links of every hub (left leg, right leg, spine, left arm, right arm,
//! neck, then extra limbs; at a hub beyond the chest, the link towards the pelvis first) and
//! the hubs themselves (pelvis, chest, then hubs further out in link order), so the cage's
//! vertex order follows the body, not the rig. In the layout section scheme
//! ([`SectionScheme::Layout`]) each chain is cut into a fixed number of canonical segments
//! (spine 1, neck 1, arm 2, leg 2 or with the foot 3, extra limb 2) at its most bent joints,
//! so joints inside a segment (twist bones, extra spine joints) do not change the cage's
//! connectivity.
//!
//! Limits: a rig whose clavicles are not absorbed into the chest hub (see [`super::hub`]) has
//! arm chains of three bones, whose two segments are then cut at the more bent of shoulder and
//! elbow. A body that is not a standing humanoid (no spine between two hubs) gets a generic
//! layout: every chain an extra limb, ordered by the rig. Without a skin below the ankles the
//! facing falls back to the rig's order of the legs.

use super::hub::{find_hubs, Hub};
use crate::skeleton::{CageSkeleton, JointKind};
use glam::DVec3;

/// How a chain is cut into cross-sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SectionScheme {
    /// `d_b` intervals per canonical segment of the body layout, placed by arc length: rigs of
    /// the same body give the same connectivity whatever joints they have inside a segment.
    #[default]
    Layout,
    /// The paper's scheme: `d_b` intervals per bone, so only rigs with the same cage skeleton
    /// structure share connectivity.
    PerBone,
}

/// A canonical part of the body. The numbers are the C API's part codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u32)]
pub enum Part {
    Pelvis = 0,
    Chest = 1,
    Spine = 2,
    Neck = 3,
    LeftArm = 4,
    RightArm = 5,
    LeftLeg = 6,
    RightLeg = 7,
    /// A limb beyond the humanoid parts (a tail, an extra arm), or a further hub.
    Extra = 8,
}

impl Part {
    /// The user's name of the part.
    pub fn name(self) -> &'static str {
        match self {
            Part::Pelvis => "pelvis",
            Part::Chest => "chest",
            Part::Spine => "spine",
            Part::Neck => "neck and head",
            Part::LeftArm => "left arm",
            Part::RightArm => "right arm",
            Part::LeftLeg => "left leg",
            Part::RightLeg => "right leg",
            Part::Extra => "extra limb",
        }
    }

    /// Canonical segments of a chain of this part in the layout scheme.
    fn segments(self) -> usize {
        match self {
            Part::Spine | Part::Neck | Part::Pelvis | Part::Chest => 1,
            _ => 2,
        }
    }

    /// Where a link of this part sits in a hub's link order.
    fn rank(self) -> u32 {
        match self {
            Part::LeftLeg => 0,
            Part::RightLeg => 1,
            Part::Spine => 2,
            Part::LeftArm => 3,
            Part::RightArm => 4,
            Part::Neck => 5,
            _ => 6,
        }
    }
}

/// Where a chain of cross-sections ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChainEnd {
    Cap,
    Hub { hub: usize, link: usize },
}

/// A chain of the cage skeleton: from a hub link's ring node outward to the next hub's ring
/// node or an end joint.
#[derive(Debug, Clone)]
pub struct Chain {
    /// The hub and link it starts from (indices into [`BodyLayout::hubs`] and its links).
    pub hub: usize,
    pub link: usize,
    /// Cage nodes from the ring node outward.
    pub nodes: Vec<usize>,
    pub end: ChainEnd,
    pub part: Part,
    /// Positions in `nodes` of the section boundaries, first and last node included (a
    /// one-node chain has just the one).
    pub boundaries: Vec<usize>,
    /// Per span between consecutive boundaries: how many times `d_b` intervals it is cut into.
    pub weights: Vec<u32>,
}

/// The body layout of a cage skeleton: hubs and their links in canonical order, the chains
/// and the part of every node.
#[derive(Debug, Clone)]
pub struct BodyLayout {
    pub hubs: Vec<Hub>,
    pub chains: Vec<Chain>,
    /// Part of each cage node (a hub node belongs to its hub's part).
    pub node_parts: Vec<Part>,
    /// Part of each hub: pelvis, chest or extra.
    pub hub_parts: Vec<Part>,
}

impl BodyLayout {
    /// The layout of `skeleton`; `skin` (its vertices) decides which way the body faces.
    pub fn new(skeleton: &CageSkeleton, skin: &[DVec3], scheme: SectionScheme) -> BodyLayout {
        BodyLayout::with_parts(skeleton, skin, scheme, &[])
    }

    /// [`BodyLayout::new`] with some parts given: each `(node, part)` makes the chain through
    /// cage node `node` that part; a chain that had the part gets the one the given chain had
    /// (so an explicit map can swap left and right).
    pub fn with_parts(
        skeleton: &CageSkeleton,
        skin: &[DVec3],
        scheme: SectionScheme,
        given: &[(usize, Part)],
    ) -> BodyLayout {
        let hubs = find_hubs(skeleton);
        let walks = walk_all(skeleton, &hubs);
        let mut parts = classify(skeleton, &hubs, &walks, skin);
        for &(node, part) in given {
            force_part(&hubs, &walks, &mut parts, node, part);
        }
        let (hubs, hub_parts) = canonical_hubs(skeleton, hubs, &walks, &parts);
        let walks = walk_all(skeleton, &hubs);
        let mut chains = Vec::new();
        let mut node_parts = vec![Part::Extra; skeleton.len()];
        for (h, hub) in hubs.iter().enumerate() {
            hub.nodes.iter().for_each(|&n| node_parts[n] = hub_parts[h]);
        }
        let mut seen: Vec<Vec<bool>> = hubs.iter().map(|h| vec![false; h.links.len()]).collect();
        for (h, hub) in hubs.iter().enumerate() {
            for link in 0..hub.links.len() {
                if seen[h][link] {
                    continue;
                }
                let (nodes, end) = walks[h][link].clone();
                if let ChainEnd::Hub { hub, link } = end {
                    seen[hub][link] = true;
                }
                let part = part_of_link(&parts, &hubs[h].links[link]);
                nodes.iter().for_each(|&n| node_parts[n] = part);
                let (boundaries, weights) = match scheme {
                    SectionScheme::PerBone => {
                        ((0..nodes.len()).collect(), vec![1; nodes.len() - 1])
                    }
                    SectionScheme::Layout => {
                        let segments = chain_segments(skeleton, &nodes, part, parts.frame);
                        segment_boundaries(skeleton, &nodes, segments)
                    }
                };
                chains.push(Chain {
                    hub: h,
                    link,
                    nodes,
                    end,
                    part,
                    boundaries,
                    weights,
                });
            }
        }
        BodyLayout {
            hubs,
            chains,
            node_parts,
            hub_parts,
        }
    }

    /// The cage's vertex count with `options` (the formula in [`crate::cage`]), without
    /// building it.
    pub fn vertex_count(&self, options: &super::CageOptions) -> usize {
        let (d_c, d_b, d_r) = (
            options.cross_section as usize,
            options.bone_sections as usize,
            options.rings as usize,
        );
        let sections: usize = self
            .chains
            .iter()
            .map(|c| c.weights.iter().map(|&w| w as usize * d_b).sum::<usize>() + 1)
            .sum();
        let ends = self
            .chains
            .iter()
            .filter(|c| c.end == ChainEnd::Cap)
            .count();
        let hubs: usize = self
            .hubs
            .iter()
            .map(|h| {
                let k = h.links.len();
                k + 2 * ((d_r - 1) * k * (d_c / 2 + 2) + 1)
            })
            .sum();
        d_c * sections + ends * (d_c + 1) + hubs
    }

    /// The body part of each joint of the rig `skeleton` was taken from (None for joints off
    /// the cage skeleton).
    pub fn joint_parts(&self, skeleton: &CageSkeleton) -> Vec<Option<Part>> {
        (0..skeleton.rig_joint_count())
            .map(|j| skeleton.node_of_joint(j).map(|n| self.node_parts[n]))
            .collect()
    }

    /// The chains' parts, in chain order: equal for two bodies whose cages correspond.
    pub fn parts(&self) -> Vec<Part> {
        self.chains.iter().map(|c| c.part).collect()
    }
}

/// Per hub and link: the chain's nodes from the ring node and where it ends.
type Walks = Vec<Vec<(Vec<usize>, ChainEnd)>>;

fn walk_all(skeleton: &CageSkeleton, hubs: &[Hub]) -> Walks {
    let mut hub_of = vec![None; skeleton.len()];
    for (h, hub) in hubs.iter().enumerate() {
        hub.nodes.iter().for_each(|&n| hub_of[n] = Some(h));
    }
    hubs.iter()
        .map(|hub| {
            hub.links
                .iter()
                .map(|l| walk_chain(skeleton, hubs, &hub_of, l.inner, l.ring_node))
                .collect()
        })
        .collect()
}

/// Walks from `ring_node` (left from hub node `inner`) to an end or the next hub.
fn walk_chain(
    skeleton: &CageSkeleton,
    hubs: &[Hub],
    hub_of: &[Option<usize>],
    inner: usize,
    ring_node: usize,
) -> (Vec<usize>, ChainEnd) {
    let mut nodes = vec![ring_node];
    let (mut previous, mut current) = (inner, ring_node);
    loop {
        if skeleton.kind(current) == JointKind::End {
            return (nodes, ChainEnd::Cap);
        }
        let next = skeleton
            .neighbours(current)
            .into_iter()
            .find(|&m| m != previous)
            .unwrap_or(previous);
        if let Some(hub) = hub_of[next] {
            let link = hubs[hub]
                .links
                .iter()
                .position(|l| l.inner == next && l.ring_node == current);
            return (
                nodes,
                ChainEnd::Hub {
                    hub,
                    link: link.unwrap_or(0),
                },
            );
        }
        nodes.push(next);
        (previous, current) = (current, next);
    }
}

/// Parts found for the links, keyed by (inner node, ring node); hubs by their primary node.
struct Parts {
    links: Vec<((usize, usize), Part)>,
    hubs: Vec<(usize, Part)>,
    /// The body frame (up, left, front) when the body is a humanoid.
    frame: Option<[DVec3; 3]>,
}

fn part_of_link(parts: &Parts, link: &super::hub::Link) -> Part {
    parts
        .links
        .iter()
        .find(|(key, _)| {
            *key == (link.inner, link.ring_node) || *key == (link.ring_node, link.inner)
        })
        .map_or(Part::Extra, |(_, p)| *p)
}

/// Makes the chain through `node` the part `part`, swapping parts with the chain that had it.
fn force_part(hubs: &[Hub], walks: &Walks, parts: &mut Parts, node: usize, part: Part) {
    let link_through = hubs.iter().zip(walks).find_map(|(hub, walks)| {
        hub.links
            .iter()
            .zip(walks)
            .find(|(_, (nodes, _))| nodes.contains(&node))
            .map(|(l, _)| (l.inner, l.ring_node))
    });
    let Some(key) = link_through else { return };
    let old = parts
        .links
        .iter()
        .find(|(k, _)| *k == key)
        .map_or(Part::Extra, |(_, p)| *p);
    if old == part {
        return;
    }
    for entry in parts.links.iter_mut() {
        if entry.1 == part {
            entry.1 = old;
        }
    }
    parts.links.retain(|(k, _)| *k != key);
    parts.links.push((key, part));
}

/// Finds pelvis, spine, chest, legs, neck and arms.
fn classify(skeleton: &CageSkeleton, hubs: &[Hub], walks: &Walks, skin: &[DVec3]) -> Parts {
    let mut parts = Parts {
        links: Vec::new(),
        hubs: Vec::new(),
        frame: None,
    };
    let Some(pelvis) = hubs.iter().position(|h| h.nodes.contains(&0)) else {
        return parts;
    };
    let p = |n: usize| skeleton.position(n);
    let arc = |nodes: &[usize]| {
        nodes
            .windows(2)
            .map(|w| p(w[0]).distance(p(w[1])))
            .sum::<f64>()
    };
    let spine = (0..hubs[pelvis].links.len())
        .filter_map(|l| match walks[pelvis][l].1 {
            ChainEnd::Hub { hub, link } if hub != pelvis => Some((l, hub, link)),
            _ => None,
        })
        .max_by(|a, b| {
            arc(&walks[pelvis][a.0].0)
                .total_cmp(&arc(&walks[pelvis][b.0].0))
                .then(b.0.cmp(&a.0))
        });
    let Some((spine_link, chest, chest_link)) = spine else {
        return parts;
    };
    let key = |h: usize, l: usize| (hubs[h].links[l].inner, hubs[h].links[l].ring_node);
    let (pelvis_at, chest_at) = (p(hubs[pelvis].primary()), p(hubs[chest].primary()));
    let up = (chest_at - pelvis_at).normalize_or(DVec3::Y);
    parts.links.push((key(pelvis, spine_link), Part::Spine));
    parts.links.push((key(chest, chest_link), Part::Spine));
    parts.hubs.push((hubs[pelvis].primary(), Part::Pelvis));
    parts.hubs.push((hubs[chest].primary(), Part::Chest));
    let tip = |h: usize, l: usize| p(*walks[h][l].0.last().unwrap_or(&hubs[h].links[l].ring_node));
    let capped = |h: usize, skip: usize| -> Vec<usize> {
        (0..hubs[h].links.len())
            .filter(|&l| l != skip && walks[h][l].1 == ChainEnd::Cap)
            .collect()
    };
    // Legs: the two lowest capped pelvis chains below the pelvis.
    let mut legs: Vec<usize> = capped(pelvis, spine_link)
        .into_iter()
        .filter(|&l| (tip(pelvis, l) - pelvis_at).dot(up) < 0.0)
        .collect();
    legs.sort_by(|&a, &b| {
        tip(pelvis, a)
            .dot(up)
            .total_cmp(&tip(pelvis, b).dot(up))
            .then(a.cmp(&b))
    });
    legs.truncate(2);
    // Neck: the highest capped chest chain above the chest; arms: the two farthest out.
    let mut chest_chains = capped(chest, chest_link);
    chest_chains.sort_by(|&a, &b| {
        tip(chest, b)
            .dot(up)
            .total_cmp(&tip(chest, a).dot(up))
            .then(a.cmp(&b))
    });
    let neck = chest_chains
        .first()
        .copied()
        .filter(|&l| (tip(chest, l) - chest_at).dot(up) > 0.0);
    let lateral = |q: DVec3| {
        let d = q - chest_at;
        (d - up * d.dot(up)).length()
    };
    let mut arms: Vec<usize> = chest_chains
        .into_iter()
        .filter(|&l| Some(l) != neck)
        .collect();
    arms.sort_by(|&a, &b| {
        lateral(tip(chest, b))
            .total_cmp(&lateral(tip(chest, a)))
            .then(a.cmp(&b))
    });
    arms.truncate(2);
    if let Some(neck) = neck {
        parts.links.push((key(chest, neck), Part::Neck));
    }
    let pair_axis = |h: usize, pair: &[usize]| match pair {
        [a, b] => {
            let d = tip(h, *a) - tip(h, *b);
            Some(d - up * d.dot(up)).filter(|d| d.length() > 0.0)
        }
        _ => None,
    };
    let Some(mut left) = pair_axis(pelvis, &legs).or_else(|| pair_axis(chest, &arms)) else {
        return parts;
    };
    left = left.normalize();
    let facing = if legs.len() == 2 {
        feet_facing(
            skeleton,
            &legs
                .iter()
                .map(|&l| &walks[pelvis][l].0[..])
                .collect::<Vec<_>>(),
            up,
            skin,
        )
    } else {
        None
    };
    // Feet reach forward: front = left x up must point where they reach.
    if facing.is_some_and(|f| f.dot(left.cross(up)) < 0.0) {
        left = -left;
    }
    let front = left.cross(up);
    parts.frame = Some([up, left, front]);
    let side = |h: usize, l: usize| (tip(h, l) - pelvis_at).dot(left);
    // A pair splits by which is further left; a single limb goes by its side of the body.
    let mut label = |h: usize, pair: &[usize], left_part: Part, right_part: Part| match pair {
        [a, b] => {
            let (l, r) = if side(h, *a) >= side(h, *b) {
                (*a, *b)
            } else {
                (*b, *a)
            };
            parts.links.push((key(h, l), left_part));
            parts.links.push((key(h, r), right_part));
        }
        [a] => {
            let part = if side(h, *a) >= 0.0 {
                left_part
            } else {
                right_part
            };
            parts.links.push((key(h, *a), part));
        }
        _ => {}
    };
    label(pelvis, &legs, Part::LeftLeg, Part::RightLeg);
    label(chest, &arms, Part::LeftArm, Part::RightArm);
    parts
}

/// Where the skin below the ankles reaches, from the ankles (horizontal, summed over feet).
fn feet_facing(
    skeleton: &CageSkeleton,
    legs: &[&[usize]],
    up: DVec3,
    skin: &[DVec3],
) -> Option<DVec3> {
    let mut reach = DVec3::ZERO;
    for nodes in legs {
        let ankle = skeleton.position(*nodes.last()?);
        let length: f64 = nodes
            .windows(2)
            .map(|w| skeleton.position(w[0]).distance(skeleton.position(w[1])))
            .sum();
        let radius = 0.25 * length;
        let (sum, count) = skin
            .iter()
            .filter(|&&q| (q - ankle).dot(up) < 0.0 && q.distance(ankle) < radius)
            .fold((DVec3::ZERO, 0usize), |(s, c), &q| (s + q - ankle, c + 1));
        if count > 0 {
            let mean = sum / count as f64;
            reach += mean - up * mean.dot(up);
        }
    }
    Some(reach).filter(|r| r.length() > 0.0)
}

/// Hubs in canonical order (pelvis, chest, then further hubs as the links reach them) with
/// their links sorted by the layout.
fn canonical_hubs(
    skeleton: &CageSkeleton,
    hubs: Vec<Hub>,
    walks: &Walks,
    parts: &Parts,
) -> (Vec<Hub>, Vec<Part>) {
    let hub_part = |h: &Hub| {
        parts
            .hubs
            .iter()
            .find(|(n, _)| *n == h.primary())
            .map_or(Part::Extra, |(_, p)| *p)
    };
    let start = hubs
        .iter()
        .position(|h| hub_part(h) == Part::Pelvis)
        .unwrap_or(0);
    let mut order = vec![start];
    let mut placed = vec![false; hubs.len()];
    placed[start] = true;
    let mut incoming: Vec<Option<usize>> = vec![None; hubs.len()];
    let mut next = 0;
    let mut sorted_links: Vec<Vec<usize>> = vec![Vec::new(); hubs.len()];
    while next < order.len() {
        let h = order[next];
        next += 1;
        let links = sort_links(skeleton, &hubs[h], incoming[h], parts);
        for &l in &links {
            if let ChainEnd::Hub { hub, link } = walks[h][l].1 {
                if !placed[hub] {
                    placed[hub] = true;
                    incoming[hub] = Some(link);
                    order.push(hub);
                }
            }
        }
        sorted_links[h] = links;
    }
    // Hubs not reached (none in a tree, kept for safety) keep their place at the end.
    for h in 0..hubs.len() {
        if !placed[h] {
            sorted_links[h] = (0..hubs[h].links.len()).collect();
            order.push(h);
        }
    }
    let result: Vec<Hub> = order
        .iter()
        .map(|&h| Hub {
            nodes: hubs[h].nodes.clone(),
            links: sorted_links[h].iter().map(|&l| hubs[h].links[l]).collect(),
        })
        .collect();
    let hub_parts = result.iter().map(hub_part).collect();
    (result, hub_parts)
}

/// A hub's links in layout order: by part rank, the link towards the pelvis first at a hub
/// beyond the chest, extra limbs around the up axis from the front.
fn sort_links(
    skeleton: &CageSkeleton,
    hub: &Hub,
    incoming: Option<usize>,
    parts: &Parts,
) -> Vec<usize> {
    let centre = skeleton.position(hub.primary());
    let angle = |l: usize| match parts.frame {
        Some([_, left, front]) => {
            let d = skeleton.position(hub.links[l].ring_node) - centre;
            d.dot(left).atan2(d.dot(front))
        }
        None => 0.0,
    };
    let key = |l: usize| {
        let part = part_of_link(parts, &hub.links[l]);
        let first = parts.frame.is_some() && part == Part::Extra && incoming == Some(l);
        (if first { 0 } else { 1 + part.rank() }, angle(l))
    };
    let mut links: Vec<usize> = (0..hub.links.len()).collect();
    if parts.frame.is_some() {
        links.sort_by(|&a, &b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(a.cmp(&b))
        });
    }
    links
}

/// A chain's canonical segments: [`Part::segments`], and one more for a leg followed past the
/// ankle (its last bone, the foot, runs more across the body's up axis than along it), so the
/// thigh and the calf keep a segment each as in a cage capped at the ankle.
fn chain_segments(
    skeleton: &CageSkeleton,
    nodes: &[usize],
    part: Part,
    frame: Option<[DVec3; 3]>,
) -> usize {
    let is_leg = matches!(part, Part::LeftLeg | Part::RightLeg);
    let foot = match (frame, nodes) {
        (Some([up, _, _]), [.., before, last]) if is_leg => {
            let bone = (skeleton.position(*last) - skeleton.position(*before)).normalize_or_zero();
            bone.dot(up).abs() < std::f64::consts::FRAC_1_SQRT_2
        }
        _ => false,
    };
    part.segments() + usize::from(foot)
}

/// Positions in `nodes` that cut the chain into `segments` canonical segments: the first and
/// last node and the `segments - 1` most bent joints between them (in chain order), each span
/// of weight 1. A chain with too few joints inside gets one span of weight `segments`: its
/// sections are spread by arc length over the whole chain.
fn segment_boundaries(
    skeleton: &CageSkeleton,
    nodes: &[usize],
    segments: usize,
) -> (Vec<usize>, Vec<u32>) {
    let last = nodes.len() - 1;
    let inner = segments.saturating_sub(1);
    let mut bends: Vec<(f64, usize)> = (1..last)
        .map(|i| {
            let p = |k: usize| skeleton.position(nodes[k]);
            let a = (p(i) - p(i - 1)).normalize_or_zero();
            let b = (p(i + 1) - p(i)).normalize_or_zero();
            (a.dot(b), i)
        })
        .collect();
    if last == 0 {
        return (vec![0], Vec::new());
    }
    if bends.len() < inner {
        return (vec![0, last], vec![segments as u32]);
    }
    bends.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut boundaries: Vec<usize> = bends[..inner].iter().map(|b| b.1).collect();
    boundaries.sort_unstable();
    boundaries.insert(0, 0);
    boundaries.push(last);
    (boundaries, vec![1; segments])
}

/// Which side of a retarget a part was found on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Template,
    Target,
}

impl Side {
    fn name(self) -> &'static str {
        match self {
            Side::Template => "template",
            Side::Target => "target",
        }
    }
}

/// Two bodies whose parts differ, so their cages cannot correspond.
#[derive(Debug, Clone, PartialEq)]
pub struct LayoutMismatch {
    pub part: Part,
    /// The side that has the part (or more of it).
    pub present_on: Side,
    /// The joints of that side's part, from the hub outward.
    pub joints: Vec<String>,
}

impl std::fmt::Display for LayoutMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let other = match self.present_on {
            Side::Template => Side::Target,
            Side::Target => Side::Template,
        };
        write!(
            f,
            "the {} has a part the {} lacks: the {} (joints {}); a retarget needs the same body parts on both sides (give end joints for the same parts, or map them with a joint map)",
            self.present_on.name(),
            other.name(),
            self.part.name(),
            self.joints.join(", ")
        )
    }
}

impl std::error::Error for LayoutMismatch {}

/// One matched part of a retarget: the part and its cage joints on each side.
#[derive(Debug, Clone, PartialEq)]
pub struct PartMatch {
    pub part: Part,
    pub template_joints: Vec<String>,
    pub target_joints: Vec<String>,
}

/// Matches the parts of two layouts chain by chain; the first part one side has and the other
/// lacks is an error.
pub fn match_layouts(
    template: (&CageSkeleton, &BodyLayout),
    target: (&CageSkeleton, &BodyLayout),
) -> Result<Vec<PartMatch>, LayoutMismatch> {
    let names = |(skeleton, layout): (&CageSkeleton, &BodyLayout), c: usize| -> Vec<String> {
        layout.chains[c]
            .nodes
            .iter()
            .map(|&n| skeleton.name(n).to_string())
            .collect()
    };
    let structure = |layout: &BodyLayout| -> Vec<(Part, Part, usize, bool)> {
        layout
            .chains
            .iter()
            .map(|c| {
                let spans: u32 = c.weights.iter().sum();
                (
                    c.part,
                    layout.hub_parts[c.hub],
                    spans as usize,
                    c.end == ChainEnd::Cap,
                )
            })
            .collect()
    };
    let (a, b) = (structure(template.1), structure(target.1));
    if a == b {
        return Ok((0..a.len())
            .map(|c| PartMatch {
                part: a[c].0,
                template_joints: names(template, c),
                target_joints: names(target, c),
            })
            .collect());
    }
    // Name the first part one side has more of; else the first chain that differs.
    for (side, (x, y), which) in [
        (Side::Template, (&a, &b), template),
        (Side::Target, (&b, &a), target),
    ] {
        for (c, entry) in x.iter().enumerate() {
            let count = |list: &[(Part, Part, usize, bool)]| {
                list.iter()
                    .filter(|e| e.0 == entry.0 && e.1 == entry.1)
                    .count()
            };
            if count(x) > count(y) {
                return Err(LayoutMismatch {
                    part: entry.0,
                    present_on: side,
                    joints: names(which, c),
                });
            }
        }
    }
    let c = (0..a.len().min(b.len()))
        .find(|&c| a[c] != b[c])
        .unwrap_or(0);
    Err(LayoutMismatch {
        part: a.get(c).map_or(Part::Extra, |e| e.0),
        present_on: Side::Template,
        joints: names(template, c),
    })
}
