//! Pieces of the `cloudcurve-result` JSON documents (DESIGN §3) that borrow from a result:
//! point lists and the B-spline object, serialised straight from their slices without
//! building a tree of JSON values first. The pipe document ([`super::pipe_json`]) is built
//! from them; they write the same bytes as the curve document's ([`super::result_json`]).

use crate::bspline::BSpline;
use crate::point::{Point, Real};
use serde::ser::{SerializeSeq, Serializer};
use serde::Serialize;

/// A list of points serialised as arrays of numbers, straight from the slice.
pub(crate) struct Points<'a, const D: usize>(pub(crate) &'a [Point<D>]);

impl<const D: usize> Serialize for Points<'_, D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.len()))?;
        for p in self.0 {
            seq.serialize_element(&p[..])?;
        }
        seq.end()
    }
}

/// The `curve` object: `type` (`"bspline"`), `degree`, `periodic`, `domain`, `knots`,
/// `control_points`.
#[derive(Serialize)]
pub(crate) struct Curve<'a, const D: usize> {
    #[serde(rename = "type")]
    kind: &'static str,
    degree: usize,
    periodic: bool,
    domain: [Real; 2],
    knots: &'a [Real],
    control_points: Points<'a, D>,
}

impl<'a, const D: usize> Curve<'a, D> {
    /// The object of `curve`, borrowing its knots and control points.
    pub(crate) fn of(curve: &'a BSpline<D>) -> Self {
        let (u0, u1) = curve.domain();
        Curve {
            kind: "bspline",
            degree: curve.degree(),
            periodic: curve.is_closed(),
            domain: [u0, u1],
            knots: curve.knots(),
            control_points: Points(curve.control_points()),
        }
    }
}
