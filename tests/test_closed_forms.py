"""The horizon core against the closed forms of help/method.html §9, plus
symmetry (rotation, mirroring) and search-radius properties.

Default settings throughout (DEFAULT_SECTORS = 48 sectors, centre rays) unless a test says
otherwise.  Tolerances: planes 1e-6, other closed forms 2e-3 (method.html §9: the
remaining error of a closed form written for the raster's geometry is about
1e-4).  A case that fails against the present core is kept, marked
``xfail(strict=True)`` with the error measured when it was written (see
KNOWN_FAILURES): when the core is fixed the strict mark fails, and the mark is
to be removed.

Run: ``python -m pytest -q -p no:qgis tests/test_closed_forms.py`` (also under
pytest-qgis); SKYSHADE_MEASURE=1 runs without the xfail marks, to see the
present numbers.
"""
import functools
import math
import os
import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import _pkg  # noqa: E402,F401  (registers the repository root as package "skyshade")
import reference as ref  # noqa: E402
import synthetic as S  # noqa: E402

from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import (DEFAULT_SECTORS, HorizonSweep, sky_radiance)  # noqa: E402
from skyshade.core.horizon.refine import sweep_needs  # noqa: E402

TOL_PLANE = 1e-6
TOL = 2e-3
SECTOR_CENTRE, SECTOR_MEAN, SECTOR_MAX = 0, 1, 2


# ---------------------------------------------------------------------------
# the cases
# ---------------------------------------------------------------------------
def _profile_v():
    # a V valley between plateaus: 30 m falling over 20 cells, rising 15 m over 15 cells
    return np.concatenate([np.full(5, 30.0), np.linspace(30, 0, 21)[1:],
                           np.linspace(0, 15, 16)[1:], np.full(6, 15.0)])


def _profile_v_edge():
    # the same valley whose far ridge is the raster's last column
    return np.concatenate([np.linspace(30, 0, 21), np.linspace(0, 15, 16)[1:]])


def _profile_tilted_floor():
    # a floor tilted 0.3 across the axis between a 20 m step (two cells) and a 36.6 m rise
    return np.concatenate([np.full(6, 25.0), np.linspace(25, 5, 3)[1:],
                           np.linspace(5, 5 - 0.3 * 22, 23)[1:],
                           np.linspace(5 - 0.3 * 22, 30, 4)[1:], np.full(6, 30.0)])


def _profile_random(seed=7):
    # piecewise linear through random knots 5-8 cells apart, heights 0-20 m
    rng = np.random.default_rng(seed)
    knots = np.cumsum(rng.integers(5, 9, size=8))
    heights = rng.uniform(0, 20, size=knots.size)
    x = np.arange(knots[-1] + 1)
    return np.interp(x, np.concatenate([[0], knots]), np.concatenate([[heights[0]], heights]))


CASES = {
    "canyon-ns": lambda: S.canyon(orientation="ns"),
    "canyon-ew": lambda: S.canyon(orientation="ew"),
    "canyon-ns-H2W": lambda: S.canyon(H=20.0),
    "canyon-ns-H0.5W": lambda: S.canyon(H=5.0),
    "canyon-diag": lambda: S.canyon(orientation="diag"),
    "canyon-antidiag": lambda: S.canyon(orientation="antidiag"),
    "trench-1-cell": lambda: S.canyon(H=1.0, n_floor=1, plateau=6, offsets=[0]),
    "trench-3-cells": lambda: S.canyon(H=3.0, n_floor=3, plateau=6, offsets=[0]),
    "ramp-ns": lambda: S.ramp(orientation="ns"),
    "ramp-ew": lambda: S.ramp(orientation="ew"),
    "pit": lambda: S.cylindrical_pit(),
    "bowl": lambda: S.spherical_bowl(),
    "profile-V": lambda: S.extruded_profile(_profile_v()),
    "profile-V-ew": lambda: S.extruded_profile(_profile_v(), orientation="ew"),
    "profile-V-ridge-at-edge": lambda: S.extruded_profile(_profile_v_edge()),
    "profile-tilted-floor": lambda: S.extruded_profile(_profile_tilted_floor()),
    "profile-random": lambda: S.extruded_profile(_profile_random()),
    "smooth-canyon-ns": lambda: S.smooth_canyon(orientation="ns"),
    "smooth-canyon-diag": lambda: S.smooth_canyon(orientation="diag"),
    "smooth-canyon-antidiag": lambda: S.smooth_canyon(orientation="antidiag"),
    # points 2 cells from a 30 m wall (H/d = 10): 32 sectors cannot integrate that to
    # 2e-3 (core = exact reference = 3.9e-3 off), so only its sampled form is tested
    "canyon-ns-tall-walls": lambda: S.canyon(H=30.0, n_floor=29, plateau=8),
}
SAMPLED_ONLY = {"canyon-ns-tall-walls"}
CONTINUOUS = [n for n in CASES if n not in SAMPLED_ONLY]

# Failures of the present core, per test, with the numbers measured when the test was
# written ("ref": the exact bilinear reference at the same 32 azimuths).  Set
# SKYSHADE_MEASURE=1 to run without these marks and see the current numbers.
_DIAG = ("measured max|dV| 2.6e-2 (the exact bilinear reference at 32 azimuths: 2.2e-2): a "
         "vertical-wall canyon along a diagonal is a staircase; neither the core nor the exact "
         "bilinear surface has the one-cell-ramp width (n+1) c/sqrt(2), so this closed form "
         "is ill-posed at this size (smooth-canyon-diag is the well-posed diagonal case)")
KNOWN_FAILURES = {
    "V": {"canyon-diag": _DIAG, "canyon-antidiag": _DIAG},
    "V-sampled": {"canyon-diag": _DIAG, "canyon-antidiag": _DIAG},
    "SVF": {"canyon-diag": "SVF 1.5e-2; " + _DIAG, "canyon-antidiag": "SVF 1.5e-2; " + _DIAG},
    "geographic": {
        (70, 0.25): "measured max|dV| 1.1e-3 (ref 2e-5): sweep lines are straight in index "
                    "space with the slope of the central row's dx, so where dx differs (2.2:1 "
                    "over 40-70 N) a line's metric azimuth is not the sector's",
        (62, 1 / 120): "measured max|dV| 1.3e-6 (ref 3e-8): as the 40-70 N case, dx 435-449 m",
    },
}


@functools.lru_cache(maxsize=None)
def built(name):
    return CASES[name]()


@functools.lru_cache(maxsize=None)
def computed(name, sector_value=SECTOR_CENTRE, n_sectors=DEFAULT_SECTORS):
    case = built(name)
    z, g, _ = case
    V, SVF = sky_radiance(z, g, n_sectors=n_sectors, sector_value=sector_value)
    return V, SVF


def _params(names, test):
    out = []
    known = {} if os.environ.get("SKYSHADE_MEASURE") else KNOWN_FAILURES[test]
    for n in names:
        marks = []
        if n in known:
            marks.append(pytest.mark.xfail(strict=True, reason=known[n]))
        out.append(pytest.param(n, id=n, marks=marks))
    return out


def _errors(values, expected_points):
    rows = np.array([p[0] for p in expected_points])
    cols = np.array([p[1] for p in expected_points])
    exp = np.array([p[2] for p in expected_points])
    got = values[rows, cols]
    err = got - exp
    i = int(np.argmax(np.abs(err)))
    return err, (rows[i], cols[i], got[i], exp[i])


def _report(name, what, err, worst):
    r, c, got, exp = worst
    return (f"{name}: {what} max|err| {np.abs(err).max():.3e}, mean|err| "
            f"{np.abs(err).mean():.3e} over {err.size} points; worst at ({r}, {c}): "
            f"got {got:.6f}, expected {exp:.6f}")


# ---------------------------------------------------------------------------
# planes
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("slope,aspect,dx,dy", [
    (10, 333, 1.0, 1.0), (30, 20, 1.0, 1.0), (45, 200, 1.0, 1.0), (60, 0, 1.0, 1.0),
    (35, 90, 1.0, 1.0), (35, 135, 1.0, 1.0), (40, 123, 2.0, 3.0), (25, 290, 30.0, 10.0),
])
def test_tilted_plane(slope, aspect, dx, dy):
    z, g, pts = case = S.tilted_plane(slope, aspect, dx=dx, dy=dy)
    V, SVF = sky_radiance(z, g)
    err, worst = _errors(V, pts)
    assert np.abs(err).max() <= TOL_PLANE, _report("plane", "V", err, worst)
    # SVF against the closed form sampled at the 32 sector centres (the continuous
    # 1 - delta/pi differs from any 32-point quadrature by up to 9e-4 at 60 deg)
    exp = [(r, c, S.sampled_svf(case, r, c)) for r, c, _ in pts]
    err, worst = _errors(SVF, exp)
    assert np.abs(err).max() <= TOL_PLANE, _report("plane", "SVF (sampled)", err, worst)


def _geo_params():
    known = {} if os.environ.get("SKYSHADE_MEASURE") else KNOWN_FAILURES["geographic"]
    out = []
    for key, label in (((62, 1 / 120), "61-62N-30arcsec"), ((70, 0.25), "40-70N-15arcmin")):
        marks = [pytest.mark.xfail(strict=True, reason=known[key])] if key in known else []
        for north_down in (True, False):
            out.append(pytest.param(*key, north_down, marks=marks,
                                    id=f"{label}-{'north' if north_down else 'south'}-down"))
    return out


@pytest.mark.parametrize("lat_top,cell_deg,north_down", _geo_params())
def test_tilted_plane_geographic(lat_top, cell_deg, north_down):
    """A true plane (height a function of the row only, rows dy apart) on a geographic
    grid of 121 x 61 cells: exact at every point (rows 2, middle, last - 2)."""
    z, g, pts = S.plane_geographic_ns(25, north_down=north_down, lat_top=lat_top,
                                      dlon=cell_deg, dlat=cell_deg)
    V, _ = sky_radiance(z, g)
    err, worst = _errors(V, pts)
    assert np.abs(err).max() <= TOL_PLANE, _report("geographic plane", "V", err, worst)


# ---------------------------------------------------------------------------
# closed forms at default settings
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", _params(CONTINUOUS, "V"))
def test_closed_form(name):
    case = built(name)
    V, _ = computed(name)
    err, worst = _errors(V, case.points)
    assert np.abs(err).max() <= TOL, _report(name, "V", err, worst)


@pytest.mark.parametrize("name", _params(CASES, "V-sampled"))
def test_closed_form_sampled(name):
    """V against the closed form sampled at the 32 sector centres (method.html §2 with
    the analytic horizons at the core's azimuths and Horn's normals): the error of
    the horizons alone, without the 32-point azimuth quadrature's."""
    case = built(name)
    V, _ = computed(name)
    z, g, pts = case
    p, q = ref.horn_gradient(z, g.dx_rows, g.dy)
    n = _core_rays(z, g)
    exp = [(r, c, S.sampled_v(case, r, c, p[r, c], q[r, c], n)) for r, c, _ in pts]
    err, worst = _errors(V, exp)
    assert np.abs(err).max() <= TOL, _report(name, "V (sampled)", err, worst)


def _core_rays(z, g):
    """The core's rays at the defaults: DEFAULT_SECTORS, times the rays a sector of a
    scene with walls (method.html §4.8), which are the centres of that many sectors."""
    return DEFAULT_SECTORS * sweep_needs(z, g)[1]


@pytest.mark.parametrize("name", _params(CASES, "SVF"))
def test_closed_form_svf(name):
    """SVF against the closed form sampled at the 32 sector centres: checks the
    horizons themselves (the continuous SVF differs from a 32-point quadrature
    by up to 5e-3 on a canyon, as sin(atan(k |sin psi|)) has a kink on the axis)."""
    case = built(name)
    _, SVF = computed(name)
    exp = [(r, c, S.sampled_svf(case, r, c, _core_rays(case.z, case.geometry)))
           for r, c, _ in case.points]
    err, worst = _errors(SVF, exp)
    assert np.abs(err).max() <= TOL, _report(name, "SVF (sampled)", err, worst)


def test_canyon_sector_mean_mode():
    """Mean of 4 sub-rays per sector (unbiased, method.html §2); the canyon is made long
    enough for the sub-rays nearest the axis."""
    case = S.canyon(min_ray_angle=S.SUBRAY_ANGLE)
    z, g, pts = case
    V, _ = sky_radiance(z, g, sector_value=SECTOR_MEAN)
    err, worst = _errors(V, pts)
    assert np.abs(err).max() <= TOL, _report("canyon, sector mean", "V", err, worst)


def test_canyon_sector_max_mode_is_dark():
    """The maximum of the sub-rays is biased dark (method.html §2, H/W = 1: -0.025 at the
    default 48 sectors, -0.038 at 32; the help's figures come from scripts/help_numbers.py
    and tests/test_help_numbers.py checks them)."""
    case = S.canyon(min_ray_angle=S.SUBRAY_ANGLE)
    z, g, pts = case
    V, _ = sky_radiance(z, g, sector_value=SECTOR_MAX)
    floor = [(r, c, v) for r, c, v in pts if v < 1.0]
    err, worst = _errors(V, floor)
    assert np.all(err < -0.005), _report("canyon, sector max", "V", err, worst)
    assert np.all(err > -0.06), _report("canyon, sector max", "V", err, worst)


# ---------------------------------------------------------------------------
# the test machinery itself: closed forms and the reference
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(CASES))
def test_closed_forms_match_quadrature(name):
    """Each closed form equals fine quadrature of method.html §2 over its analytic
    horizon (20000 azimuths), with the analytic normal of the facet at the point."""
    case = built(name)
    z, g, pts = case
    phi = S.fine_azimuths()
    for (r, c, v), (_, _, s) in zip(pts, case.svf):
        vq = S.v_from_horizon(case.horizon(r, c, phi), phi, *case.normal(r, c))
        assert abs(vq - v) < 1e-6, (name, r, c, vq, v)
        sq = S.svf_from_horizon(case.horizon(r, c, phi))
        assert abs(sq - s) < 1e-4, (name, r, c, sq, s)


@pytest.mark.parametrize("name", ["canyon-ns", "canyon-ns-H2W", "trench-1-cell", "ramp-ew",
                                  "profile-V", "profile-V-ridge-at-edge", "profile-random",
                                  "profile-tilted-floor", "smooth-canyon-ns"])
def test_reference_reproduces_sampled_closed_forms(name):
    """The exact bilinear reference (tests/reference.py) at 32 sector centres
    equals the closed form sampled there, on extrusions along an axis (where the
    bilinear surface is the extruded profile).  (At 48 a few rays run within a
    degree of the axis to the end of the extrusion: 8e-6.)"""
    case = built(name)
    z, g, pts = case
    rows = [p[0] for p in pts]
    cols = [p[1] for p in pts]
    V, SVF = ref.dense_radiance(z, g, rows, cols, n_az=32)
    p, q = ref.horn_gradient(z, g.dx_rows, g.dy)
    # the smooth canyon's cell-centre samples are a chord of the raised cosine: 3.6e-4
    tol = 5e-4 if name.startswith("smooth") else 1e-7
    for i, (r, c, _) in enumerate(pts):
        assert abs(V[i] - S.sampled_v(case, r, c, p[r, c], q[r, c], 32)) < tol, (name, r, c)
        assert abs(SVF[i] - S.sampled_svf(case, r, c, 32)) < tol, (name, r, c)


# ---------------------------------------------------------------------------
# symmetry
# ---------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def _fractal():
    return S.fractal_dem(72, 72, seed=11, cell=10.0)


TRANSFORMS = {
    "rot90": (lambda a: np.rot90(a, 1), lambda a: np.rot90(a, 1)),
    "rot180": (lambda a: np.rot90(a, 2), lambda a: np.rot90(a, 2)),
    "rot270": (lambda a: np.rot90(a, 3), lambda a: np.rot90(a, 3)),
    "fliplr": (np.fliplr, np.fliplr),
    "flipud": (np.flipud, np.flipud),
    "transpose": (np.transpose, np.transpose),
}


@pytest.mark.parametrize("n_sectors", [8, 32])
@pytest.mark.parametrize("transform", list(TRANSFORMS))
def test_rotation_and_mirroring(transform, n_sectors):
    """Rotating (np.rot90) or mirroring a DEM with square cells rotates/mirrors V and
    SVF, for Ns a multiple of 4 (the sector centres map onto each other)."""
    z, g = _fractal()
    fz, fv = TRANSFORMS[transform]
    V, SVF = sky_radiance(z, g, n_sectors=n_sectors)
    z2 = np.ascontiguousarray(fz(z))
    V2, SVF2 = sky_radiance(z2, GridGeometry.projected(z2.shape[0], 10.0, 10.0),
                            n_sectors=n_sectors)
    dv = np.abs(V2 - fv(V))
    ds = np.abs(SVF2 - fv(SVF))
    worst = np.unravel_index(np.argmax(dv), dv.shape)
    assert dv.max() <= 1e-5, (f"{transform}, Ns={n_sectors}: max|dV| {dv.max():.3e} "
                              f"(mean {dv.mean():.3e}) at {worst} of the transformed raster")
    assert ds.max() <= 1e-5, f"{transform}, Ns={n_sectors}: max|dSVF| {ds.max():.3e}"


# ---------------------------------------------------------------------------
# search radius
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("radius", [0.3, 1.0, 3.7, 15.0, 1e6])
@pytest.mark.parametrize("slope,aspect", [(30, 20), (50, 250)])
def test_radius_on_plane(slope, aspect, radius):
    """On a plane every radius sees the plane itself: V is the closed form, and
    equals the brute-force horizon within the radius (exact bilinear reference)."""
    z, g, pts = S.tilted_plane(slope, aspect)
    V, _ = sky_radiance(z, g, radius=radius)
    err, worst = _errors(V, pts)
    assert np.abs(err).max() <= TOL_PLANE, _report(f"plane, radius {radius}", "V", err, worst)
    rows = [p[0] for p in pts]
    cols = [p[1] for p in pts]
    Vr, _ = ref.dense_radiance(z, g, rows, cols, n_az=DEFAULT_SECTORS, radius=radius)
    d = np.abs(V[rows, cols] - Vr)
    assert d.max() <= 1e-9, f"radius {radius}: core vs brute force within radius {d.max():.3e}"


def _wall_scene(H=8.0, width=41, length=241, wall_col=30):
    """A flat plain (0) and, from column wall_col on, a plateau at H (a N-S wall,
    a one-cell ramp from wall_col - 1); cell 1 m."""
    z = np.zeros((length, width))
    z[:, wall_col:] = H
    return z, GridGeometry.projected(length, 1.0, 1.0)


@pytest.mark.parametrize("radius", [6.5, 25.5, 60.0, 150.0])
def test_radius_includes_within_and_drops_beyond(radius):
    """A wall 10 m east of the point: per sector, the wall counts exactly when it is
    within the radius along the ray.  The radii are chosen so that, for every sector,
    the one-cell ramp is wholly within or wholly beyond the radius by >= 1.5 m, also
    as seen from points up to a cell beside the ray (the sweep lines next to it)."""
    H, wall_col = 8.0, 30
    z, g = _wall_scene(H=H, wall_col=wall_col)
    r0, c0 = z.shape[0] // 2, wall_col - 10
    phis = S.sector_azimuths(32)
    east = np.sin(phis)
    with np.errstate(divide="ignore"):
        corner = np.where(east > 0, (wall_col - c0) / east, np.inf)  # wall top corner
        corner_far = np.where(east > 0, (wall_col - c0 + 1) / east, np.inf)
        foot_near = np.where(east > 0, (wall_col - 1 - c0 - 1) / east, np.inf)
    inside = corner_far <= radius - 1.5
    beyond = foot_near >= radius + 1.5
    assert np.all(inside | beyond), "radius not clear of the ramp in some sector"
    # the brute-force answer: the wall's corner inside the radius, else the flat plain (0)
    theta = np.where(inside, np.arctan(H / np.where(inside, corner, 1.0)), 0.0)
    expected = S.v_from_horizon(theta, phis, 0.0, 0.0)
    V, _ = sky_radiance(z, g, 32, radius=radius)
    assert abs(V[r0, c0] - expected) <= 2e-4, \
        f"radius {radius}: V {V[r0, c0]:.6f}, brute force within radius {expected:.6f}"
    # and exactly: the horizons within the radius (here all marched directly, method §4.9)
    # equal each cell's own exact ray where the wall is inside, and the flat plain's 0
    # where it is beyond
    win = HorizonSweep(z, g, radius=radius)
    truth = ref.dense_horizons(z, g, [r0], [c0], phis=phis, grid_lines_only=True)[0]
    for phi, ins, bey, hf in zip(phis, inside, beyond, truth):
        hw = win.horizon_tan(phi)[r0, c0]
        if ins:
            assert hw == pytest.approx(hf, rel=1e-9, abs=1e-12), (math.degrees(phi), hw, hf)
        else:
            assert abs(hw) <= 1e-12, (math.degrees(phi), hw)


def test_radius_beyond_raster_equals_unlimited():
    z, g = _fractal()
    V0, S0 = sky_radiance(z, g)
    V1, S1 = sky_radiance(z, g, radius=10.0 * 72 * 2)
    assert np.abs(V1 - V0).max() <= 1e-12
    assert np.abs(S1 - S0).max() <= 1e-12


def test_radius_monotone():
    """More terrain can only raise a horizon: tan(Theta) is non-decreasing with the
    radius, cell by cell, away from the raster edge."""
    z, g = _fractal()
    radii = [15.0, 40.0, 95.0, 230.0, 0.0]
    worst = (0.0, None)
    for phi in np.radians([7.0, 33.0, 45.0, 80.0, 101.0, 190.0, 260.0, 333.0]):
        prev = None
        for rad in radii:
            h = HorizonSweep(z, g, radius=rad).horizon_tan(phi)[3:-3, 3:-3]
            if prev is not None:
                drop = np.max(np.where(np.isfinite(prev), prev - h, 0.0))
                if drop > worst[0]:
                    worst = (drop, (math.degrees(phi), rad))
            prev = h
    assert worst[0] <= 1e-12, f"horizon tangent fell by {worst[0]:.3e} when the radius grew " \
                              f"(azimuth, radius) = {worst[1]}"
