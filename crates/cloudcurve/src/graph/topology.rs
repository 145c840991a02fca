//! Parts, branches, node pairing and the per-curve fits of [`super::reconstruct_graph`].

use super::refine::{
    assign, hit_through, meeting_position, recentre, Chain, Item, Meeting, Scales,
};
use super::skeleton::Skeleton;
use super::{CurveEnd, Graph, GraphCurve, GraphParams, GraphTimings, Node, NodeKind};
use crate::emst::{components, UnionFind};
use crate::error::{NotCurveLike, Result};
use crate::linalg::principal_axes;
use crate::metrics::PolylineIndex;
use crate::neighbours::NeighbourIndex;
use crate::ordering::Ordering;
use crate::point::{add, dist, dot, norm, normalize, sub, Point, Real};
use crate::reconstruct::{
    fit_curve_of, order_curve, thin_cloud, CloudResult, CurveResult, ReconstructParams,
    ORDER_POINTS,
};
use crate::stats::median_or;
use crate::subset::{working_subset, Subset};
use rayon::prelude::*;

/// The whole network reconstruction (see the [module docs](super)).
pub(super) fn run<const D: usize>(
    points: &[Point<D>],
    params: &GraphParams,
    progress: &dyn crate::progress::Progress,
) -> Result<Graph<D>> {
    let started = std::time::Instant::now();
    // No second attempt for very thick curves: its guard against filled regions measures one
    // curve's length, and a network has none.
    let no_retry = ReconstructParams {
        thin: params.reconstruct.thin.clone().with_thick_retry(false),
        ..params.reconstruct.clone()
    };
    let rp = &no_retry;
    crate::reconstruct::validate(points, rp)?;
    let crate::frame::LocalFrame {
        centre,
        points: local,
    } = crate::frame::local_frame(points)?;
    let mut cloud = thin_cloud(&local, rp, progress)?;
    let thinning_done = std::time::Instant::now();
    progress.start("network", 1);
    let thin = &cloud.thinning.points;
    let h = cloud.params.h;
    let sample = if thin.len() > ORDER_POINTS {
        working_subset(thin, ORDER_POINTS)
    } else {
        Subset::all(thin.len())
    };
    let sample_points = sample.gather(thin);
    let parts = components(&sample_points, 2.0 * h);
    let mut curves: Vec<GraphCurve<D>> = Vec::new();
    let mut nodes: Vec<Node<D>> = Vec::new();
    // The part of each sample point (`u32::MAX`: a part too small to be a curve).
    let mut part_of = vec![u32::MAX; sample.len()];
    let mut part_count = 0;
    let largest = parts.first().map_or(0, Vec::len);
    let smallest = (params.min_part as Real).max(NOISE_PART_SHARE * largest as Real);
    for part in parts {
        if (part.len() as Real) < smallest {
            continue;
        }
        for &k in &part {
            part_of[k as usize] = part_count as u32;
        }
        let walk = sample.compose(&Subset::from_sorted(part, sample.len()));
        let found = part_curves(&local, &cloud, &walk, params)?;
        let base = curves.len();
        for mut c in found.curves {
            c.part = part_count;
            curves.push(c);
        }
        for mut n in found.nodes {
            for (ci, _) in n.curves.iter_mut() {
                *ci += base;
            }
            nodes.push(n);
        }
        part_count += 1;
    }
    let curves_done = std::time::Instant::now();
    let noise = assign_points(&cloud, &sample, &sample_points, &part_of, &mut curves)?;
    half_thickness(&local, &mut curves);
    check_supported(&cloud, &local, &noise, &mut curves)?;
    progress.finish();
    // Back to the input frame.
    for p in cloud.thinning.points.iter_mut() {
        *p = add(p, &centre);
    }
    for c in &mut curves {
        c.curve.move_by(&centre)?;
    }
    for n in &mut nodes {
        n.position = add(&n.position, &centre);
    }
    let timings = GraphTimings {
        thinning: (thinning_done - started).as_secs_f64(),
        curves: (curves_done - thinning_done).as_secs_f64(),
        assignment: curves_done.elapsed().as_secs_f64(),
    };
    Ok(Graph {
        cloud,
        curves,
        nodes,
        parts: part_count,
        noise,
        timings,
    })
}

/// Fills every curve's `half_thickness` from the kept input points assigned to it (`local`,
/// in the working frame): [`crate::metrics::half_thickness_along`].
fn half_thickness<const D: usize>(local: &[Point<D>], curves: &mut [GraphCurve<D>]) {
    for c in curves.iter_mut() {
        c.half_thickness = crate::metrics::half_thickness_along(
            &c.curve.samples,
            c.point_indices.iter().map(|&i| local[i as usize]),
        );
        c.curve.half_thickness = c.half_thickness.clone();
    }
}

/// The last check of a network (as [`crate::reconstruct`]'s of one curve, docs/METHOD.md
/// §2.8b): every curve must be supported by the kept points assigned to it, most of them near
/// it and points along nearly all of it, and at most half of the kept points may be left as
/// noise. Fills each curve's `support`.
///
/// # Errors
/// [`NotCurveLike::Unsupported`] for the first curve (or the noise) that fails.
fn check_supported<const D: usize>(
    cloud: &CloudResult<D>,
    local: &[Point<D>],
    noise: &[u32],
    curves: &mut [GraphCurve<D>],
) -> Result<()> {
    use crate::reconstruct::{judge_support, support_scales, MIN_POINTS_NEAR};
    let (distance, reach) = support_scales(cloud);
    let kept = cloud.kept.len().max(1);
    let near_any = 1.0 - noise.len() as Real / kept as Real;
    if near_any < MIN_POINTS_NEAR {
        return Err(NotCurveLike::Unsupported {
            points_near: near_any,
            distance,
            curve_covered: 1.0,
            reach,
        }
        .into());
    }
    for c in curves.iter_mut() {
        let own: Vec<Point<D>> = c.point_indices.iter().map(|&i| local[i as usize]).collect();
        let dense = c.curve.bspline().sample(crate::metrics::SUPPORT_SAMPLES);
        c.curve.support = judge_support(&dense, c.curve.closed, &own, distance, reach)?;
    }
    Ok(())
}

/// The curves and nodes of one part.
struct PartCurves<const D: usize> {
    curves: Vec<GraphCurve<D>>,
    nodes: Vec<Node<D>>,
}

/// A branch of the skeleton: a path of nodes between two special nodes (degree ≠ 2), or a
/// cycle of degree-2 nodes.
#[derive(Debug, Clone)]
struct Branch {
    /// Skeleton nodes along the branch, ends included (a cycle repeats no node).
    path: Vec<u32>,
    /// Whether it is a cycle without special nodes.
    cycle: bool,
}

/// An arm of a junction group: a branch and which of its ends touches the group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Arm {
    branch: usize,
    /// `true`: the branch's first node touches the group; `false`: its last.
    at_start: bool,
}

/// The curves of one part (a subset `walk` of the thin cloud).
fn part_curves<const D: usize>(
    local: &[Point<D>],
    cloud: &CloudResult<D>,
    walk: &Subset,
    params: &GraphParams,
) -> Result<PartCurves<D>> {
    let h = cloud.params.h;
    let thin = &cloud.thinning.points;
    let pts = walk.gather(thin);
    let rho = 0.5 * h;
    let spur = (params.spur_factor * cloud.thinning.half_thickness).max(2.0 * h);
    let mut skel = Skeleton::build(&pts, rho, 1.5 * h, 8.0 * h, spur)?;
    prune_spurs(&mut skel, spur);
    let special = skel.adjacency.iter().any(|a| a.len() > 2);
    let mut rp = params.reconstruct.clone();
    rp.closed = None;
    rp.component = None;
    if !special {
        // One simple curve: the paper's walk, as `reconstruct` orders it.
        let ordering = order_curve(cloud, walk, &rp)?;
        let curve = fit_curve_of(cloud, ordering, &rp, thin.len())?;
        let mut nodes = Vec::new();
        if !curve.closed {
            let s = &curve.samples;
            for (at, end) in [(s[0], CurveEnd::Start), (s[s.len() - 1], CurveEnd::End)] {
                nodes.push(Node {
                    position: at,
                    kind: NodeKind::End,
                    curves: vec![(0, end)],
                });
            }
        }
        return Ok(PartCurves {
            curves: vec![GraphCurve {
                half_thickness: Vec::new(),
                point_indices: Vec::new(),
                part: 0,
                curve,
            }],
            nodes,
        });
    }
    network_curves(local, cloud, walk, &pts, &skel, params, &rp)
}

/// Share of the median node's thin points below which a branch's nodes hold too few to be part
/// of the band: stray points the outlier step kept, linked into a chain.
const SPARSE_SHARE: Real = 0.2;

/// Parts with fewer thin points than this share of the largest part's are noise.
const NOISE_PART_SHARE: Real = 0.02;

/// Removes, repeatedly, the branches that run from a free end to a node of degree ≥ 3 and are
/// shorter than `spur`, or whose nodes hold fewer than [`SPARSE_SHARE`] of the median node's
/// thin points.
fn prune_spurs<const D: usize>(skel: &mut Skeleton<D>, spur: Real) {
    let typical = median_or(
        &skel
            .members
            .iter()
            .map(|m| m.len() as Real)
            .collect::<Vec<_>>(),
        1.0,
    );
    loop {
        let mut removed = false;
        for b in branches(skel) {
            if b.cycle || b.path.len() < 2 {
                continue;
            }
            let first = b.path[0] as usize;
            let last = b.path[b.path.len() - 1] as usize;
            let (deg_a, deg_b) = (skel.adjacency[first].len(), skel.adjacency[last].len());
            let leaf_to_junction = (deg_a == 1 && deg_b > 2) || (deg_b == 1 && deg_a > 2);
            // A branch of stray points: its nodes hold a small share of the thin points a
            // node of the band holds.
            let sparse = {
                // The branch's nodes but its junction end.
                let own = if deg_a == 1 {
                    &b.path[..b.path.len() - 1]
                } else {
                    &b.path[1..]
                };
                let held: usize = own.iter().map(|&u| skel.members[u as usize].len()).sum();
                (held as Real) < SPARSE_SHARE * typical * own.len() as Real
            };
            if !leaf_to_junction || (path_length(skel, &b.path) >= spur && !sparse) {
                continue;
            }
            // Cut the branch off at its junction end.
            let path: Vec<u32> = if deg_a == 1 {
                b.path.clone()
            } else {
                b.path.iter().rev().copied().collect()
            };
            for w in path.windows(2) {
                let (u, v) = (w[0] as usize, w[1] as usize);
                skel.adjacency[u].retain(|&x| x as usize != v);
                skel.adjacency[v].retain(|&x| x as usize != u);
            }
            removed = true;
        }
        if !removed {
            return;
        }
    }
}

fn path_length<const D: usize>(skel: &Skeleton<D>, path: &[u32]) -> Real {
    path.windows(2)
        .map(|w| {
            dist(
                &skel.positions[w[0] as usize],
                &skel.positions[w[1] as usize],
            )
        })
        .sum()
}

/// The branches of the skeleton (nodes without edges are ignored).
fn branches<const D: usize>(skel: &Skeleton<D>) -> Vec<Branch> {
    let m = skel.len();
    let deg = |i: usize| skel.adjacency[i].len();
    let mut used = std::collections::HashSet::new();
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    let mut out = Vec::new();
    for s in 0..m {
        if deg(s) == 0 || deg(s) == 2 {
            continue;
        }
        for &first in &skel.adjacency[s] {
            if used.contains(&key(s as u32, first)) {
                continue;
            }
            let mut path = vec![s as u32];
            let (mut prev, mut cur) = (s as u32, first);
            used.insert(key(prev, cur));
            loop {
                path.push(cur);
                if deg(cur as usize) != 2 {
                    break;
                }
                let next = skel.adjacency[cur as usize]
                    .iter()
                    .copied()
                    .find(|&x| x != prev)
                    .unwrap_or(prev);
                if used.contains(&key(cur, next)) {
                    break;
                }
                used.insert(key(cur, next));
                prev = cur;
                cur = next;
            }
            out.push(Branch { path, cycle: false });
        }
    }
    // Cycles of degree-2 nodes.
    for s in 0..m {
        if deg(s) != 2
            || skel.adjacency[s]
                .iter()
                .any(|&x| used.contains(&key(s as u32, x)))
        {
            continue;
        }
        let mut path = vec![s as u32];
        let (mut prev, mut cur) = (s as u32, skel.adjacency[s][0]);
        used.insert(key(prev, cur));
        while cur as usize != s {
            path.push(cur);
            let next = skel.adjacency[cur as usize]
                .iter()
                .copied()
                .find(|&x| x != prev)
                .unwrap_or(prev);
            used.insert(key(cur, next));
            prev = cur;
            cur = next;
        }
        out.push(Branch { path, cycle: true });
    }
    out
}

/// A node of the network built from the skeleton: a free end or a junction group.
#[derive(Debug, Clone)]
struct Group<const D: usize> {
    /// Skeleton nodes of the group.
    nodes: Vec<u32>,
    /// Branches leaving it.
    arms: Vec<Arm>,
    position: Point<D>,
    /// Arms paired as one curve passing through: indices into `arms`.
    pairs: Vec<(usize, usize)>,
}

/// Rounds of [`super::refine`] with every branch its own curve, before the arms are paired.
const BRANCH_PASSES: usize = 2;

/// Largest number of input points a part is refined against; a larger part is refined
/// against a subsample of about this many.
const REFINE_POINTS: usize = 30_000;

/// Rounds of [`super::refine`] of the paired curves.
const CURVE_PASSES: usize = 2;

/// A curve to fit: its chain, the thin points naming its ordered points, and how many thin
/// points its branches hold.
#[derive(Debug, Clone)]
struct Plan<const D: usize> {
    chain: Chain<D>,
    seeds: Vec<u32>,
    thin: usize,
}

/// Fits and refines the curves of one part (see [`super::refine`]).
struct Refiner<'a, const D: usize> {
    cloud: &'a CloudResult<D>,
    walk: &'a Subset,
    pts: &'a [Point<D>],
    rp: &'a ReconstructParams,
    s: Scales,
    /// The part's input points (those of the walk's thin points, at most about
    /// [`REFINE_POINTS`]), in the working frame.
    input: Vec<Point<D>>,
    index: NeighbourIndex<D>,
    /// The nodes' positions from the skeleton: no node moves further than
    /// [`Scales::max_move`] from its own.
    origin: Vec<Point<D>>,
}

impl<'a, const D: usize> Refiner<'a, D> {
    fn new(
        local: &[Point<D>],
        cloud: &'a CloudResult<D>,
        walk: &'a Subset,
        pts: &'a [Point<D>],
        rp: &'a ReconstructParams,
        h: Real,
        groups: &[Group<D>],
    ) -> Result<Self> {
        let mut input: Vec<Point<D>> = (0..walk.len())
            .map(|i| local[cloud.kept.parent(walk.parent(i))])
            .collect();
        if input.len() > REFINE_POINTS {
            input = working_subset(&input, REFINE_POINTS).gather(&input);
        }
        let index = NeighbourIndex::new(&input)?;
        Ok(Refiner {
            cloud,
            walk,
            pts,
            rp,
            s: Scales::new(h),
            input,
            index,
            origin: groups.iter().map(|g| g.position).collect(),
        })
    }

    fn fit_all(&self, plans: &[Plan<D>], at: &[Point<D>]) -> Result<Vec<CurveResult<D>>> {
        plans
            .iter()
            .map(|p| {
                let fit = p.chain.fit_points(at, &self.s);
                let ordering = chain_ordering(
                    self.cloud,
                    self.walk,
                    self.pts,
                    &p.seeds,
                    fit,
                    p.chain.closed,
                );
                fit_curve_of(self.cloud, ordering, self.rp, p.thin.max(1))
            })
            .collect()
    }

    /// Fits `plans`, then `passes` times: assigns the input points, recentres the data
    /// points, moves the nodes `at` and fits again. Returns the last fits.
    ///
    /// A node whose ending curves meet a passing curve far apart along it is split: node
    /// `origin.len() + k` is split off group `split[k]`.
    fn refine(
        &self,
        plans: &mut [Plan<D>],
        at: &mut Vec<Point<D>>,
        split: &mut Vec<usize>,
        passes: usize,
    ) -> Result<Vec<CurveResult<D>>> {
        let s = &self.s;
        let mut fitted = self.fit_all(plans, at)?;
        for _ in 0..passes {
            let lines: Vec<(PolylineIndex<D>, &[Point<D>])> = fitted
                .iter()
                .map(|c| (PolylineIndex::new(&c.samples, c.closed), &c.samples[..]))
                .collect();
            let owner = assign(&self.input, &lines);
            for (ci, p) in plans.iter_mut().enumerate() {
                let c = &fitted[ci];
                recentre(
                    &mut p.chain,
                    ci as u32,
                    &c.samples,
                    c.closed,
                    &self.input,
                    &self.index,
                    &owner,
                    s,
                );
                p.chain
                    .find_tips(ci as u32, &self.input, &self.index, &owner, s);
            }
            let mut moved = at.clone();
            for g in 0..at.len() {
                let home = if g < self.origin.len() {
                    g
                } else {
                    split[g - self.origin.len()]
                };
                // The curves ending at the node (plan, which end, approach) and passing.
                let mut ends: Vec<(usize, bool, (Point<D>, Point<D>))> = Vec::new();
                let mut through: Vec<&[Point<D>]> = Vec::new();
                for (ci, p) in plans.iter().enumerate() {
                    for (end, at_start) in [(p.chain.start, true), (p.chain.end, false)] {
                        if end == Some(g) {
                            if let Some(e) = p.chain.end_line(at_start, Some(&at[g]), s) {
                                ends.push((ci, at_start, (e.centre, e.axis)));
                            }
                        }
                    }
                    if p.chain.items.contains(&Item::Through(home)) {
                        through.push(&fitted[ci].samples);
                    }
                }
                // Curves ending on a passing curve far apart along it: one node each (a
                // junction group that held two side branches).
                let hits: Vec<Option<Point<D>>> = ends
                    .iter()
                    .map(|(_, _, (c, d))| hit_through(c, d, &through, &at[g], s))
                    .collect();
                let mut clusters: Vec<(Point<D>, Vec<usize>)> = Vec::new();
                for (k, hit) in hits.iter().enumerate() {
                    let Some(q) = hit else { continue };
                    match clusters.iter_mut().find(|(c, _)| dist(c, q) <= s.split) {
                        Some((_, members)) => members.push(k),
                        None => clusters.push((*q, vec![k])),
                    }
                }
                if clusters.len() > 1 {
                    for (q, members) in clusters.iter().skip(1) {
                        let node = moved.len();
                        moved.push(*q);
                        split.push(home);
                        for &k in members {
                            let (ci, at_start, _) = ends[k];
                            if at_start {
                                plans[ci].chain.start = Some(node);
                            } else {
                                plans[ci].chain.end = Some(node);
                            }
                        }
                    }
                    let first: Vec<(Point<D>, Point<D>)> =
                        clusters[0].1.iter().map(|&k| ends[k].2).collect();
                    ends.retain(|e| first.iter().any(|f| f.0 == e.2 .0));
                }
                let meeting = Meeting {
                    ending: ends.iter().map(|e| e.2).collect(),
                    through,
                };
                if let Some(q) = meeting_position(&meeting, &at[g], s) {
                    if dist(&q, &self.origin[home]) <= s.max_move {
                        moved[g] = q;
                    }
                }
            }
            *at = moved;
            fitted = self.fit_all(plans, at)?;
        }
        Ok(fitted)
    }
}

/// The curves of a part whose skeleton has junctions.
#[allow(clippy::too_many_arguments)]
fn network_curves<const D: usize>(
    local: &[Point<D>],
    cloud: &CloudResult<D>,
    walk: &Subset,
    pts: &[Point<D>],
    skel: &Skeleton<D>,
    params: &GraphParams,
    rp: &ReconstructParams,
) -> Result<PartCurves<D>> {
    let h = cloud.params.h;
    let merge = 2.0 * h;
    // Special nodes joined by a branch shorter than `merge` are one junction group. A thick
    // crossing that the skeleton splits further apart is joined after the refinement of its
    // branches has brought the halves together.
    let all = branches(skel);
    // Junction groups: special nodes of degree ≥ 3 joined by branches shorter than `merge`.
    let m = skel.len();
    let mut group_of = vec![u32::MAX; m];
    let mut sets = UnionFind::new(m);
    for b in &all {
        let (a, z) = (b.path[0] as usize, b.path[b.path.len() - 1] as usize);
        if !b.cycle
            && skel.adjacency[a].len() > 2
            && skel.adjacency[z].len() > 2
            && path_length(skel, &b.path) < merge
        {
            sets.union(a as u32, z as u32);
        }
    }
    let mut groups: Vec<Group<D>> = Vec::new();
    let mut internal = vec![false; all.len()];
    for (bi, b) in all.iter().enumerate() {
        if b.cycle {
            continue;
        }
        let (a, z) = (b.path[0] as usize, b.path[b.path.len() - 1] as usize);
        if skel.adjacency[a].len() > 2
            && skel.adjacency[z].len() > 2
            && sets.find(a as u32) == sets.find(z as u32)
            && path_length(skel, &b.path) < merge
        {
            internal[bi] = true;
        }
    }
    for i in 0..m {
        if skel.adjacency[i].len() > 2 {
            let root = sets.find(i as u32) as usize;
            if group_of[root] == u32::MAX {
                group_of[root] = groups.len() as u32;
                groups.push(Group {
                    nodes: Vec::new(),
                    arms: Vec::new(),
                    position: [0.0; D],
                    pairs: Vec::new(),
                });
            }
            group_of[i] = group_of[root];
            groups[group_of[root] as usize].nodes.push(i as u32);
        }
    }
    for (bi, b) in all.iter().enumerate() {
        if b.cycle || internal[bi] {
            continue;
        }
        let (a, z) = (b.path[0] as usize, b.path[b.path.len() - 1] as usize);
        if group_of[a] != u32::MAX {
            groups[group_of[a] as usize].arms.push(Arm {
                branch: bi,
                at_start: true,
            });
        }
        if group_of[z] != u32::MAX {
            groups[group_of[z] as usize].arms.push(Arm {
                branch: bi,
                at_start: false,
            });
        }
    }
    // Positions: where the arms' lines on the skeleton meet.
    for g in groups.iter_mut() {
        let centre = mean_of(g.nodes.iter().map(|&i| skel.positions[i as usize]));
        let lines: Vec<(Point<D>, Point<D>)> = g
            .arms
            .iter()
            .map(|arm| arm_line(skel, &all[arm.branch], arm.at_start, h))
            .collect();
        g.position = meeting_point(&lines).unwrap_or(centre);
        if dist(&g.position, &centre) > merge {
            g.position = centre;
        }
    }
    // Every branch its own curve first, refined against the input points: the bands are
    // separated and the nodes placed before the arms' directions are measured.
    let mut refiner = Refiner::new(local, cloud, walk, pts, rp, h, &groups)?;
    let mut at = refiner.origin.clone();
    let mut branch_plan: Vec<Option<usize>> = vec![None; all.len()];
    let mut plans: Vec<Plan<D>> = Vec::new();
    for (bi, b) in all.iter().enumerate() {
        if internal[bi] {
            continue;
        }
        let group =
            |u: u32| (group_of[u as usize] != u32::MAX).then(|| group_of[u as usize] as usize);
        let mut plan = Plan {
            chain: Chain {
                data: Vec::new(),
                items: Vec::new(),
                start: if b.cycle { None } else { group(b.path[0]) },
                end: if b.cycle {
                    None
                } else {
                    group(b.path[b.path.len() - 1])
                },
                closed: b.cycle,
                tips: [None; 2],
            },
            seeds: Vec::new(),
            thin: 0,
        };
        for &u in &b.path {
            let u = u as usize;
            plan.thin += skel.members[u].len();
            if group_of[u] == u32::MAX {
                plan.chain.items.push(Item::Data(plan.chain.data.len()));
                plan.chain.data.push(skel.positions[u]);
                plan.seeds.push(skel.members[u][0]);
            }
        }
        if plan.seeds.is_empty() {
            plan.seeds.push(skel.members[b.path[0] as usize][0]);
        }
        if plan.chain.fit_points(&at, &refiner.s).len() < 2 {
            continue;
        }
        branch_plan[bi] = Some(plans.len());
        plans.push(plan);
    }
    let mut split: Vec<usize> = Vec::new();
    refiner.refine(&mut plans, &mut at, &mut split, BRANCH_PASSES)?;
    // Nodes the refinement brought together (the two halves of a thick crossing) are one.
    let mut sets = UnionFind::new(groups.len());
    let mut joined = vec![false; all.len()];
    for (bi, b) in all.iter().enumerate() {
        if b.cycle || internal[bi] {
            continue;
        }
        let (ga, gz) = (
            group_of[b.path[0] as usize],
            group_of[b.path[b.path.len() - 1] as usize],
        );
        if ga != u32::MAX
            && gz != u32::MAX
            && ga != gz
            && dist(&at[ga as usize], &at[gz as usize]) < merge
        {
            sets.union(ga, gz);
            joined[bi] = true;
        }
    }
    if joined.iter().any(|&j| j) {
        let mut new_of = vec![usize::MAX; groups.len()];
        let mut merged: Vec<Group<D>> = Vec::new();
        let mut sums: Vec<(Point<D>, Real)> = Vec::new();
        for g in 0..groups.len() {
            let root = sets.find(g as u32) as usize;
            if new_of[root] == usize::MAX {
                new_of[root] = merged.len();
                merged.push(Group {
                    nodes: Vec::new(),
                    arms: Vec::new(),
                    position: [0.0; D],
                    pairs: Vec::new(),
                });
                sums.push(([0.0; D], 0.0));
            }
            let k = new_of[root];
            new_of[g] = k;
            merged[k].nodes.extend(groups[g].nodes.iter().copied());
            merged[k]
                .arms
                .extend(groups[g].arms.iter().filter(|a| !joined[a.branch]).copied());
            sums[k].0 = add(&sums[k].0, &at[g]);
            sums[k].1 += 1.0;
        }
        for (k, g) in merged.iter_mut().enumerate() {
            g.position = sums[k].0.map(|x| x / sums[k].1);
        }
        for (bi, &j) in joined.iter().enumerate() {
            if j {
                internal[bi] = true;
                branch_plan[bi] = None;
            }
        }
        for x in group_of.iter_mut() {
            if *x != u32::MAX {
                *x = new_of[*x as usize] as u32;
            }
        }
        for p in plans.iter_mut() {
            p.chain.start = p.chain.start.map(|g| new_of[g]);
            p.chain.end = p.chain.end.map(|g| new_of[g]);
        }
        groups = merged;
        at = groups.iter().map(|g| g.position).collect();
        refiner.origin = at.clone();
    }
    // Pairing, by the refined arms' directions.
    for (gi, g) in groups.iter_mut().enumerate() {
        let dirs: Vec<Point<D>> = g
            .arms
            .iter()
            .map(|arm| {
                // A short branch between two nodes: the chord between them (too few data
                // points to measure its own direction, and those few near the nodes).
                let path = &all[arm.branch].path;
                let far = if arm.at_start {
                    path[path.len() - 1]
                } else {
                    path[0]
                } as usize;
                if group_of[far] != u32::MAX && group_of[far] as usize != gi {
                    let chord = sub(&at[group_of[far] as usize], &at[gi]);
                    if norm(&chord) < 2.0 * refiner.s.arm {
                        if let Some(d) = normalize(&chord) {
                            return d;
                        }
                    }
                }
                branch_plan[arm.branch]
                    .and_then(|k| {
                        plans[k]
                            .chain
                            .end_line(arm.at_start, Some(&at[gi]), &refiner.s)
                    })
                    .map(|e| e.along.map(|x| -x))
                    .unwrap_or_else(|| {
                        let (c, d) = arm_line(skel, &all[arm.branch], arm.at_start, h);
                        if dot(&sub(&c, &at[gi]), &d) >= 0.0 {
                            d
                        } else {
                            d.map(|x| -x)
                        }
                    })
            })
            .collect();
        g.pairs = pair_arms(&dirs, params.max_turn_degrees);
    }
    // Chains of branches: from every free end or unpaired arm, then the remaining cycles.
    let arm_group = |bi: usize, at_start: bool| -> Option<(usize, usize)> {
        let b = &all[bi];
        let node = if at_start {
            b.path[0]
        } else {
            b.path[b.path.len() - 1]
        } as usize;
        let g = group_of[node];
        (g != u32::MAX).then(|| {
            let g = g as usize;
            let k = groups[g]
                .arms
                .iter()
                .position(|a| a.branch == bi && a.at_start == at_start)
                .expect("arm of its group");
            (g, k)
        })
    };
    let partner = |g: usize, k: usize| -> Option<Arm> {
        groups[g].pairs.iter().find_map(|&(i, j)| {
            if i == k {
                Some(groups[g].arms[j])
            } else if j == k {
                Some(groups[g].arms[i])
            } else {
                None
            }
        })
    };
    let mut done = vec![false; all.len()];
    for (bi, b) in all.iter().enumerate() {
        if b.cycle || internal[bi] {
            done[bi] = true;
        }
    }
    // One chain: a list of (branch, forward) and the groups passed, ends included.
    struct Walked {
        steps: Vec<(usize, bool)>,
        start_group: Option<usize>,
        end_group: Option<usize>,
        closed: bool,
    }
    let mut chains: Vec<Walked> = Vec::new();
    let follow = |bi: usize, forward: bool, done: &mut Vec<bool>| -> Walked {
        let start_group = arm_group(bi, forward).map(|(g, _)| g);
        let mut steps = Vec::new();
        let (mut cur, mut fwd) = (bi, forward);
        loop {
            done[cur] = true;
            steps.push((cur, fwd));
            // The far end of this branch.
            let Some((g, k)) = arm_group(cur, !fwd) else {
                return Walked {
                    steps,
                    start_group,
                    end_group: None,
                    closed: false,
                };
            };
            match partner(g, k) {
                Some(next) if !done[next.branch] => {
                    cur = next.branch;
                    fwd = next.at_start;
                }
                Some(next) if next.branch == bi && next.at_start == forward => {
                    return Walked {
                        steps,
                        start_group: None,
                        end_group: None,
                        closed: true,
                    };
                }
                _ => {
                    return Walked {
                        steps,
                        start_group,
                        end_group: Some(g),
                        closed: false,
                    };
                }
            }
        }
    };
    for bi in 0..all.len() {
        if done[bi] {
            continue;
        }
        // Start at an end that is free or at an unpaired arm.
        let starts_here = |at_start: bool| match arm_group(bi, at_start) {
            None => true,
            Some((g, k)) => partner(g, k).is_none(),
        };
        if starts_here(true) {
            chains.push(follow(bi, true, &mut done));
        } else if starts_here(false) {
            chains.push(follow(bi, false, &mut done));
        }
    }
    for bi in 0..all.len() {
        if !done[bi] {
            chains.push(follow(bi, true, &mut done));
        }
    }
    // The curves: the chains of refined branches, refined again as wholes.
    let mut curve_plans: Vec<Plan<D>> = Vec::new();
    for chain in &chains {
        let mut plan = Plan {
            chain: Chain {
                data: Vec::new(),
                items: Vec::new(),
                start: chain.start_group,
                end: chain.end_group,
                closed: chain.closed,
                tips: [None; 2],
            },
            seeds: Vec::new(),
            thin: 0,
        };
        for (si, &(bi, fwd)) in chain.steps.iter().enumerate() {
            if let Some(k) = branch_plan[bi] {
                let bp = &plans[k];
                let order: Vec<usize> = if fwd {
                    (0..bp.chain.data.len()).collect()
                } else {
                    (0..bp.chain.data.len()).rev().collect()
                };
                for j in order {
                    plan.chain.items.push(Item::Data(plan.chain.data.len()));
                    plan.chain.data.push(bp.chain.data[j]);
                }
                if fwd {
                    plan.seeds.extend(bp.seeds.iter().copied());
                } else {
                    plan.seeds.extend(bp.seeds.iter().rev().copied());
                }
                plan.thin += bp.thin;
            }
            if si + 1 < chain.steps.len() || chain.closed {
                let path = &all[bi].path;
                let far = if fwd { path[path.len() - 1] } else { path[0] } as usize;
                if group_of[far] != u32::MAX {
                    plan.chain.items.push(Item::Through(group_of[far] as usize));
                }
            }
        }
        if plan.seeds.is_empty() || plan.chain.fit_points(&at, &refiner.s).len() < 2 {
            continue;
        }
        curve_plans.push(plan);
    }
    // Plain cycles (no special node): closed curves, already refined.
    for (bi, b) in all.iter().enumerate() {
        if let (true, Some(k)) = (b.cycle, branch_plan[bi]) {
            curve_plans.push(plans[k].clone());
        }
    }
    let mut plans = curve_plans;
    let fitted = refiner.refine(&mut plans, &mut at, &mut split, CURVE_PASSES)?;

    let mut curves = Vec::new();
    let mut nodes: Vec<Node<D>> = groups
        .iter()
        .zip(&at)
        .map(|(g, &position)| Node {
            position,
            kind: if g.arms.len() >= 4 && 2 * g.pairs.len() == g.arms.len() {
                NodeKind::Crossing
            } else {
                NodeKind::Junction
            },
            curves: Vec::new(),
        })
        .collect();
    // Nodes split off a group: junctions on the group's passing curves.
    for _ in &split {
        nodes.push(Node {
            position: at[nodes.len()],
            kind: NodeKind::Junction,
            curves: Vec::new(),
        });
    }
    for (p, curve) in plans.iter().zip(fitted) {
        let ci = curves.len();
        let chain = &p.chain;
        let (first, last) = (curve.samples[0], curve.samples[curve.samples.len() - 1]);
        if !chain.closed {
            for (group, end, position) in [
                (chain.start, CurveEnd::Start, first),
                (chain.end, CurveEnd::End, last),
            ] {
                match group {
                    Some(g) => nodes[g].curves.push((ci, end)),
                    None => nodes.push(Node {
                        position,
                        kind: NodeKind::End,
                        curves: vec![(ci, end)],
                    }),
                }
            }
        }
        let mut passed: Vec<usize> = chain
            .items
            .iter()
            .filter_map(|it| match it {
                Item::Through(g) => Some(*g),
                Item::Data(_) => None,
            })
            .collect();
        passed.dedup();
        for g in passed {
            nodes[g].curves.push((ci, CurveEnd::Through));
            for (k, &home) in split.iter().enumerate() {
                if home == g {
                    nodes[groups.len() + k].curves.push((ci, CurveEnd::Through));
                }
            }
        }
        curves.push(GraphCurve {
            curve,
            half_thickness: Vec::new(),
            point_indices: Vec::new(),
            part: 0,
        });
    }
    nodes.retain(|n| !n.curves.is_empty());
    Ok(PartCurves { curves, nodes })
}

/// Assigns every thin point to a curve: the part of its nearest sample point, then the curve
/// of that part whose samples pass nearest. Returns the input indices of the thin points
/// whose nearest sample point lies in a part too small to be a curve (noise), ascending.
fn assign_points<const D: usize>(
    cloud: &CloudResult<D>,
    sample: &Subset,
    sample_points: &[Point<D>],
    part_of: &[u32],
    curves: &mut [GraphCurve<D>],
) -> Result<Vec<u32>> {
    let thin = &cloud.thinning.points;
    let indexes: Vec<PolylineIndex<D>> = curves
        .iter()
        .map(|c| PolylineIndex::new(&c.curve.samples, false))
        .collect();
    let sample_index = if sample.is_all() {
        None
    } else {
        Some(crate::neighbours::NeighbourIndex::new(sample_points)?)
    };
    // The nearest curve of its part to a point, with the distance to the second nearest.
    let nearest = |p: &Point<D>, part: u32| -> (u32, Real, Real) {
        let mut best = (u32::MAX, Real::INFINITY, Real::INFINITY);
        for (ci, c) in curves.iter().enumerate() {
            if c.part as u32 != part {
                continue;
            }
            let d = indexes[ci].distance(p);
            if d < best.1 {
                best = (ci as u32, d, best.1);
            } else if d < best.2 {
                best.2 = d;
            }
        }
        best
    };
    // Per sample point; a thin point `e` from its nearest sample point is within `e` of that
    // point's distances, so it has the same nearest curve whenever the sample point's two
    // nearest differ by more than `2e` (the same answer as asking every curve, for less).
    let sample_best: Vec<(u32, Real, Real)> = sample_points
        .par_iter()
        .enumerate()
        .map(|(k, q)| match part_of[k] {
            u32::MAX => (u32::MAX, 0.0, 0.0),
            part => nearest(q, part),
        })
        .collect();
    let choice: Vec<u32> = thin
        .par_iter()
        .enumerate()
        .map(|(j, p)| {
            let (k, e2) = match &sample_index {
                None => (j, 0.0),
                Some(ix) => ix.nearest_one(p).unwrap_or((0, Real::INFINITY)),
            };
            let part = part_of[k];
            if part == u32::MAX {
                return u32::MAX;
            }
            let (c, d1, d2) = sample_best[k];
            if d2 - d1 > 2.0 * e2.sqrt() {
                c
            } else {
                nearest(p, part).0
            }
        })
        .collect();
    let mut lists: Vec<Vec<u32>> = vec![Vec::new(); curves.len()];
    let mut noise = Vec::new();
    for (j, &c) in choice.iter().enumerate() {
        let input = cloud.kept.parent(j) as u32;
        if c == u32::MAX {
            noise.push(input);
        } else {
            lists[c as usize].push(input);
        }
    }
    for (c, l) in curves.iter_mut().zip(lists) {
        c.point_indices = l;
    }
    Ok(noise)
}

/// The ordering of a chain of branches: its node seeds (thin points of the part, named by
/// their input indices) and its fit points.
fn chain_ordering<const D: usize>(
    cloud: &CloudResult<D>,
    walk: &Subset,
    pts: &[Point<D>],
    seeds: &[u32],
    fit_points: Vec<Point<D>>,
    closed: bool,
) -> Ordering<D> {
    let input = |i: u32| cloud.kept.parent(walk.parent(i as usize));
    Ordering {
        points: seeds.iter().map(|&i| pts[i as usize]).collect(),
        indices: seeds.iter().map(|&i| input(i) as u32).collect(),
        fit_points,
        fit_noise: 0.0,
        closed,
        start: seeds.first().map_or(0, |&i| input(i)),
        unvisited: 0,
    }
}

/// Pairs the arms (outward unit directions) of a node by smallest turn, greedily: a pair is
/// taken when its turn is below `max_turn` degrees, or below 1.5 × `max_turn` while every
/// other pairing of either arm turns by at least 30° more (a curve bent near the node, such as
/// the circle of a θ, whose arms' lines turn by more than the curve does at the node).
fn pair_arms<const D: usize>(dirs: &[Point<D>], max_turn: Real) -> Vec<(usize, usize)> {
    let n = dirs.len();
    // Continuing from arm i into arm j turns by the angle between −dᵢ and dⱼ.
    let turn = |i: usize, j: usize| {
        (-dot(&dirs[i], &dirs[j]))
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
    };
    let mut cands: Vec<(Real, usize, usize)> = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            cands.push((turn(i, j), i, j));
        }
    }
    cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut taken = vec![false; n];
    let mut pairs = Vec::new();
    for &(t, i, j) in &cands {
        if taken[i] || taken[j] {
            continue;
        }
        let clear = || {
            cands.iter().all(|&(t2, a, b)| {
                let shares = (a == i || a == j || b == i || b == j) && !(a == i && b == j);
                !shares || taken[a] || taken[b] || t2 >= t + 30.0
            })
        };
        if t < max_turn || (t < 1.5 * max_turn && clear()) {
            taken[i] = true;
            taken[j] = true;
            pairs.push((i, j));
        }
    }
    pairs
}

/// The mean of `points` (the origin when there are none).
pub(super) fn mean_of<const D: usize>(points: impl Iterator<Item = Point<D>>) -> Point<D> {
    let mut c = [0.0; D];
    let mut n: Real = 0.0;
    for p in points {
        for k in 0..D {
            c[k] += p[k];
        }
        n += 1.0;
    }
    c.map(|x| x / n.max(1.0))
}

/// The line of an arm near its junction: through the centroid of the branch's skeleton nodes
/// at arc length `[h, 4h]` from the junction end (or of all of them for a short branch),
/// along their principal axis.
fn arm_line<const D: usize>(
    skel: &Skeleton<D>,
    b: &Branch,
    at_start: bool,
    h: Real,
) -> (Point<D>, Point<D>) {
    let path: Vec<u32> = if at_start {
        b.path.clone()
    } else {
        b.path.iter().rev().copied().collect()
    };
    let mut s = 0.0;
    let mut chosen = Vec::new();
    for w in 0..path.len() {
        if w > 0 {
            s += dist(
                &skel.positions[path[w - 1] as usize],
                &skel.positions[path[w] as usize],
            );
        }
        if s >= h && s <= 4.0 * h {
            chosen.push(skel.positions[path[w] as usize]);
        }
    }
    if chosen.len() < 2 {
        chosen = path
            .iter()
            .skip(1)
            .map(|&u| skel.positions[u as usize])
            .collect();
    }
    if chosen.len() < 2 {
        chosen = path.iter().map(|&u| skel.positions[u as usize]).collect();
    }
    let c = mean_of(chosen.iter().copied());
    let axes = principal_axes(chosen.iter().copied(), &c);
    let d = normalize(&axes.vectors[0]).unwrap_or({
        let mut e = [0.0; D];
        e[0] = 1.0;
        e
    });
    (c, d)
}

/// The point nearest (least squares) to the lines `(point, unit direction)`; `None` when the
/// lines are (nearly) parallel.
pub(super) fn meeting_point<const D: usize>(lines: &[(Point<D>, Point<D>)]) -> Option<Point<D>> {
    let mut a = [[0.0; D]; D];
    let mut rhs = [0.0; D];
    for (c, d) in lines {
        for i in 0..D {
            for j in 0..D {
                let pij = if i == j { 1.0 } else { 0.0 } - d[i] * d[j];
                a[i][j] += pij;
                rhs[i] += pij * c[j];
            }
        }
    }
    // Solve by the eigen decomposition; refuse a near-singular system.
    let e = crate::linalg::symmetric_eigen(&a);
    let top = e.values[0].abs();
    let mut x = [0.0; D];
    for k in 0..D {
        if e.values[k].abs() <= 1e-3 * top.max(Real::MIN_POSITIVE) {
            return None;
        }
        let coef = dot(&e.vectors[k], &rhs) / e.values[k];
        for i in 0..D {
            x[i] += coef * e.vectors[k][i];
        }
    }
    Some(x)
}
