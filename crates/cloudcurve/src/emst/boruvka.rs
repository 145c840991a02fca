//! EMST in any dimension: Borůvka rounds over a kd-tree with nearest-other-component
//! queries.

use std::borrow::Cow;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

use rayon::prelude::*;

use super::kdtree::KdTree;
use super::{assert_indexable, edge_key, finish_edges, sort_edges, Edge, UnionFind};
use crate::point::{dist, dist2, Point, Real};

/// No point / no component.
const NONE: u32 = u32::MAX;
/// Node label of a node whose points belong to more than one component.
const MIXED: u32 = u32::MAX;
/// Deepest kd-tree the query stack holds: a median-split tree over at most `u32::MAX`
/// points has depth ≤ 33.
const STACK: usize = 64;
/// Nearest neighbours kept per point from the first round: while one of them lies in
/// another component, it answers the point's query without a tree search.
const KNN: usize = 8;

/// What one point learnt in the last round it was queried.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    /// Key ([`edge_key`]) of the shortest edge to another component, or `u128::MAX`.
    key: u128,
    /// Tree position of the other end, or [`NONE`] (no candidate this round).
    other: u32,
    /// Lower bound on the squared distance to the nearest point of another component.
    /// Components only grow, so the bound stays valid in later rounds.
    lower: Real,
}

/// The exact EMST in any dimension by Borůvka's algorithm over a kd-tree (paper §3, Fig. 4,
/// for `D ≠ 2`; the paper itself only builds the planar tree, via Delaunay).
///
/// # Algorithm
/// Points are permuted into kd-tree order (median splits, tight boxes, leaves of 8), and
/// the 8 nearest neighbours of every point are found once (in parallel). Each round:
/// 1. every tree node is labelled with the component of its points, or "mixed";
/// 2. for every point (in parallel, rayon) the closest point of *another* component is
///    looked up: the first such point of its neighbour list if there is one (exact: every
///    unlisted point has a larger key), else by a depth-first kd-tree query that prunes
///    nodes labelled with the point's own component and nodes farther than the best
///    distance found so far for the point *or for its whole component* (a shared atomic
///    bound, seeded from the previous round's candidates). A point whose lower bound from
///    earlier rounds already exceeds its component's bound is skipped;
/// 3. each component keeps its smallest candidate under the total order (squared length,
///    smaller index, larger index) and the candidates are merged with union-find.
///
/// The total order makes every edge weight distinct, so the Borůvka edges never form a cycle
/// and the tree is the unique minimum under that order: the result does not depend on the
/// number of threads. Pruning compares squared distances with `>`, never `≥`, so tied
/// candidates are always examined. This is single-tree Borůvka with component pruning; the
/// dual-tree variant (March, Ram & Gray 2010, *Fast Euclidean minimum spanning tree*) uses
/// the same node labels.
///
/// Clouds whose largest coordinate exceeds 2⁵⁰⁰ (or is below 2⁻⁵⁰⁰) are scaled by a power of
/// two first, which is exact, so squared distances neither overflow nor underflow.
///
/// At most ⌈log₂ n⌉ rounds; O(n log n) per round on well-spread clouds, so O(n log² n);
/// O(n) memory. Edges are sorted by (length, a, b) with `a < b`.
///
/// # Panics
/// If there are more than `u32::MAX` points.
pub fn boruvka<const D: usize>(points: &[Point<D>]) -> Vec<Edge> {
    let n = points.len();
    assert_indexable(n);
    if n < 2 {
        return Vec::new();
    }
    if D == 0 {
        // All points coincide.
        return finish_edges(points, (1..n as u32).map(|i| (0, i)));
    }
    let (work, unscale) = rescaled(points);
    let tree = KdTree::build(&work);
    let pairs = rounds(&tree);
    if unscale == 1.0 {
        finish_edges(points, pairs.into_iter())
    } else {
        let mut edges: Vec<Edge> = pairs
            .into_iter()
            .map(|(i, j)| {
                let (a, b) = if i < j { (i, j) } else { (j, i) };
                let length = dist(&work[a as usize], &work[b as usize]) * unscale;
                Edge { a, b, length }
            })
            .collect();
        sort_edges(&mut edges);
        edges
    }
}

/// `2^e` for `e` in `-1000..=1000`, exactly.
fn pow2(e: i32) -> Real {
    Real::from_bits(((1023 + e) as u64) << 52)
}

/// The points scaled by a power of two when their magnitude would make squared distances
/// overflow or underflow, and the factor that undoes the scaling.
fn rescaled<const D: usize>(points: &[Point<D>]) -> (Cow<'_, [Point<D>]>, Real) {
    let m = points
        .iter()
        .flatten()
        .fold(0.0, |m: Real, x| m.max(x.abs()));
    let (huge, tiny) = (pow2(500), pow2(-500));
    if !m.is_finite() || (m <= huge && (m >= tiny || m == 0.0)) {
        return (Cow::Borrowed(points), 1.0);
    }
    let e = (m.log2().floor() as i32).clamp(-1000, 1000);
    let s = pow2(-e);
    let scaled = points
        .iter()
        .map(|p| std::array::from_fn(|k| p[k] * s))
        .collect();
    (Cow::Owned(scaled), pow2(e))
}

/// Borůvka rounds over the tree; returns the tree edges as input-index pairs.
fn rounds<const D: usize>(tree: &KdTree<D>) -> Vec<(u32, u32)> {
    let n = tree.points.len();
    let mut sets = UnionFind::new(n);
    // Component label (root tree position) of every tree point.
    let mut comp: Vec<u32> = (0..n as u32).collect();
    let mut node_comp = vec![MIXED; tree.nodes.len()];
    let infinity = Real::INFINITY.to_bits();
    let bounds: Vec<AtomicU64> = (0..n).map(|_| AtomicU64::new(infinity)).collect();
    let mut found = vec![
        Candidate {
            key: u128::MAX,
            other: NONE,
            lower: 0.0,
        };
        n
    ];
    let mut best = vec![(u128::MAX, NONE); n];
    let mut pairs = Vec::with_capacity(n - 1);
    let mut knn = vec![NONE; n * KNN];
    let mut reach = vec![Real::INFINITY; n];
    knn.par_chunks_mut(KNN)
        .zip(reach.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (list, r))| k_nearest(tree, i, list, r));
    loop {
        label_nodes(tree, &comp, &mut node_comp);
        if node_comp[0] != MIXED {
            break;
        }
        for b in &bounds {
            b.store(infinity, Relaxed);
        }
        // Last round's candidates that still cross components bound both components.
        for (i, f) in found.iter().enumerate() {
            if f.other != NONE && comp[f.other as usize] != comp[i] {
                let d2 = (f.key >> 64) as u64;
                bounds[comp[i] as usize].fetch_min(d2, Relaxed);
                bounds[comp[f.other as usize] as usize].fetch_min(d2, Relaxed);
            }
        }
        found
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each(|(i, f)| {
                let near = (&knn[i * KNN..(i + 1) * KNN], reach[i]);
                nearest_other(tree, &comp, &node_comp, &bounds, near, i, f)
            });
        for (i, f) in found.iter().enumerate() {
            let c = comp[i] as usize;
            if f.other != NONE && f.key < best[c].0 {
                best[c] = (f.key, i as u32);
            }
        }
        let before = pairs.len();
        for c in 0..n {
            let (key, i) = best[c];
            if i == NONE {
                continue;
            }
            best[c] = (u128::MAX, NONE);
            let j = found[i as usize].other;
            debug_assert_eq!(key, found[i as usize].key);
            if sets.union(i, j) {
                pairs.push((tree.index[i as usize], tree.index[j as usize]));
            }
        }
        if pairs.len() == before {
            // Cannot happen (a mixed root means some component has a candidate); never loop.
            break;
        }
        for (i, c) in comp.iter_mut().enumerate() {
            *c = sets.find(i as u32);
        }
    }
    pairs
}

/// Labels every node with the component shared by all its points, or [`MIXED`].
fn label_nodes<const D: usize>(tree: &KdTree<D>, comp: &[u32], node_comp: &mut [u32]) {
    for k in (0..tree.nodes.len()).rev() {
        let node = &tree.nodes[k];
        node_comp[k] = if node.is_leaf() {
            let range = &comp[node.start as usize..node.end as usize];
            if range.iter().all(|&c| c == range[0]) {
                range[0]
            } else {
                MIXED
            }
        } else {
            let (l, r) = (
                node_comp[node.left as usize],
                node_comp[node.left as usize + 1],
            );
            if l == r {
                l
            } else {
                MIXED
            }
        };
    }
}

/// The [`KNN`] smallest keys from tree point `i` to the other points, as tree positions in
/// key order (padded with [`NONE`]), and the squared distance of the last (`∞` if fewer).
fn k_nearest<const D: usize>(tree: &KdTree<D>, i: usize, list: &mut [u32], reach: &mut Real) {
    let q = &tree.points[i];
    let qi = tree.index[i];
    let mut keys = [u128::MAX; KNN];
    let mut who = [NONE; KNN];
    let mut len = 0;
    let mut limit = Real::INFINITY;
    let mut stack = [(0u32, 0.0); STACK];
    let mut top = 1;
    while top > 0 {
        top -= 1;
        let (k, near) = stack[top];
        if near > limit {
            continue;
        }
        let node = &tree.nodes[k as usize];
        if node.is_leaf() {
            for t in node.start as usize..node.end as usize {
                let d2 = dist2(q, &tree.points[t]);
                if t == i || d2 > limit {
                    continue;
                }
                let key = edge_key(d2, qi, tree.index[t]);
                if len == KNN && key >= keys[KNN - 1] {
                    continue;
                }
                // Insertion into the sorted list, dropping the last when full.
                let mut at = len.min(KNN - 1);
                while at > 0 && keys[at - 1] > key {
                    keys[at] = keys[at - 1];
                    who[at] = who[at - 1];
                    at -= 1;
                }
                keys[at] = key;
                who[at] = t as u32;
                len = (len + 1).min(KNN);
                if len == KNN {
                    limit = Real::from_bits((keys[KNN - 1] >> 64) as u64);
                }
            }
        } else {
            for (child, d) in children_far_first(tree, node.left, q) {
                if d <= limit {
                    stack[top] = (child, d);
                    top += 1;
                }
            }
        }
    }
    list.copy_from_slice(&who);
    *reach = limit;
}

/// The children `left` and `left + 1` of an inner node with their squared distances from `q`,
/// the farther first: pushed in this order, the nearer one is searched first.
#[inline]
fn children_far_first<const D: usize>(
    tree: &KdTree<D>,
    left: u32,
    q: &Point<D>,
) -> [(u32, Real); 2] {
    let (l, r) = (left, left + 1);
    let dl = tree.nodes[l as usize].min_dist2(q);
    let dr = tree.nodes[r as usize].min_dist2(q);
    if dl <= dr {
        [(r, dr), (l, dl)]
    } else {
        [(l, dl), (r, dr)]
    }
}

/// The shortest edge from tree point `i` to another component, under the key order, into
/// `f` (`f.other == NONE` when none beats the component's bound), and a tighter lower bound.
///
/// `near` is the point's [`k_nearest`] list and reach. Every point missing from the list
/// has a larger key than every listed one, so the first listed point of another component
/// is the answer; if there is none, the answer is at least `reach` away.
fn nearest_other<const D: usize>(
    tree: &KdTree<D>,
    comp: &[u32],
    node_comp: &[u32],
    bounds: &[AtomicU64],
    near: (&[u32], Real),
    i: usize,
    f: &mut Candidate,
) {
    let c = comp[i];
    let shared = &bounds[c as usize];
    let component_bound = || Real::from_bits(shared.load(Relaxed));
    f.key = u128::MAX;
    f.other = NONE;
    if f.lower > component_bound() {
        return;
    }
    let q = &tree.points[i];
    let (list, reach) = near;
    if let Some(&j) = list.iter().find(|&&j| j != NONE && comp[j as usize] != c) {
        let d2 = dist2(q, &tree.points[j as usize]);
        shared.fetch_min(d2.to_bits(), Relaxed);
        f.key = edge_key(d2, tree.index[i], tree.index[j as usize]);
        f.other = j;
        f.lower = f.lower.max(d2);
        return;
    }
    f.lower = f.lower.max(reach);
    if f.lower > component_bound() {
        return;
    }
    let qi = tree.index[i];
    let mut best_key = u128::MAX;
    let mut best_d2 = Real::INFINITY;
    let mut best_j = NONE;
    // Smallest squared distance of anything skipped because it was too far.
    let mut pruned = Real::INFINITY;
    let mut stack = [(0u32, 0.0); STACK];
    let mut top = 1;
    while top > 0 {
        top -= 1;
        let (k, near) = stack[top];
        let mut limit = best_d2.min(component_bound());
        if near > limit {
            pruned = pruned.min(near);
            continue;
        }
        let node = &tree.nodes[k as usize];
        if node.is_leaf() {
            for t in node.start as usize..node.end as usize {
                if comp[t] == c {
                    continue;
                }
                let d2 = dist2(q, &tree.points[t]);
                if d2 > limit {
                    pruned = pruned.min(d2);
                    continue;
                }
                let key = edge_key(d2, qi, tree.index[t]);
                if key < best_key {
                    best_key = key;
                    best_d2 = d2;
                    best_j = t as u32;
                    limit = d2;
                }
            }
        } else {
            for (child, d) in children_far_first(tree, node.left, q) {
                if node_comp[child as usize] == c {
                    // Only own-component points: never a candidate again.
                    continue;
                }
                if d > limit {
                    pruned = pruned.min(d);
                    continue;
                }
                stack[top] = (child, d);
                top += 1;
            }
        }
    }
    if best_j != NONE {
        shared.fetch_min(best_d2.to_bits(), Relaxed);
    }
    f.key = best_key;
    f.other = best_j;
    f.lower = f.lower.max(best_d2.min(pruned));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emst::brute_force_prim;
    use crate::emst::test_clouds::*;

    #[test]
    fn boruvka_empty_and_single_point() {
        assert!(boruvka::<3>(&[]).is_empty());
        assert!(boruvka(&[[1.0, 2.0, 3.0]]).is_empty());
    }

    #[test]
    fn boruvka_two_and_three_points() {
        let two = [[0.0, 0.0, 0.0], [1.0, 2.0, 2.0]];
        assert_eq!(
            boruvka(&two),
            vec![Edge {
                a: 0,
                b: 1,
                length: 3.0
            }]
        );
        let three = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [4.0, 0.0, 0.0]];
        assert_same_as_prim(&three, &boruvka(&three));
        assert_eq!(pairs(&boruvka(&three)), vec![(0, 2), (1, 2)]);
    }

    #[test]
    fn boruvka_zero_dimensional_points_form_a_star() {
        let pts = [[0.0; 0]; 4];
        assert_eq!(pairs(&boruvka(&pts)), vec![(0, 1), (0, 2), (0, 3)]);
    }

    #[test]
    fn boruvka_all_points_identical() {
        let pts = vec![[0.5, -1.0, 2.0]; 50];
        let edges = boruvka(&pts);
        assert_same_as_prim(&pts, &edges);
        assert!(edges.iter().all(|e| e.a == 0 && e.length == 0.0));
    }

    #[test]
    fn boruvka_duplicates_get_zero_length_edges() {
        let pts = with_duplicates(&uniform::<3>(1500, SEED), SEED + 1);
        let edges = boruvka(&pts);
        assert_same_as_prim(&pts, &edges);
        let zero = edges.iter().filter(|e| e.length == 0.0).count();
        assert_eq!(zero, 150);
    }

    #[test]
    fn boruvka_collinear_on_an_axis_and_a_diagonal() {
        let mut rng = crate::rng::Rng::new(SEED);
        let axis: Vec<[Real; 3]> = (0..800).map(|_| [0.0, rng.uniform(), 0.0]).collect();
        assert_same_as_prim(&axis, &boruvka(&axis));
        let diagonal: Vec<[Real; 3]> = (0..800)
            .map(|_| {
                let t = rng.range(-5.0, 5.0);
                [t, t, t]
            })
            .collect();
        assert_same_as_prim(&diagonal, &boruvka(&diagonal));
        let evenly: Vec<[Real; 3]> = (0..500)
            .map(|i| [i as Real, 2.0 * i as Real, 0.0])
            .collect();
        assert_same_as_prim(&evenly, &boruvka(&evenly));
    }

    #[test]
    fn boruvka_one_dimensional_with_ties() {
        let pts: Vec<[Real; 1]> = grid::<1>(300, SEED)
            .into_iter()
            .chain(grid(100, SEED))
            .collect();
        assert_same_as_prim(&pts, &boruvka(&pts));
    }

    #[test]
    fn boruvka_integer_grid_ties_2d_and_3d() {
        let g3 = grid::<3>(12, SEED);
        assert_same_as_prim(&g3, &boruvka(&g3));
        let g2 = grid::<2>(45, SEED + 1);
        assert_same_as_prim(&g2, &boruvka(&g2));
        let dup = with_duplicates(&grid::<3>(8, SEED + 2), SEED + 3);
        assert_same_as_prim(&dup, &boruvka(&dup));
    }

    #[test]
    fn boruvka_uniform_clouds_match_prim() {
        for (k, n) in [10usize, 100, 1000, 3000].into_iter().enumerate() {
            let p3 = uniform::<3>(n, SEED + k as u64);
            assert_same_as_prim(&p3, &boruvka(&p3));
            let p2 = uniform::<2>(n, SEED + 10 + k as u64);
            assert_same_as_prim(&p2, &boruvka(&p2));
        }
        let p5 = uniform::<5>(700, SEED);
        assert_same_as_prim(&p5, &boruvka(&p5));
    }

    #[test]
    fn boruvka_clustered_clouds_match_prim() {
        let pts = clustered::<3>(2500, 7, SEED);
        assert_same_as_prim(&pts, &boruvka(&pts));
        let pts = clustered::<2>(2000, 3, SEED + 1);
        assert_same_as_prim(&pts, &boruvka(&pts));
    }

    #[test]
    fn boruvka_offset_and_scaled_coordinates() {
        assert_same_as_prim_moved_and_scaled(&uniform::<3>(1500, SEED), boruvka);
    }

    #[test]
    fn boruvka_huge_and_tiny_coordinates_are_rescaled_exactly() {
        let base = uniform::<3>(600, SEED);
        let expected = pairs(&brute_force_prim(&base));
        for e in [700, -700, 1000, -1000] {
            let s = pow2(e);
            let pts = affine(&base, 0.0, s);
            let edges = boruvka(&pts);
            assert_eq!(pairs(&edges), expected, "scale 2^{e}");
            let unscaled: Real = edges.iter().map(|e| e.length).sum::<Real>() / s;
            let want: Real = brute_force_prim(&base).iter().map(|e| e.length).sum();
            assert!((unscaled - want).abs() <= 1e-12 * want, "scale 2^{e}");
        }
        // Subnormal and largest finite coordinates: no panic, a tree (some lengths overflow).
        let extreme = [
            [5e-324, 0.0],
            [0.0, 0.0],
            [f64::MAX, 0.0],
            [-f64::MAX, f64::MAX],
        ];
        let edges = boruvka(&extreme);
        assert_eq!(edges.len(), 3);
        assert_eq!((edges[0].a, edges[0].b), (0, 1));
    }

    #[test]
    fn boruvka_same_tree_on_one_and_two_threads() {
        let pts = with_duplicates(&clustered::<3>(20_000, 5, SEED), SEED);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| boruvka(&pts))
        };
        let (one, two) = (run(1), run(2));
        assert_valid(&pts, &one);
        assert_eq!(pairs(&one), pairs(&two));
    }
}
