//! 2D EMST: Delaunay triangulation (spade, exact predicates) + Kruskal.

use rayon::slice::ParallelSliceMut;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

use super::{assert_indexable, boruvka, edge_key, finish_edges, key_pair, Edge, UnionFind};
use crate::point::{dist2, Real};

/// A triangulation vertex that remembers its input index.
#[derive(Debug, Clone, Copy)]
struct Site {
    position: Point2<f64>,
    index: u32,
}

impl HasPosition for Site {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
}

/// The exact EMST of planar points by Delaunay triangulation and Kruskal (paper §3, Fig. 4:
/// "the EMST is a subgraph of the Delaunay triangulation").
///
/// # Algorithm
/// 1. Sort the points lexicographically; every exact duplicate is joined to the smallest
///    index at its position by a zero-length edge and left out of the triangulation.
/// 2. Triangulate the distinct positions with spade's `bulk_load` (exact predicates). If
///    they are all collinear spade builds no triangles; the lexicographic order is then the
///    order along the line and its consecutive pairs are the candidate edges.
/// 3. Kruskal over the candidates sorted by (squared length, smaller index, larger index),
///    with union by rank and path compression.
///
/// Every edge of any EMST has an empty closed diametral disc, so it is an edge of every
/// Delaunay triangulation of the points, cocircular ties included. Coordinates that spade
/// cannot take (|x| > 2²⁰¹ or 0 < |x| < 2⁻¹⁴²) fall back to [`boruvka`].
///
/// O(n log n) time, O(n) memory. Edges are sorted by (length, a, b) with `a < b`.
///
/// # Panics
/// If there are more than `u32::MAX` points.
pub fn delaunay_kruskal(points: &[[Real; 2]]) -> Vec<Edge> {
    let n = points.len();
    assert_indexable(n);
    if n < 2 {
        return Vec::new();
    }
    if points
        .iter()
        .flatten()
        .any(|&x| spade::validate_coordinate(x).is_err())
    {
        return boruvka(points);
    }
    let mut candidates = Vec::with_capacity(3 * n);
    let sites = distinct_sites(points, &mut candidates);
    if sites.len() == 2 {
        candidates.push(site_key(points, &sites[0], &sites[1]));
    } else if sites.len() > 2 {
        let Ok(triangulation) = DelaunayTriangulation::<Site>::bulk_load(sites) else {
            return boruvka(points);
        };
        if triangulation.all_vertices_on_line() {
            // Exactly collinear: lexicographic order is the order along the line.
            let mut line: Vec<Site> = triangulation.vertices().map(|v| *v.data()).collect();
            line.sort_unstable_by(|u, v| {
                let (p, q) = (u.position, v.position);
                (p.x + 0.0)
                    .total_cmp(&(q.x + 0.0))
                    .then((p.y + 0.0).total_cmp(&(q.y + 0.0)))
            });
            candidates.extend(line.windows(2).map(|w| site_key(points, &w[0], &w[1])));
        } else {
            candidates.extend(triangulation.undirected_edges().map(|e| {
                let [u, v] = e.vertices();
                site_key(points, u.data(), v.data())
            }));
        }
    }
    candidates.par_sort_unstable();
    let mut sets = UnionFind::new(n);
    let mut pairs = Vec::with_capacity(n - 1);
    for &key in &candidates {
        let (a, b) = key_pair(key);
        if sets.union(a, b) {
            pairs.push((a, b));
            if pairs.len() == n - 1 {
                break;
            }
        }
    }
    if pairs.len() != n - 1 {
        // Unreachable with exact predicates; stay exact rather than return a forest.
        return boruvka(points);
    }
    finish_edges(points, pairs.into_iter())
}

/// Sorts the points lexicographically (`-0.0` equal to `0.0`), pushes a zero-length
/// candidate from each duplicate to the smallest index at its position, and returns one
/// site per distinct position. Coordinates must not be NaN.
fn distinct_sites(points: &[[Real; 2]], candidates: &mut Vec<u128>) -> Vec<Site> {
    let n = points.len();
    // Adding 0.0 turns -0.0 into 0.0, which spade also treats as the same position.
    let position = |i: u32| {
        let p = points[i as usize];
        (p[0] + 0.0, p[1] + 0.0)
    };
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.par_sort_unstable_by(|&i, &j| {
        let (p, q) = (position(i), position(j));
        p.0.total_cmp(&q.0)
            .then(p.1.total_cmp(&q.1))
            .then(i.cmp(&j))
    });
    let mut sites = Vec::with_capacity(n);
    let mut representative = order[0];
    sites.push(site(points, representative));
    for &i in &order[1..] {
        if position(i) == position(representative) {
            candidates.push(edge_key(0.0, representative, i));
        } else {
            representative = i;
            sites.push(site(points, i));
        }
    }
    sites
}

fn site(points: &[[Real; 2]], i: u32) -> Site {
    let p = points[i as usize];
    Site {
        position: Point2::new(p[0], p[1]),
        index: i,
    }
}

fn site_key(points: &[[Real; 2]], u: &Site, v: &Site) -> u128 {
    let d2 = dist2(&points[u.index as usize], &points[v.index as usize]);
    edge_key(d2, u.index, v.index)
}
