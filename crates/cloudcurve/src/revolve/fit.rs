//! The motion refined against the positions: alternating profile fits and Gauss–Newton steps
//! on the points' distances to the swept profile and the normals' angles to the motion.

use super::complex::{biweight, median};
use super::motion::{perpendicular, wrap_angle, HalfPlane, Motion};
use crate::error::Result;
use crate::metrics::PolylineIndex;
use crate::pipe::frames::cross;
use crate::point::{add_scaled, dot, norm, normalize, sub, Point, Real};
use crate::reconstruct::{reconstruct, ReconstructParams};
use std::f64::consts::TAU;

/// Profile fits per model (each followed by [`STEPS`] Gauss–Newton steps).
pub const ROUNDS: usize = 3;

/// Gauss–Newton (Levenberg–Marquardt) steps after each profile fit.
pub const STEPS: usize = 4;

/// A helical profile is wrapped modulo the lead `2π|p|` only when the lead exceeds this share
/// of the cloud's RMS size. A shorter lead is a fine thread (unwrapped, its profile is the
/// whole zig-zag along the part, still one curve) or noise in the pitch of a surface of
/// revolution (wrapping it would fold the profile onto itself).
pub const WRAP_MIN_LEAD: Real = 0.1;

/// How a model fitted: its motion (unit frame), and the thickness of its profile band.
#[derive(Debug, Clone)]
pub struct ModelFit {
    /// The motion.
    pub motion: Motion,
    /// Robust RMS (1.4826 × median absolute value) of the points' distances to the fitted
    /// profile, in the half-plane, at the end.
    pub thickness: Real,
    /// Robust RMS of the normals' angle residuals at the end.
    pub angle: Real,
    /// Gauss–Newton steps taken (accepted or not).
    pub steps: usize,
    /// Whether the profile was wrapped modulo the lead in the last round.
    pub wrapped: bool,
}

/// Per-point state of the map into the half-plane: the total angle (unwrapped across turns,
/// kept continuous from step to step).
struct Unwrapped {
    theta: Vec<Real>,
}

/// `(ρ, z − p θ_total)` with `θ_total` continued from `previous`.
fn map_continuous(h: &HalfPlane, x: &Point<3>, previous: Real) -> (Real, Real, Real) {
    let m = h.map(x);
    let theta = previous + wrap_angle(m.theta - previous);
    let along = m.z + h.motion.pitch * m.theta;
    (m.rho, along - h.motion.pitch * theta, theta)
}

/// The motion moved by `d` (2 angles tilting the axis, 2 shifts of its point, and for a
/// helical model the pitch).
fn perturbed(base: &Motion, d: &[Real]) -> Motion {
    let a = base.direction;
    let u1 = perpendicular(&a);
    let u2 = cross(&a, &u1);
    let dir = normalize(&add_scaled(&add_scaled(&a, &u1, d[0]), &u2, d[1])).unwrap_or(a);
    let point = add_scaled(&add_scaled(&base.point, &u1, d[2]), &u2, d[3]);
    Motion {
        point,
        direction: dir,
        pitch: base.pitch + d.get(4).copied().unwrap_or(0.0),
    }
}

/// Solves the small dense system `m x = b` (Gaussian elimination, partial pivoting).
pub(crate) fn solve(mut m: Vec<Vec<Real>>, mut b: Vec<Real>) -> Option<Vec<Real>> {
    let n = b.len();
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        let pivot = m[piv][col].abs();
        if pivot.is_nan() || pivot <= 1e-300 {
            return None;
        }
        m.swap(col, piv);
        b.swap(col, piv);
        for r in (col + 1)..n {
            let f = m[r][col] / m[col][col];
            for c in col..n {
                m[r][c] -= f * m[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: Real = ((r + 1)..n).map(|c| m[r][c] * x[c]).sum();
        x[r] = (b[r] - s) / m[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The lead `2π|p|` when the profile is to be wrapped modulo it: above [`WRAP_MIN_LEAD`] ×
/// `size` (the cloud's RMS size in the same units).
pub fn wrap_lead(pitch: Real, size: Real) -> Option<Real> {
    let lead = TAU * pitch.abs();
    (pitch != 0.0 && lead > WRAP_MIN_LEAD * size).then_some(lead)
}

/// Where to cut the `z` axis for wrapping modulo `lead`: the start of the emptiest of 64
/// bins of `z mod lead` (a gap of a closed profile), so that the window `[z₀, z₀ + lead)`
/// splits the profile where it has fewest points.
pub fn wrap_start(z: &[Real], lead: Real) -> Real {
    const BINS: usize = 64;
    let mut count = [0usize; BINS];
    for &v in z {
        let b = ((v.rem_euclid(lead) / lead) * BINS as Real) as usize;
        count[b.min(BINS - 1)] += 1;
    }
    let best = (0..BINS).min_by_key(|&b| (count[b], b)).unwrap_or(0);
    best as Real * lead / BINS as Real
}

/// Sets each total angle so that `z − p θ` falls in `[z₀, z₀ + lead)`: whole turns added.
fn wrap_into_window(
    h: &HalfPlane,
    points: &[Point<3>],
    state: &mut Unwrapped,
    lead: Real,
    z0: Real,
) {
    let p = h.motion.pitch;
    for (x, theta) in points.iter().zip(state.theta.iter_mut()) {
        let m = h.map(x);
        let along = m.z + p * m.theta;
        let zeta = along - p * m.theta;
        let shift = ((zeta - z0) / lead).floor();
        // ζ − shift·lead = along − p (θ + shift·2π sign p).
        *theta = m.theta + shift * TAU * p.signum();
    }
}

/// The mapped cloud, the profile's indexes (with the copies one lead up and down), their
/// polylines, and whether the profile is closed.
type ProfileFit = (
    Vec<Point<2>>,
    Vec<PolylineIndex<2>>,
    Vec<Vec<Point<2>>>,
    bool,
);

/// The profile of the current motion: maps (and for a wrapped helical model, wraps) the
/// points into the half-plane and runs the curve pipeline there. Returns the mapped cloud and
/// the profile polyline with its copies shifted by ± the lead.
fn profile(
    h: &HalfPlane,
    points: &[Point<3>],
    state: &mut Unwrapped,
    lead: Option<Real>,
    params: &ReconstructParams,
) -> Result<ProfileFit> {
    if let Some(lead) = lead {
        let z: Vec<Real> = points.iter().map(|x| h.map(x).z).collect();
        let z0 = wrap_start(&z, lead);
        wrap_into_window(h, points, state, lead, z0);
    } else {
        for (x, t) in points.iter().zip(state.theta.iter_mut()) {
            *t = h.map(x).theta;
        }
    }
    let cloud: Vec<Point<2>> = points
        .iter()
        .zip(&state.theta)
        .map(|(x, &t)| {
            let (rho, z, _) = map_continuous(h, x, t);
            [rho, z]
        })
        .collect();
    let r = reconstruct(&cloud, params)?;
    let samples = r.curve.samples.clone();
    let closed = r.curve.closed;
    let lines = lead_copies(samples, lead);
    let copies = lines
        .iter()
        .map(|l| PolylineIndex::new(l, closed))
        .collect();
    Ok((cloud, copies, lines, closed))
}

/// The foot of `u` on the profile (nearest copy): the foot point and the unit normal of its
/// segment, or `None` at an open end of the profile (the point lies beyond it).
fn foot(
    copies: &[PolylineIndex<2>],
    polylines: &[Vec<Point<2>>],
    closed: bool,
    u: &Point<2>,
) -> Option<(Point<2>, Point<2>)> {
    let mut best: Option<(Real, usize, crate::metrics::Closest)> = None;
    for (k, index) in copies.iter().enumerate() {
        if let Some(c) = index.closest(u) {
            if best.as_ref().is_none_or(|b| c.distance < b.0) {
                best = Some((c.distance, k, c));
            }
        }
    }
    let (_, k, c) = best?;
    let line = &polylines[k];
    let n = line.len();
    if n < 2 {
        return None;
    }
    if !closed && ((c.segment == 0 && c.t <= 0.0) || (c.segment + 2 >= n && c.t >= 1.0)) {
        return None;
    }
    let a = line[c.segment];
    let b = line[(c.segment + 1) % n];
    let t = normalize(&sub(&b, &a))?;
    let f = add_scaled(&a, &sub(&b, &a), c.t);
    Some((f, [-t[1], t[0]]))
}

/// Refines `start` (unit frame: the points centred, RMS size 1) against `points` and `normals`: [`ROUNDS`] profile fits, each
/// followed by [`STEPS`] Levenberg–Marquardt steps on
/// `Σ ψ(rᵢ) (rᵢ/σ_r)² + Σ ψ(eᵢ) (eᵢ/σ_e)²`, where `rᵢ` is point `i`'s signed distance (in the
/// half-plane, along the normal of its foot) to the profile and `eᵢ = ⟨nᵢ, v⟩/|v|` its
/// normal's angle residual to the motion; σ are robust scales and ψ Tukey's biweight, both
/// fixed for a round. Points beyond an open end of the profile (no foot on it: a rim, an
/// inner hole not reached) are left out of `r`. The pitch is held at `start.pitch` unless
/// `helical`. Without `use_normals` only the distances count (normals estimated from the
/// same positions add nothing but their bias at the edges of a scan). Derivatives by forward differences in the 4 (or 5) motion parameters.
///
/// # Errors
/// The curve pipeline's, when the mapped points are not a curve (a free-form surface).
pub fn refine_motion(
    points: &[Point<3>],
    normals: &[Point<3>],
    start: Motion,
    reference: &Point<3>,
    helical: bool,
    use_normals: bool,
    params: &ReconstructParams,
) -> Result<ModelFit> {
    let mut motion = start;
    let n = points.len();
    let mut state = Unwrapped {
        theta: vec![0.0; n],
    };
    let dims = if helical { 5 } else { 4 };
    let mut steps = 0;
    let mut thickness = Real::NAN;
    let mut angle = Real::NAN;
    let mut wrapped = false;
    for _round in 0..ROUNDS {
        let h = HalfPlane::new(motion, reference);
        // A helical model is wrapped modulo the lead when, unwrapped, its points span more
        // than 1.5 leads along the axis (several turns: a spring's coils, a thread's teeth);
        // else (a patch of less than a turn) it is mapped as it is. When that is no curve,
        // the other choice is tried.
        let wrap = if helical {
            wrap_lead(motion.pitch, 1.0)
        } else {
            None
        };
        let lead = wrap.filter(|&l| {
            let (lo, hi) =
                points
                    .iter()
                    .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), x| {
                        let z = h.map(x).z;
                        (lo.min(z), hi.max(z))
                    });
            hi - lo > 1.5 * l
        });
        let (fitted, used) = match profile(&h, points, &mut state, lead, params) {
            Ok(f) => (f, lead),
            Err(e) => {
                let other = if lead.is_some() { None } else { wrap };
                if other.is_none() && lead.is_none() {
                    return Err(e);
                }
                (
                    profile(&h, points, &mut state, other, params).map_err(|_| e)?,
                    other,
                )
            }
        };
        wrapped = used.is_some();
        let (_cloud, copies, polylines, closed) = fitted;
        let mut lambda = 1e-3;
        for _step in 0..=STEPS {
            // Residuals at the current motion, with feet, scales and weights fixed.
            let h = HalfPlane::new(motion, reference);
            let mut feet: Vec<Option<(Point<2>, Point<2>)>> = Vec::with_capacity(n);
            let mut r = Vec::with_capacity(n);
            let mut e = Vec::with_capacity(n);
            for i in 0..n {
                let (rho, z, t) = map_continuous(&h, &points[i], state.theta[i]);
                state.theta[i] = t;
                let u = [rho, z];
                let f = foot(&copies, &polylines, closed, &u);
                r.push(f.map(|(f, m)| dot(&m, &sub(&u, &f))).unwrap_or(Real::NAN));
                feet.push(f);
                let v = motion.velocity(&points[i]);
                e.push(dot(&normals[i], &v) / norm(&v).max(1e-9));
            }
            let mut ar: Vec<Real> = r
                .iter()
                .filter(|x| x.is_finite())
                .map(|x| x.abs())
                .collect();
            let mut ae: Vec<Real> = e.iter().map(|x| x.abs()).collect();
            let sr = (1.4826 * median(&mut ar)).max(1e-12);
            let se = (1.4826 * median(&mut ae)).max(1e-9);
            thickness = sr;
            angle = se;
            if _step == STEPS {
                break;
            }
            let wr: Vec<Real> = r
                .iter()
                .map(|x| {
                    if x.is_finite() {
                        biweight(x / (4.685 * sr))
                    } else {
                        0.0
                    }
                })
                .collect();
            let we: Vec<Real> = e
                .iter()
                .map(|x| {
                    if use_normals {
                        biweight(x / (4.685 * se))
                    } else {
                        0.0
                    }
                })
                .collect();
            let residuals = |m: &Motion| -> Vec<Real> {
                let h = HalfPlane::new(*m, reference);
                let mut out = Vec::with_capacity(2 * n);
                for i in 0..n {
                    let rr = match feet[i] {
                        Some((f, nm)) if wr[i] > 0.0 => {
                            let (rho, z, _) = map_continuous(&h, &points[i], state.theta[i]);
                            wr[i].sqrt() * dot(&nm, &sub(&[rho, z], &f)) / sr
                        }
                        _ => 0.0,
                    };
                    out.push(rr);
                    let v = m.velocity(&points[i]);
                    out.push(we[i].sqrt() * dot(&normals[i], &v) / norm(&v).max(1e-9) / se);
                }
                out
            };
            let base = residuals(&motion);
            let cost = |v: &[Real]| v.iter().map(|x| x * x).sum::<Real>();
            let c0 = cost(&base);
            let delta = 1e-6;
            let jac: Vec<Vec<Real>> = (0..dims)
                .map(|k| {
                    let mut d = vec![0.0; dims];
                    d[k] = delta;
                    let rk = residuals(&perturbed(&motion, &d));
                    rk.iter().zip(&base).map(|(a, b)| (a - b) / delta).collect()
                })
                .collect();
            let mut jtj = vec![vec![0.0; dims]; dims];
            let mut jtr = vec![0.0; dims];
            for a in 0..dims {
                for b in 0..dims {
                    jtj[a][b] = jac[a].iter().zip(&jac[b]).map(|(x, y)| x * y).sum();
                }
                jtr[a] = -jac[a].iter().zip(&base).map(|(x, y)| x * y).sum::<Real>();
            }
            steps += 1;
            let mut improved = false;
            for _try in 0..8 {
                let mut m = jtj.clone();
                for (k, row) in m.iter_mut().enumerate() {
                    row[k] += lambda * (jtj[k][k] + 1e-12);
                }
                let Some(d) = solve(m, jtr.clone()) else {
                    lambda *= 10.0;
                    continue;
                };
                let candidate = perturbed(&motion, &d);
                if cost(&residuals(&candidate)) < c0 {
                    motion = candidate;
                    lambda = (lambda / 10.0).max(1e-9);
                    improved = true;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
    }
    Ok(ModelFit {
        motion,
        thickness,
        angle,
        steps,
        wrapped,
    })
}

/// Candidate pitches of [`search_pitch`] on each side of 0.
pub const PITCH_CANDIDATES: usize = 200;

/// The pitch whose unwrapped map into the half-plane occupies the fewest cells of a grid of
/// side `cell`: a global search that the noisy normals' linear complex cannot give (its
/// pitch may be off by its own size, or of the wrong sign, with estimated normals). The
/// candidates are `start.pitch` and `k · p_max / PITCH_CANDIDATES` for
/// `|k| ≤ PITCH_CANDIDATES`, where `p_max` moves the points by their whole extent along the
/// axis in one turn. Unwrapped, the right pitch maps a helical surface onto thin curves (a
/// spring's coils onto stacked loops, a thread onto its zig-zag) and any other smears them;
/// a surface of revolution is thinnest at 0. Ties go to the smaller `|p|`.
pub fn search_pitch(points: &[Point<3>], start: &Motion, reference: &Point<3>, cell: Real) -> Real {
    let h0 = HalfPlane::new(*start, reference);
    let mapped: Vec<(Real, Real, Real)> = points
        .iter()
        .map(|x| {
            let m = h0.map(x);
            (m.rho, m.z + start.pitch * m.theta, m.theta)
        })
        .collect();
    let (lo, hi) = mapped
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), m| {
            (lo.min(m.1), hi.max(m.1))
        });
    let p_max = (hi - lo).max(cell) / TAU;
    let occupancy = |p: Real| -> usize {
        let mut cells: Vec<(i64, i64)> = mapped
            .iter()
            .map(|&(rho, along, theta)| {
                (
                    (rho / cell).floor() as i64,
                    ((along - p * theta) / cell).floor() as i64,
                )
            })
            .collect();
        cells.sort_unstable();
        cells.dedup();
        cells.len()
    };
    let n = PITCH_CANDIDATES as i64;
    let mut best = (occupancy(start.pitch), start.pitch.abs(), start.pitch);
    for k in -n..=n {
        let p = k as Real * p_max / n as Real;
        let o = occupancy(p);
        if (o, p.abs()) < (best.0, best.1) {
            best = (o, p.abs(), p);
        }
    }
    best.2
}

/// A profile polyline and, for a profile wrapped modulo `lead`, its copies one lead down and
/// up (a point near the window's edge may be nearest to the profile across it).
pub fn lead_copies(samples: Vec<Point<2>>, lead: Option<Real>) -> Vec<Vec<Point<2>>> {
    let mut lines = vec![samples];
    if let Some(l) = lead {
        for s in [-1.0, 1.0] {
            let shifted = lines[0].iter().map(|p| [p[0], p[1] + s * l]).collect();
            lines.push(shifted);
        }
    }
    lines
}
