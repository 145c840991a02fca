"""The CAD exports of swept surfaces (a profile curve swept by a rotation or a screw motion
about an axis) read back by independent readers, which must reproduce the exact surface

    X(θ, v) = axis_point + ρ (cos θ · reference + sin θ · (direction × reference))
              + (z + pitch · θ) · direction,   (ρ, z) = profile(v),

evaluated here from each case's JSON with scipy:

- IGES: OpenCASCADE (`cadquery-ocp`) reads entity 120 (surface of revolution, pitch 0) and
  entity 128 (B-spline surface, pitch ≠ 0); pyiges parses 110/126 and 128 (120 only as raw
  parameters), and its numbers are evaluated with scipy;
- STEP: OpenCASCADE reads `SURFACE_OF_REVOLUTION` (in a `RECTANGULAR_TRIMMED_SURFACE`) and
  `B_SPLINE_SURFACE_WITH_KNOTS`.

The cases (`NAME.json`, `NAME.igs`, `NAME.step` in one directory) are written by the example
`swept_cad_cases` ($CLOUDCURVE_SWEPT_CASES_BIN, or target/release/examples/swept_cad_cases of
this workspace: `cargo build --release -p cloudcurve --example swept_cad_cases`); the tests
are skipped without it. The JSON holds the axis (`point`, `direction`, `reference`), the
`pitch`, the `sweep` (`start_angle`, `end_angle`) and the profile (`closed`, and the curve's
`degree`, `knots`, `control_points` as stored, wrapped for a closed curve).
"""

import json
import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import BSpline

from conftest import MEASURED, ROOT

#: The exact surfaces (120, SURFACE_OF_REVOLUTION): largest distance / extent.
EXACT_TOLERANCE = 1e-9
#: The B-spline surfaces (128, B_SPLINE_SURFACE_WITH_KNOTS) are within this share of the
#: largest distance of a profile control point from the axis (SWEPT_SURFACE_TOLERANCE of
#: cloudcurve::io); a little is added for rounding.
BSPLINE_TOLERANCE = 1e-8

CASES_BIN = Path(
    os.environ.get(
        "CLOUDCURVE_SWEPT_CASES_BIN", ROOT / "target" / "release" / "examples" / "swept_cad_cases"
    )
)


def require_ocp():
    """OCP, or a skip (a failure when $CLOUDCURVE_REQUIRE_OCP is set, as in CI)."""
    if os.environ.get("CLOUDCURVE_REQUIRE_OCP"):
        import OCP  # noqa: F401  (an ImportError fails the test)
    return pytest.importorskip("OCP")


@dataclass
class Swept:
    """One case: the surface as its JSON describes it, and its files."""

    name: str
    point: np.ndarray
    direction: np.ndarray
    reference: np.ndarray
    pitch: float
    start: float
    end: float
    closed: bool
    degree: int
    knots: np.ndarray
    control_points: np.ndarray  # (n, 2): (ρ, z)
    dir: Path

    @classmethod
    def read(cls, path):
        d = json.loads(path.read_text())
        curve = d["profile"]["curve"]
        return cls(
            name=path.stem,
            point=np.array(d["axis"]["point"], dtype=float),
            direction=np.array(d["axis"]["direction"], dtype=float),
            reference=np.array(d["axis"]["reference"], dtype=float),
            pitch=float(d["pitch"]),
            start=float(d["sweep"]["start_angle"]),
            end=float(d["sweep"]["end_angle"]),
            closed=bool(d["profile"]["closed"]),
            degree=int(curve["degree"]),
            knots=np.array(curve["knots"], dtype=float),
            control_points=np.array(curve["control_points"], dtype=float),
            dir=path.parent,
        )

    def path(self, ext):
        return self.dir / f"{self.name}.{ext}"

    @property
    def helical(self):
        return self.pitch != 0.0

    @property
    def domain(self):
        """The profile's parameter domain [t_p, t_n]. A closed curve is stored wrapped (its
        last p control points repeat the first), which scipy's BSpline(t, c, k) evaluates
        as it is on this domain."""
        p, n = self.degree, len(self.control_points)
        return float(self.knots[p]), float(self.knots[n])

    @property
    def sweep(self):
        """The angle range a reader's surface covers: a rotation at most one turn."""
        return self.end - self.start if self.helical else min(self.end - self.start, 2 * np.pi)

    @property
    def largest_radius(self):
        return float(np.abs(self.control_points[:, 0]).max())

    def profile(self, v):
        """(ρ, z) at the parameters v, (n, 2)."""
        return BSpline(self.knots, self.control_points, self.degree)(np.asarray(v))

    def exact(self, theta, v):
        """The surface points X(θ, v) for paired arrays θ and v, (n, 3)."""
        theta = np.asarray(theta, dtype=float)
        rz = self.profile(v)
        binormal = np.cross(self.direction, self.reference)
        radial = np.cos(theta)[:, None] * self.reference + np.sin(theta)[:, None] * binormal
        along = rz[:, 1] + self.pitch * theta
        return self.point + rz[:, :1] * radial + along[:, None] * self.direction

    def grid(self, n_theta=41, n_v=21):
        """Paired (θ, v) on a grid over the sweep and the profile's domain, ends included."""
        theta = np.linspace(self.start, self.start + self.sweep, n_theta)
        v = np.linspace(*self.domain, n_v)
        t, s = np.meshgrid(theta, v, indexing="ij")
        return t.ravel(), s.ravel()

    def extent(self, points):
        return float(np.linalg.norm(points.max(0) - points.min(0)))

    def bound(self, points):
        """The largest distance allowed between a reader's surface and the exact one."""
        if self.helical:
            return BSPLINE_TOLERANCE * self.largest_radius + 1e-12 * self.extent(points)
        return EXACT_TOLERANCE * self.extent(points)


@pytest.fixture(scope="session")
def swept_dir(tmp_path_factory):
    if not CASES_BIN.exists():
        pytest.skip(
            f"{CASES_BIN} not found: build it with "
            "`cargo build --release -p cloudcurve --example swept_cad_cases`"
        )
    d = tmp_path_factory.mktemp("swept")
    p = subprocess.run([str(CASES_BIN), str(d)], capture_output=True, text=True)
    assert p.returncode == 0, f"{CASES_BIN}: {p.stderr}"
    # Two cases from the command line itself: generated scans, reconstructed by `revolve`.
    cli = os.environ.get("CLOUDCURVE_BIN", str(ROOT / "target" / "release" / "cloudcurve"))
    if Path(cli).exists():
        for surface in CLI_SURFACES:
            xyz = d / f"{surface}.xyz"
            for args in (
                ["generate", "surface", "--surface", surface, "-n", "4000", "-o", str(xyz), "-q"],
                ["revolve", str(xyz), "-o", str(d / f"cli-{surface}.json"), "-q",
                 "--cad", str(d / f"cli-{surface}.igs"), "--cad", str(d / f"cli-{surface}.step")],
            ):
                p = subprocess.run([cli, *args], capture_output=True, text=True)
                assert p.returncode == 0, f"{cli} {' '.join(args)}: {p.stderr}"
    return d


CLI_SURFACES = ["bottle", "spring"]


CASE_NAMES = [
    "revolution-full-open",
    "revolution-full-closed",
    "revolution-partial-open",
    "revolution-partial-closed",
    "helical-open",
    "helical-closed",
]
CASE_NAMES_ALL = CASE_NAMES + [f"cli-{s}" for s in CLI_SURFACES]


@pytest.fixture(params=CASE_NAMES_ALL)
def swept(request, swept_dir):
    path = swept_dir / f"{request.param}.json"
    if request.param.startswith("cli-") and not path.exists():
        pytest.skip("no cloudcurve binary ($CLOUDCURVE_BIN)")
    assert path.exists(), f"no case {request.param} in {swept_dir}"
    return Swept.read(path)


def record(check, case, error, points):
    """Checks the largest distance `error` from the exact surface at `points` against the
    case's bound, and keeps it for the session's summary: over the extent for an exact
    surface, over the largest control point radius ρ_max for a B-spline surface."""
    bound = case.bound(points)
    if case.helical:
        scale, check = case.largest_radius, f"{check} / ρ_max (bound {BSPLINE_TOLERANCE:.0e})"
    else:
        scale = case.extent(points)
    MEASURED.append((check, case.name, error / scale))
    assert error <= bound, f"{check} {case.name}: {error:.3e} > {bound:.3e}"


def test_cases_cover_revolutions_and_helices(swept_dir):
    cases = [Swept.read(p) for p in sorted(swept_dir.glob("*.json")) if not p.stem.startswith("cli-")]
    assert {c.name for c in cases} == set(CASE_NAMES)
    kinds = {(c.helical, c.closed, c.helical or c.sweep >= 2 * np.pi) for c in cases}
    assert kinds == {
        (False, False, True),
        (False, True, True),
        (False, False, False),
        (False, True, False),
        (True, False, True),
        (True, True, True),
    }
    assert any(c.helical and c.end - c.start >= 3 * 2 * np.pi - 1e-12 for c in cases)


def test_json_profile_closed_curves_are_wrapped(swept):
    cps, p = swept.control_points, swept.degree
    if swept.closed:
        np.testing.assert_allclose(cps[-p:], cps[:p], rtol=0, atol=1e-9 * np.ptp(cps, 0).max())
    assert len(swept.knots) == len(cps) + p + 1
    d, r = swept.direction, swept.reference
    assert abs(np.linalg.norm(d) - 1) < 1e-12 and abs(np.linalg.norm(r) - 1) < 1e-12
    assert abs(d @ r) < 1e-12


# --- IGES structure --------------------------------------------------------------------


def iges_sections(path):
    lines = path.read_text().splitlines()
    assert all(len(line) == 80 for line in lines)
    sections = [line[72] for line in lines]
    assert sections == sorted(sections, key="SGDPT".index)
    assert "".join(sorted(set(sections), key="SGDPT".index)) == "SGDPT"
    counts = {s: sections.count(s) for s in "SGDP"}
    assert lines[-1][:32] == "".join(f"{s}{counts[s]:>7}" for s in "SGDP")
    for s in "SGDPT":
        numbers = [int(line[73:]) for line in lines if line[72] == s]
        assert numbers == list(range(1, len(numbers) + 1)), s
    return {s: [line for line in lines if line[72] == s] for s in "SGDPT"}


def test_iges_directory_and_parameter_pointers(swept):
    sec = iges_sections(swept.path("igs"))
    d, p = sec["D"], sec["P"]
    assert len(d) % 2 == 0
    entities = []
    for i in range(0, len(d), 2):
        first, count = int(d[i][8:16]), int(d[i + 1][24:32])
        kind = int(d[i][:8])
        assert int(d[i + 1][:8]) == kind
        owned = p[first - 1 : first - 1 + count]
        assert len(owned) == count
        assert all(int(line[64:72]) == i + 1 for line in owned)
        text = "".join(line[:64].rstrip() for line in owned)
        assert text.endswith(";") and text.count(";") == 1, text[-80:]
        fields = text[:-1].split(",")
        assert int(fields[0]) == kind
        status = d[i][64:72]
        entities.append((kind, status, fields))
    assert sum(int(d[i + 1][24:32]) for i in range(0, len(d), 2)) == len(p)
    if swept.helical:
        ((kind, status, fields),) = entities
        assert (kind, status) == (128, "00000000")
    else:
        assert [(k, s) for k, s, _ in entities] == [
            (110, "00010000"),
            (126, "00010000"),
            (120, "00000000"),
        ]
        fields = entities[2][2]
        assert fields[1:3] == ["1", "3"]  # the line's and the curve's directory entries
        assert float(fields[3]) == 0.0
        assert float(fields[4]) == pytest.approx(swept.sweep, abs=1e-12)


# --- OpenCASCADE -----------------------------------------------------------------------


def occ_messages(reader):
    """The warnings and fails of an OpenCASCADE reader's loading and transfer."""
    messages = []
    lists = (reader.WS().ModelCheckList(False),)
    lists += (reader.WS().TransferReader().TransientProcess().CheckList(False),)
    for checks in lists:
        checks.Start()
        while checks.More():
            c = checks.Value()
            messages += [c.CWarning(i) for i in range(1, c.NbWarnings() + 1)]
            messages += [f"fail: {c.CFail(i)}" for i in range(1, c.NbFails() + 1)]
            checks.Next()
    return messages


def occ_face(path):
    """The one face OpenCASCADE makes of `path`, without a fail or an unexpected warning:
    (face, its surface)."""
    from OCP.BRep import BRep_Tool
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.IGESControl import IGESControl_Reader
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    reader = IGESControl_Reader() if path.suffix == ".igs" else STEPControl_Reader()
    assert reader.ReadFile(str(path)) == IFSelect_RetDone
    assert reader.TransferRoots() == 1
    explorer = TopExp_Explorer(reader.OneShape(), TopAbs_FACE)
    faces = []
    while explorer.More():
        faces.append(TopoDS.Face(explorer.Current()))
        explorer.Next()
    assert len(faces) == 1
    # The one note: the IGES reader makes a surface closed in a direction periodic.
    assert set(occ_messages(reader)) <= {"Surface is made periodic."}, occ_messages(reader)
    return faces[0], BRep_Tool.Surface_s(faces[0])


@pytest.mark.parametrize("ext", ["igs", "step"])
def test_opencascade_surface_is_the_swept_surface(swept, ext):
    require_ocp()
    from OCP.BRepTools import BRepTools
    from OCP.GeomAbs import GeomAbs_BSplineCurve, GeomAbs_BSplineSurface
    from OCP.GeomAbs import GeomAbs_SurfaceOfRevolution
    from OCP.GeomAdaptor import GeomAdaptor_Surface
    from OCP.GeomAPI import GeomAPI_ProjectPointOnSurf
    from OCP.gp import gp_Pnt

    face, surface = occ_face(swept.path(ext))
    adaptor = GeomAdaptor_Surface(surface)
    v0, v1 = swept.domain
    bounds = BRepTools.UVBounds_s(face)
    mirrored = False
    if swept.helical:
        kind = "128" if ext == "igs" else "B_SPLINE_SURFACE_WITH_KNOTS"
        assert adaptor.GetType() == GeomAbs_BSplineSurface
        b = adaptor.BSpline()
        assert b.VDegree() == swept.degree
        assert b.IsVClosed() == swept.closed
        # OpenCASCADE's IGES reader makes a surface closed in v periodic (the seam's
        # repeated poles merged): then it has fewer poles than the file.
        if b.IsVPeriodic():
            assert ext == "igs" and swept.closed
        else:
            assert b.NbVPoles() == len(swept.control_points)
        assert not b.IsURational() and not b.IsVRational()
        # The first parameter is θ itself.
        assert bounds == pytest.approx((swept.start, swept.end, v0, v1), abs=1e-12)
    else:
        kind = "120" if ext == "igs" else "SURFACE_OF_REVOLUTION"
        assert adaptor.GetType() == GeomAbs_SurfaceOfRevolution
        # OpenCASCADE reads entity 120 about the reversed axis, with its angles mirrored
        # (2π − terminate … 2π − start, "to keep the IGES surface normal"): the face's
        # first parameter u then runs from the end of the sweep back to its start. STEP's
        # surface of revolution keeps the axis and the angle.
        mirrored = ext == "igs"
        axis = adaptor.AxeOfRevolution()
        loc, d = axis.Location(), axis.Direction()
        d = np.array([d.X(), d.Y(), d.Z()])
        assert abs(d @ swept.direction - (-1 if mirrored else 1)) < 1e-12
        off = np.array([loc.X(), loc.Y(), loc.Z()]) - swept.point
        assert np.linalg.norm(off - (off @ d) * d) < 1e-12 * (1 + np.linalg.norm(swept.point))
        basis = adaptor.BasisCurve()
        assert basis.GetType() == GeomAbs_BSplineCurve
        assert basis.BSpline().Degree() == swept.degree
        # The angle is measured from the generatrix, which lies at the start angle.
        assert bounds == pytest.approx((0.0, swept.sweep, v0, v1), abs=1e-12)

    theta, v = swept.grid(241, 9)
    exact = swept.exact(theta, v)
    # By parameters: the surface at (u(θ), v) is the exact X(θ, v).
    if swept.helical:
        u = theta
    elif mirrored:
        u = swept.sweep - (theta - swept.start)
    else:
        u = theta - swept.start
    values = np.array([[q.X(), q.Y(), q.Z()] for q in map(surface.Value, u, v)])
    error = float(np.linalg.norm(values - exact, axis=1).max())
    record(f"swept {ext} OpenCASCADE {kind} Value(u, v)", swept, error, exact)
    # By projection: every exact point lies on the surface (whatever its parametrisation).
    distances = []
    for q in exact[::9]:
        projector = GeomAPI_ProjectPointOnSurf(gp_Pnt(*q), surface)
        assert projector.NbPoints() > 0
        distances.append(projector.LowerDistance())
    error = max(distances)
    record(f"swept {ext} OpenCASCADE {kind} projection", swept, error, exact)


# --- pyiges ----------------------------------------------------------------------------


def rotate(points, origin, axis, angles):
    """`points` (n, 3) turned right-handedly by `angles` (n) about the line (origin, axis)."""
    axis = axis / np.linalg.norm(axis)
    p = points - origin
    c, s = np.cos(angles)[:, None], np.sin(angles)[:, None]
    along = (p @ axis)[:, None] * axis
    return origin + along + c * (p - along) + s * np.cross(axis, p)


def test_pyiges_parses_and_evaluates(swept):
    pyiges = pytest.importorskip("pyiges")
    iges = pyiges.read(str(swept.path("igs")))
    theta, v = swept.grid(21, 11)
    exact = swept.exact(theta, v)
    if swept.helical:
        (surface,) = iges.bspline_surfaces()
        k1, k2, m1, m2 = surface.k1, surface.k2, surface.m1, surface.m2
        assert (m2, k2 + 1) == (swept.degree, len(swept.control_points))
        assert surface.flag2 == swept.closed  # closed in the second direction (v)
        assert surface.flag3  # polynomial
        assert set(surface.weights) == {1.0}
        # The first index varies fastest: rows of constant v.
        cps = surface.control_points().reshape(k2 + 1, k1 + 1, 3)
        t1, t2 = np.asarray(surface.knot1), np.asarray(surface.knot2)
        assert (t1[m1], t1[-1 - m1]) == (swept.start, swept.end)
        nu = BSpline.design_matrix(theta, t1, m1).toarray()
        nv = BSpline.design_matrix(v, t2, m2).toarray()
        points = np.einsum("ia,ib,bak->ik", nu, nv, cps)
        kind = "128"
    else:
        by_type = {}
        for e in iges:
            by_type.setdefault(e.d["entity_type_number"], []).append(e)
        assert sorted(by_type) == [110, 120, 126]
        (revolution,) = by_type[120]
        fields = [f.strip() for f in revolution.parameters[0]]
        line_de, curve_de = int(fields[1]), int(fields[2])
        start_angle, end_angle = float(fields[3]), float(fields[4])
        line, curve = iges[line_de], iges[curve_de]
        (a, b) = line.coordinates
        assert curve.M == swept.degree and (curve.V0, curve.V1) == swept.domain
        w = np.asarray(curve.W)
        g = BSpline(curve.T, np.asarray(curve.control_points) * w[:, None], curve.M)(v)
        g = g / BSpline(curve.T, w, curve.M)(v)[:, None]
        assert end_angle - start_angle == pytest.approx(swept.sweep, abs=1e-12)
        points = rotate(g, a, b - a, start_angle + theta - swept.start)
        kind = "120 (110 + 126 rotated here)"
    error = float(np.linalg.norm(points - exact, axis=1).max())
    record(f"swept igs pyiges {kind}", swept, error, exact)
