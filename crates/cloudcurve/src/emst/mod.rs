//! Euclidean minimum spanning tree (paper §3, Fig. 4).
//!
//! The EMST gives the connectivity along which MLS neighbourhoods are collected
//! (Algorithm 1), so that a neighbourhood cannot jump across to a neighbouring arm of the
//! curve.

use crate::point::Real;

/// One tree edge between points `a < b`, with its Euclidean length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Smaller point index.
    pub a: u32,
    /// Larger point index.
    pub b: u32,
    /// Euclidean length of the edge.
    pub length: Real,
}

/// A spanning tree with compressed adjacency lists (CSR), built once per thinning pass.
#[derive(Debug, Clone, Default)]
pub struct Emst {
    n: usize,
    edges: Vec<Edge>,
    offsets: Vec<u32>,
    adjacency: Vec<u32>,
}

impl Emst {
    /// A tree over `n` points from its edge list (edges are normalised to `a < b`).
    pub fn from_edges(n: usize, mut edges: Vec<Edge>) -> Emst {
        for e in edges.iter_mut() {
            if e.a > e.b {
                std::mem::swap(&mut e.a, &mut e.b);
            }
        }
        let mut degree = vec![0u32; n + 1];
        for e in &edges {
            degree[e.a as usize + 1] += 1;
            degree[e.b as usize + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        let offsets = degree;
        let mut fill = offsets.clone();
        let mut adjacency = vec![0u32; 2 * edges.len()];
        for e in &edges {
            adjacency[fill[e.a as usize] as usize] = e.b;
            fill[e.a as usize] += 1;
            adjacency[fill[e.b as usize] as usize] = e.a;
            fill[e.b as usize] += 1;
        }
        Emst {
            n,
            edges,
            offsets,
            adjacency,
        }
    }

    /// Number of points the tree spans.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the tree spans no points.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The tree's edges.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Indices of the points joined to point `i` by a tree edge.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.adjacency[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Sum of the edge lengths.
    pub fn total_length(&self) -> Real {
        self.edges.iter().map(|e| e.length).sum()
    }
}

impl Emst {
    /// Temporary O(n²) Prim (replaced by the exact fast constructions).
    pub fn new<const D: usize>(points: &[crate::point::Point<D>]) -> Emst {
        let n = points.len();
        let mut best = vec![Real::INFINITY; n];
        let mut from = vec![0u32; n];
        let mut done = vec![false; n];
        let mut edges = Vec::new();
        if n == 0 {
            return Emst::from_edges(0, edges);
        }
        let mut cur = 0;
        done[0] = true;
        for _ in 1..n {
            let mut next = usize::MAX;
            let mut nd = Real::INFINITY;
            for j in 0..n {
                if done[j] {
                    continue;
                }
                let d = crate::point::dist(&points[cur], &points[j]);
                if d < best[j] {
                    best[j] = d;
                    from[j] = cur as u32;
                }
                if best[j] < nd {
                    nd = best[j];
                    next = j;
                }
            }
            done[next] = true;
            edges.push(Edge {
                a: from[next],
                b: next as u32,
                length: nd,
            });
            cur = next;
        }
        Emst::from_edges(n, edges)
    }
}
