//! Neighbourhood collection along the EMST (paper §3, Algorithm 1), incremental in `H`.

use crate::emst::Emst;
use crate::neighbours::NeighbourIndex;
use crate::point::{dist, Point, Real};

/// How the neighbourhood of a point is gathered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Neighbourhood {
    /// Walk the EMST from `P*`, keeping and walking through only points closer than `H`
    /// (Algorithm 1, `Collect1`). Resists jumping to a neighbouring arm of the curve.
    #[default]
    Emst,
    /// Every point closer than `H` (plain MLS of §2; the paper's Fig. 5(a)).
    Ball,
}

impl Neighbourhood {
    /// The name used on the command line and in results.
    pub fn name(self) -> &'static str {
        match self {
            Neighbourhood::Emst => "emst",
            Neighbourhood::Ball => "ball",
        }
    }
}

impl std::str::FromStr for Neighbourhood {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "emst" => Ok(Neighbourhood::Emst),
            "ball" => Ok(Neighbourhood::Ball),
            _ => Err(format!(
                "unknown neighbourhood {s:?}: expected emst or ball"
            )),
        }
    }
}

/// The structure neighbourhoods are collected from, built once per pass.
pub enum Connectivity<'a, const D: usize> {
    /// The EMST of the current points.
    Emst(&'a Emst),
    /// A kd-tree of the current points.
    Ball(&'a NeighbourIndex<D>),
}

/// Reusable per-thread scratch for collecting neighbourhoods: no allocation per point.
///
/// `members` holds `(index, distance to P*)` of the collected set `A`; it only grows while `H`
/// grows, because a walk through kept points at radius `H` is contained in the walk at any
/// `H' > H`. Points reached over an EMST edge but not (yet) closer than `H` wait in `pending`
/// and are promoted when `H` passes their distance, which makes [`Collector::grow`] equal to a
/// fresh `Collect1(P*, P*, H', ∅)` at the new radius.
#[derive(Debug, Default)]
pub struct Collector {
    mark: Vec<u32>,
    stamp: u32,
    /// The collected neighbourhood: `(point index, distance to P*)`.
    pub members: Vec<(u32, Real)>,
    pending: Vec<(u32, Real)>,
    head: usize,
    centre: Vec<Real>,
}

impl Collector {
    /// Scratch for clouds of up to `n` points.
    pub fn new(n: usize) -> Self {
        Collector {
            mark: vec![0; n],
            ..Default::default()
        }
    }

    /// Starts a new neighbourhood around the position `centre`, walking from vertex `seed`
    /// (the point itself, or its nearest vertex when the structure holds only a working
    /// subset of the cloud). The seed becomes a member as soon as `H` exceeds its distance.
    pub fn start<const D: usize>(&mut self, seed: usize, centre: &Point<D>, points: &[Point<D>]) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.iter_mut().for_each(|m| *m = 0);
            self.stamp = 1;
        }
        self.members.clear();
        self.pending.clear();
        self.head = 0;
        self.centre.clear();
        self.centre.extend_from_slice(centre);
        self.mark[seed] = self.stamp;
        self.pending
            .push((seed as u32, dist(centre, &points[seed])));
    }

    /// Grows the neighbourhood to radius `h` (which must not shrink between calls).
    ///
    /// Returns the index in `members` from which the new members start.
    pub fn grow<const D: usize>(
        &mut self,
        points: &[Point<D>],
        connectivity: &Connectivity<'_, D>,
        h: Real,
    ) -> usize {
        let first_new = self.members.len();
        let centre: Point<D> = std::array::from_fn(|k| self.centre[k]);
        // Points reached earlier but not yet closer than H (and the seed) join once H passes
        // their distance.
        let mut w = 0;
        for k in 0..self.pending.len() {
            let (j, d) = self.pending[k];
            if d < h {
                self.members.push((j, d));
            } else {
                self.pending[w] = (j, d);
                w += 1;
            }
        }
        self.pending.truncate(w);
        match connectivity {
            Connectivity::Ball(index) => {
                let stamp = self.stamp;
                let mark = &mut self.mark;
                let members = &mut self.members;
                index.for_each_within(&centre, h, |j, d2| {
                    let d = d2.sqrt();
                    if mark[j] != stamp && d < h {
                        mark[j] = stamp;
                        members.push((j as u32, d));
                    }
                });
            }
            Connectivity::Emst(emst) => {
                while self.head < self.members.len() {
                    let k = self.members[self.head].0 as usize;
                    self.head += 1;
                    for &nb in emst.neighbours(k) {
                        let nb_i = nb as usize;
                        if self.mark[nb_i] == self.stamp {
                            continue;
                        }
                        self.mark[nb_i] = self.stamp;
                        let d = dist(&centre, &points[nb_i]);
                        if d < h {
                            self.members.push((nb, d));
                        } else {
                            self.pending.push((nb, d));
                        }
                    }
                }
            }
        }
        first_new
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emst::{Edge, Emst};

    /// Recursive Collect1 exactly as printed (Algorithm 1), as an oracle.
    fn collect1(
        emst: &Emst,
        pts: &[[Real; 2]],
        p: usize,
        star: usize,
        h: Real,
        a: &mut Vec<usize>,
    ) {
        a.push(p);
        for &j in emst.neighbours(p) {
            let j = j as usize;
            if !a.contains(&j) && dist(&pts[star], &pts[j]) < h {
                collect1(emst, pts, j, star, h, a);
            }
        }
    }

    fn path_tree(pts: &[[Real; 2]]) -> Emst {
        // A chain 0-1-2-...-(n-1): a spiral-like path whose ends come close in space.
        let edges = (1..pts.len())
            .map(|i| Edge {
                a: (i - 1) as u32,
                b: i as u32,
                length: dist(&pts[i - 1], &pts[i]),
            })
            .collect();
        Emst::from_edges(pts.len(), edges)
    }

    #[test]
    fn incremental_growth_equals_fresh_collect1() {
        // A U-shaped chain: arms 1 apart, so a ball of radius 1.5 reaches the other arm but
        // the walk along the tree must not.
        let mut pts = Vec::new();
        for i in 0..20 {
            pts.push([i as Real * 0.25, 0.0]);
        }
        for i in (0..20).rev() {
            pts.push([i as Real * 0.25, 1.0]);
        }
        let emst = path_tree(&pts);
        let conn = Connectivity::Emst(&emst);
        let mut c = Collector::new(pts.len());
        for star in [0usize, 5, 19, 30] {
            c.start(star, &pts[star], &pts);
            for &h in &[0.1, 0.3, 0.6, 1.2, 1.5, 3.0] {
                c.grow(&pts, &conn, h);
                let mut got: Vec<usize> = c.members.iter().map(|m| m.0 as usize).collect();
                let mut want = Vec::new();
                collect1(&emst, &pts, star, star, h, &mut want);
                got.sort();
                want.sort();
                assert_eq!(got, want, "star {star} h {h}");
            }
        }
    }

    #[test]
    fn emst_walk_does_not_jump_to_the_other_arm_but_ball_does() {
        let mut pts = Vec::new();
        for i in 0..40 {
            pts.push([i as Real * 0.25, 0.0]);
        }
        for i in (0..40).rev() {
            pts.push([i as Real * 0.25, 1.0]);
        }
        let emst = path_tree(&pts);
        let mut c = Collector::new(pts.len());
        c.start(5, &pts[5], &pts);
        c.grow(&pts, &Connectivity::Emst(&emst), 1.2);
        assert!(c.members.iter().all(|m| pts[m.0 as usize][1] == 0.0));
        let index = NeighbourIndex::new(&pts).unwrap();
        c.start(5, &pts[5], &pts);
        c.grow(&pts, &Connectivity::Ball(&index), 1.2);
        assert!(c.members.iter().any(|m| pts[m.0 as usize][1] == 1.0));
        assert!(c.members.iter().all(|m| m.1 < 1.2));
    }
}
