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
/// 2. Triangulate the distinct positions with spade's `bulk_load` (exact predicates); its
///    edges are the candidates. If the positions are all collinear spade builds no triangles
///    but still joins consecutive positions along the line, which is then the whole EMST.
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
        // Exactly collinear sites give no triangles, but spade still links consecutive
        // sites along the line (tested below), which is the whole EMST of a line.
        candidates.extend(triangulation.undirected_edges().map(|e| {
            let [u, v] = e.vertices();
            site_key(points, u.data(), v.data())
        }));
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
        // Unreachable with exact predicates (tests would fail here); in release builds
        // stay exact rather than return a forest.
        debug_assert!(false, "Delaunay candidates left the tree disconnected");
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emst::test_clouds::*;
    use crate::rng::Rng;

    #[test]
    fn delaunay_empty_single_two_three_points() {
        assert!(delaunay_kruskal(&[]).is_empty());
        assert!(delaunay_kruskal(&[[3.0, 4.0]]).is_empty());
        let two = [[3.0, 4.0], [0.0, 0.0]];
        assert_eq!(
            delaunay_kruskal(&two),
            vec![Edge {
                a: 0,
                b: 1,
                length: 5.0
            }]
        );
        let three = [[0.0, 0.0], [2.0, 0.0], [1.5, 5.0]];
        assert_same_as_prim(&three, &delaunay_kruskal(&three));
        assert_eq!(pairs(&delaunay_kruskal(&three)), vec![(0, 1), (1, 2)]);
        // Isosceles: the two equal legs tie and the smaller index wins.
        let tie = [[0.0, 0.0], [2.0, 0.0], [1.0, 5.0]];
        assert_eq!(pairs(&delaunay_kruskal(&tie)), vec![(0, 1), (0, 2)]);
    }

    #[test]
    fn delaunay_all_points_identical() {
        let pts = vec![[1.5, -2.0]; 40];
        let edges = delaunay_kruskal(&pts);
        assert_same_as_prim(&pts, &edges);
        assert!(edges.iter().all(|e| e.a == 0 && e.length == 0.0));
    }

    #[test]
    fn delaunay_two_distinct_positions_with_duplicates() {
        let pts = [[1.0, 1.0], [0.0, 0.0], [1.0, 1.0], [0.0, 0.0], [0.0, 0.0]];
        let edges = delaunay_kruskal(&pts);
        assert_same_as_prim(&pts, &edges);
        assert_eq!(pairs(&edges), vec![(0, 2), (1, 3), (1, 4), (0, 1)]);
    }

    #[test]
    fn delaunay_negative_zero_is_a_duplicate_of_zero() {
        let pts = [[0.0, 0.0], [-0.0, 0.0], [1.0, -0.0], [1.0, 0.0], [0.0, 2.0]];
        let edges = delaunay_kruskal(&pts);
        assert_same_as_prim(&pts, &edges);
        assert_eq!(edges.iter().filter(|e| e.length == 0.0).count(), 2);
    }

    #[test]
    fn spade_joins_consecutive_collinear_points() {
        // The collinear case relies on this: no faces, but the n − 1 edges along the line.
        let mut rng = Rng::new(SEED);
        let mut t: Vec<Real> = (0..50).map(|_| rng.range(-1.0, 1.0)).collect();
        let line: Vec<[Real; 2]> = t.iter().map(|&t| [0.25 * t, -t]).collect();
        let sites: Vec<Site> = (0..50).map(|i| site(&line, i)).collect();
        let tri = DelaunayTriangulation::<Site>::bulk_load(sites).unwrap();
        assert!(tri.all_vertices_on_line());
        assert_eq!(tri.num_inner_faces(), 0);
        assert_eq!(tri.num_undirected_edges(), 49);
        t.sort_unstable_by(Real::total_cmp);
        for e in tri.undirected_edges() {
            let [u, v] = e.vertices().map(|v| -line[v.data().index as usize][1]);
            let k = t.iter().position(|&x| x == u.min(v)).unwrap();
            assert_eq!(t[k + 1], u.max(v), "edge skips a point");
        }
    }

    #[test]
    fn delaunay_collinear_horizontal_vertical_diagonal() {
        let mut rng = Rng::new(SEED);
        let horizontal: Vec<[Real; 2]> = (0..700).map(|_| [rng.range(-3.0, 3.0), 1.0]).collect();
        let vertical: Vec<[Real; 2]> = (0..700).map(|_| [-2.0, rng.uniform()]).collect();
        let diagonal: Vec<[Real; 2]> = (0..700)
            .map(|_| {
                let t = rng.range(-1e3, 1e3);
                [t, t]
            })
            .collect();
        let anti: Vec<[Real; 2]> = (0..700).map(|i| [i as Real, -3.0 * i as Real]).collect();
        for pts in [horizontal, vertical, diagonal, anti] {
            let pts = with_duplicates(&pts, SEED);
            assert_same_as_prim(&pts, &delaunay_kruskal(&pts));
        }
        let three = [[0.0, 0.0], [2.0, 2.0], [1.0, 1.0]];
        assert_eq!(pairs(&delaunay_kruskal(&three)), vec![(0, 2), (1, 2)]);
    }

    #[test]
    fn delaunay_nearly_collinear_points() {
        let pts: Vec<[Real; 2]> = (0..1000)
            .map(|i| [i as Real * 0.1, i as Real * 0.3])
            .collect();
        assert_same_as_prim(&pts, &delaunay_kruskal(&pts));
    }

    #[test]
    fn delaunay_integer_grid_ties() {
        for (side, seed) in [(2, SEED), (3, SEED + 1), (10, SEED + 2), (50, SEED + 3)] {
            let pts = grid::<2>(side, seed);
            assert_same_as_prim(&pts, &delaunay_kruskal(&pts));
        }
        let pts = with_duplicates(&grid::<2>(30, SEED), SEED + 4);
        assert_same_as_prim(&pts, &delaunay_kruskal(&pts));
    }

    #[test]
    fn delaunay_duplicates_in_random_cloud() {
        let pts = with_duplicates(&uniform::<2>(2000, SEED), SEED + 1);
        let edges = delaunay_kruskal(&pts);
        assert_same_as_prim(&pts, &edges);
        assert_eq!(edges.iter().filter(|e| e.length == 0.0).count(), 200);
    }

    #[test]
    fn delaunay_uniform_clouds_match_prim() {
        for (k, n) in [4usize, 10, 100, 1000, 3000].into_iter().enumerate() {
            let pts = uniform::<2>(n, SEED + k as u64);
            assert_same_as_prim(&pts, &delaunay_kruskal(&pts));
        }
    }

    #[test]
    fn delaunay_clustered_clouds_match_prim() {
        let pts = clustered::<2>(2500, 6, SEED);
        assert_same_as_prim(&pts, &delaunay_kruskal(&pts));
    }

    #[test]
    fn delaunay_offset_and_scaled_coordinates() {
        assert_same_as_prim_moved_and_scaled(&uniform::<2>(1500, SEED), delaunay_kruskal);
    }

    #[test]
    fn delaunay_out_of_spade_range_falls_back_to_boruvka() {
        let base = uniform::<2>(500, SEED);
        for scale in [1e-50, 1e100] {
            let pts = affine(&base, 0.0, scale);
            assert_eq!(pairs(&delaunay_kruskal(&pts)), pairs(&boruvka(&pts)));
        }
    }

    #[test]
    fn delaunay_agrees_with_boruvka() {
        let clouds = [
            uniform::<2>(5000, SEED + 7),
            clustered::<2>(5000, 4, SEED + 8),
            with_duplicates(&grid::<2>(60, SEED + 9), SEED + 10),
            affine(&uniform::<2>(3000, SEED + 11), 1e6, 1e-6),
        ];
        for pts in &clouds {
            let (d, b) = (delaunay_kruskal(pts), boruvka(pts));
            assert_valid(pts, &d);
            assert_eq!(pairs(&d), pairs(&b));
        }
    }
}
