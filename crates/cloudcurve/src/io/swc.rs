//! [`write_swc`]: a curve network as an SWC skeleton, the text format of neuron and tree
//! reconstructions (one sample a line: `id type x y z radius parent`).

use std::io::{self, Write};

use crate::graph::{CurveEnd, Graph, Node, NodeKind};
use crate::point::{dist, Point, Real};

/// SWC type of an ordinary sample: undefined.
const TYPE_SAMPLE: u8 = 0;
/// SWC type of the sample at a junction or crossing: fork point.
const TYPE_FORK: u8 = 5;
/// SWC type of the sample at a free end: end point.
const TYPE_END: u8 = 6;

/// One curve as [`write_swc`] takes it.
#[derive(Debug, Clone, Copy)]
pub struct SwcCurve<'a, const D: usize> {
    /// Its samples, in order (for a closed curve the last may repeat the first; it is then
    /// left out).
    pub samples: &'a [Point<D>],
    /// The radius at each sample (the local half-thickness), as many as `samples`.
    pub radii: &'a [Real],
    /// Whether the curve is closed.
    pub closed: bool,
}

/// Writes a network as SWC: a `#` comment header (each line of `comment`, then the column
/// names), then one line `id type x y z radius parent` per sample, ids from 1, `parent` −1
/// for a root, `z = 0` for 2D.
///
/// # Format
/// Each curve is a chain of its samples, each the parent of the next. The curves are written
/// in an order that keeps a tree connected: next comes the first curve (by index) that
/// touches a node already written, else the first one left (a new root). A curve touching a
/// written node hangs from that node's sample, which stands for its own sample there: when
/// the node is at its start the chain runs forward from it, at its end backward, and when
/// the curve passes through it (a crossing) both halves hang from it. So a tree is one
/// connected SWC, and a network with loops (which SWC cannot hold) is written as a spanning
/// tree of chains: a curve whose other end is at a node already written stays unjoined
/// there. The sample at a node has type 5 (fork point) for a junction or crossing, 6 (end
/// point) for a free end, and 0 (undefined) elsewhere. The sample of a node on a curve is
/// its start or end sample, or the sample nearest the node for a curve that passes
/// through. Numbers are the shortest decimals that read back to the same `f64`.
///
/// # Errors
/// Any error of `w`; [`io::ErrorKind::InvalidInput`] when a curve has no samples or not one
/// radius per sample, or a node names a curve that is not there.
pub fn write_swc<const D: usize>(
    w: &mut dyn Write,
    curves: &[SwcCurve<'_, D>],
    nodes: &[Node<D>],
    comment: &str,
) -> io::Result<()> {
    const { assert!(D == 2 || D == 3, "SWC holds 2D or 3D points") };
    let invalid = |what: String| io::Error::new(io::ErrorKind::InvalidInput, what);
    // The samples written of each curve (a closed curve's repeated last one left out).
    let lengths: Vec<usize> = curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            if c.samples.is_empty() || c.radii.len() != c.samples.len() {
                return Err(invalid(format!(
                    "curve {i}: {} samples and {} radii",
                    c.samples.len(),
                    c.radii.len()
                )));
            }
            let repeated =
                c.closed && c.samples.len() > 1 && c.samples[0] == c.samples[c.samples.len() - 1];
            Ok(c.samples.len() - usize::from(repeated))
        })
        .collect::<io::Result<_>>()?;
    // Each curve's nodes: (node, sample index on the curve).
    let mut touches: Vec<Vec<(usize, usize)>> = vec![Vec::new(); curves.len()];
    let mut sample_type: Vec<Vec<(usize, u8)>> = vec![Vec::new(); curves.len()];
    for (n, node) in nodes.iter().enumerate() {
        for &(ci, end) in &node.curves {
            let Some(c) = curves.get(ci) else {
                return Err(invalid(format!(
                    "node {n} names curve {ci} of {}",
                    curves.len()
                )));
            };
            let m = lengths[ci];
            let k = match end {
                CurveEnd::Start => 0,
                CurveEnd::End => m - 1,
                CurveEnd::Through => nearest(&c.samples[..m], &node.position),
            };
            touches[ci].push((n, k));
            let t = match node.kind {
                NodeKind::End => TYPE_END,
                NodeKind::Junction | NodeKind::Crossing => TYPE_FORK,
            };
            sample_type[ci].push((k, t));
        }
    }

    writeln!(w, "# SWC skeleton")?;
    super::write::comment_lines(w, "#", comment)?;
    writeln!(w, "# id type x y z radius parent")?;
    let mut node_id: Vec<Option<usize>> = vec![None; nodes.len()];
    let mut written = vec![false; curves.len()];
    let mut next_id = 1;
    for _ in 0..curves.len() {
        let joined = (0..curves.len())
            .find(|&ci| !written[ci] && touches[ci].iter().any(|&(n, _)| node_id[n].is_some()));
        let Some(ci) = joined.or_else(|| (0..curves.len()).find(|&ci| !written[ci])) else {
            break;
        };
        written[ci] = true;
        let c = &curves[ci];
        let m = lengths[ci];
        // The sample the curve hangs from and its id: a written node's, else its first sample
        // written as a root.
        let anchor = touches[ci]
            .iter()
            .find_map(|&(n, k)| node_id[n].map(|id| (k, id)));
        let type_of = |k: usize| {
            sample_type[ci]
                .iter()
                .find(|&&(s, _)| s == k)
                .map_or(TYPE_SAMPLE, |&(_, t)| t)
        };
        let mut ids = vec![0; m];
        let mut line = |w: &mut dyn Write, k: usize, parent: i64| -> io::Result<usize> {
            let p = &c.samples[k];
            let z = if D == 3 { p[D - 1] } else { 0.0 };
            let id = next_id;
            next_id += 1;
            writeln!(
                w,
                "{id} {} {:?} {:?} {z:?} {:?} {parent}",
                type_of(k),
                p[0],
                p[1],
                c.radii[k]
            )?;
            Ok(id)
        };
        let (k0, id0) = match anchor {
            Some(a) => a,
            None => (0, line(w, 0, -1)?),
        };
        ids[k0] = id0;
        let mut parent = id0;
        for k in k0 + 1..m {
            parent = line(w, k, parent as i64)?;
            ids[k] = parent;
        }
        let mut parent = id0;
        for k in (0..k0).rev() {
            parent = line(w, k, parent as i64)?;
            ids[k] = parent;
        }
        for &(n, k) in &touches[ci] {
            node_id[n].get_or_insert(ids[k]);
        }
    }
    Ok(())
}

/// Index of the point of `points` nearest to `q` (the first of equals).
fn nearest<const D: usize>(points: &[Point<D>], q: &Point<D>) -> usize {
    let mut best = (0, Real::INFINITY);
    for (i, p) in points.iter().enumerate() {
        let d = dist(p, q);
        if d < best.1 {
            best = (i, d);
        }
    }
    best.0
}

/// Writes the curves and nodes of `graph` as SWC with [`write_swc`]: each curve's samples
/// with its half-thickness as radius.
///
/// # Errors
/// As [`write_swc`].
pub fn write_graph_swc<const D: usize>(
    w: &mut dyn Write,
    graph: &Graph<D>,
    comment: &str,
) -> io::Result<()> {
    let curves: Vec<SwcCurve<'_, D>> = graph
        .curves
        .iter()
        .map(|c| SwcCurve {
            samples: &c.curve.samples,
            radii: &c.half_thickness,
            closed: c.curve.closed,
        })
        .collect();
    write_swc(w, &curves, &graph.nodes, comment)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text<const D: usize>(curves: &[SwcCurve<'_, D>], nodes: &[Node<D>]) -> String {
        let mut out = Vec::new();
        write_swc(&mut out, curves, nodes, "test").unwrap();
        String::from_utf8(out).unwrap()
    }

    fn node<const D: usize>(
        position: Point<D>,
        kind: NodeKind,
        curves: &[(usize, CurveEnd)],
    ) -> Node<D> {
        Node {
            position,
            kind,
            curves: curves.to_vec(),
        }
    }

    /// A Y: a trunk from (0,0) to the junction (2,0), two branches from it; the second
    /// branch is listed first and ends at the junction, so it is written backward.
    #[test]
    fn a_tree_is_one_connected_skeleton() {
        let trunk = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        let up = [[3.0, 1.0], [2.5, 0.5], [2.0, 0.0]];
        let down = [[2.0, 0.0], [3.0, -1.0]];
        let r3 = [0.5, 0.25, 0.125];
        let curves = [
            SwcCurve {
                samples: &up,
                radii: &r3,
                closed: false,
            },
            SwcCurve {
                samples: &trunk,
                radii: &r3,
                closed: false,
            },
            SwcCurve {
                samples: &down,
                radii: &[0.1, 0.2],
                closed: false,
            },
        ];
        let nodes = [
            node([3.0, 1.0], NodeKind::End, &[(0, CurveEnd::Start)]),
            node(
                [2.0, 0.0],
                NodeKind::Junction,
                &[(0, CurveEnd::End), (1, CurveEnd::End), (2, CurveEnd::Start)],
            ),
            node([0.0, 0.0], NodeKind::End, &[(1, CurveEnd::Start)]),
            node([3.0, -1.0], NodeKind::End, &[(2, CurveEnd::End)]),
        ];
        assert_eq!(
            text(&curves, &nodes),
            "# SWC skeleton\n# test\n# id type x y z radius parent\n\
             1 6 3.0 1.0 0.0 0.5 -1\n\
             2 0 2.5 0.5 0.0 0.25 1\n\
             3 5 2.0 0.0 0.0 0.125 2\n\
             4 0 1.0 0.0 0.0 0.25 3\n\
             5 6 0.0 0.0 0.0 0.5 4\n\
             6 6 3.0 -1.0 0.0 0.2 3\n"
        );
    }

    /// A crossing in 3D: the second curve passes through the first's middle and hangs from
    /// it by both halves; a closed curve's repeated last sample is left out.
    #[test]
    fn a_crossing_curve_hangs_from_the_node_by_both_halves() {
        let a = [[-1.0, 0.0, 1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 1.0]];
        let b = [[0.0, -1.0, 1.0], [0.0, 0.0, 1.0], [0.0, 1.0, 1.0]];
        let ring = [
            [5.0, 0.0, 0.0],
            [6.0, 0.0, 0.0],
            [6.0, 1.0, 0.0],
            [5.0, 0.0, 0.0],
        ];
        let r = [1.0, 2.0, 3.0];
        let curves = [
            SwcCurve {
                samples: &a,
                radii: &r,
                closed: false,
            },
            SwcCurve {
                samples: &b,
                radii: &r,
                closed: false,
            },
            SwcCurve {
                samples: &ring,
                radii: &[1.0, 1.0, 1.0, 1.0],
                closed: true,
            },
        ];
        let nodes = [node(
            [0.0, 0.0, 1.0],
            NodeKind::Crossing,
            &[(0, CurveEnd::Through), (1, CurveEnd::Through)],
        )];
        let t = text(&curves, &nodes);
        let rows: Vec<Vec<&str>> = t
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split(' ').collect())
            .collect();
        let parents: Vec<&str> = rows.iter().map(|r| r[6]).collect();
        assert_eq!(parents, ["-1", "1", "2", "2", "2", "-1", "6", "7"]);
        assert_eq!(rows[1][..2], ["2", "5"]);
        assert_eq!(rows[3][2..5], ["0.0", "1.0", "1.0"]);
        assert_eq!(rows[4][2..5], ["0.0", "-1.0", "1.0"]);
        assert_eq!(rows.len(), 3 + 2 + 3);
    }

    #[test]
    fn bad_input_is_refused() {
        let a = [[0.0, 0.0], [1.0, 0.0]];
        let curves = [SwcCurve {
            samples: &a,
            radii: &[1.0],
            closed: false,
        }];
        let e = write_swc(&mut Vec::new(), &curves, &[], "").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        let curves = [SwcCurve {
            samples: &a,
            radii: &[1.0, 1.0],
            closed: false,
        }];
        let nodes = [node([0.0, 0.0], NodeKind::End, &[(3, CurveEnd::Start)])];
        assert!(write_swc(&mut Vec::new(), &curves, &nodes, "").is_err());
    }
}
