"""Convergence: where each method's error comes from, measured on the closed forms.

Figures measured when written (QGIS 3.22, GDAL 3.6.2; max |V - closed form| over each
case's test points, tests/synthetic.py), asserted with margin below and tabulated in
help/failure-regimes.html:

horizon technique, error against SECTORS (centre rays; 3 rays a sector and a 64-column near
field on a scene with walls, method.html §4.8: the canyon, pit and wall here)
    Ns            4        8        16       32       64       128
    plane 30 deg  2.7e-4   3.1e-6   3e-11    5e-15    1e-14    8e-15
    canyon H/W=1  8.3e-3   2.4e-4   1.1e-5   8.6e-6   5.7e-6   8.7e-6
    pit D/R=1/4   9.7e-4   6.3e-4   1.0e-3   7.4e-4   7.5e-4   7.2e-4
    wall 100 m    0.023    0.012    5.7e-3   1.7e-3   3.6e-4   2.2e-4
  The quadrature error falls fast where the horizon is smooth in azimuth (planes: exact
  from 16); near a wall the horizon rises to 89 deg over a few degrees of azimuth, so it
  falls only as ~1/Ns until Ns resolves it.  The pit levels off at 7e-4 (raster geometry:
  its staircase rim) and the canyon at 1e-5; before method §4.8 (8 columns, one ray) the
  canyon levelled off at 1e-3 (0.11, 0.030, 3.8e-3, 1.2e-3, 1.0e-3, 9.9e-4), the blend
  between sweep lines.

multi-hillshade, error against SAMPLES (shadows on)
    N             25       49       121      529
    plane 30 deg  0.010    6.7e-3   2.5e-3   8.6e-4    (~0.3 / N^0.8 ... 0.45 / N)
    canyon H/W=1  0.066    0.067    8.8e-3   5.3e-3    (not monotone: shadow edges)
    pit D/R=1/4   0.058    0.090    0.029    0.010
  Not monotone in N near shadow edges (method.html §7): a ring's shadow edge crossing a test
  point moves the sum by a whole source weight.

the edge band
    Terrain beyond the raster edge is unknown and taken as open sky.  With a search radius
    r, a cell farther than r from every edge is exactly what it would be in a larger raster
    (same r); within r it may be too bright.  With the automatic radius R (tolerance 0.002,
    method.html §5) the band where a crop differs from the whole raster by more than 0.002 is
    measured narrower than R: see test_edge_band_*.
"""

import numpy as np
import pytest

import synthetic as S
from skyshade.core.hillshade.multihillshade import multihillshade_tile
from skyshade.core.geometry import automatic_radius
from skyshade.core.horizon import horizons
from skyshade.core.horizon.horizons import scene_statistics, sky_radiance
from skyshade.core.horizon.refine import sweep_needs
from skyshade.core.sky.sky_weights import sky_samples_for_count

SECTORS = (4, 8, 16, 32, 64, 128)


def _wall():
    return S.extruded_profile(np.r_[np.zeros(30), np.full(12, 100.0)], cell=1.0)


CASES = {
    "plane": lambda: S.tilted_plane(30, 20, n=41, dx=10.0),
    "canyon": lambda: S.canyon(H=10.0, n_floor=9),
    "pit": lambda: S.cylindrical_pit(),
    "wall": _wall,
}

# measured max error per Ns; asserted: 1.5 x measured or measured + 1e-3 (the core's line
# interpolation is being refined: the canyon's 32-sector figure moved 3.4e-4 -> 1.2e-3)
SECTOR_ERRORS = {
    "plane": {4: 2.7e-4, 8: 3.1e-6, 16: 3.2e-11, 32: 5.1e-15, 64: 1.2e-14, 128: 8.3e-15},
    "canyon": {4: 8.3e-3, 8: 2.4e-4, 16: 1.1e-5, 32: 8.6e-6, 64: 5.7e-6, 128: 8.7e-6},
    "pit": {4: 9.7e-4, 8: 6.3e-4, 16: 1.0e-3, 32: 7.4e-4, 64: 7.5e-4, 128: 7.2e-4},
    "wall": {4: 0.023, 8: 0.012, 16: 5.7e-3, 32: 1.7e-3, 64: 3.6e-4, 128: 2.2e-4},
}


def _max_error(V, case):
    rows, cols, exp = (np.array(v) for v in zip(*case.points))
    return float(np.abs(V[rows, cols] - exp).max())


# the convergence study over every sector count: the plane in make test, the steeper scenes
# (3-6 s of CPU each) in make test-slow
@pytest.mark.parametrize("name", [n if n == "plane" else pytest.param(n, marks=pytest.mark.slow)
                                  for n in CASES])
def test_error_against_sectors(name):
    case = CASES[name]()
    errors = {}
    for ns in SECTORS:
        V, svf = sky_radiance(case.z, case.geometry, ns)
        assert np.nanmin(V) >= 0 and np.nanmax(V) <= 1 + 1e-12
        errors[ns] = _max_error(V, case)
    print(f"\n{name}: " + "  ".join(f"{ns}: {e:.1e}" for ns, e in errors.items()))
    for ns, e in errors.items():
        table = SECTOR_ERRORS[name][ns]
        assert e <= max(1.5 * table, table + 1e-3 if table > 1e-6 else 1e-9), (ns, e)
    # where the sectors are the error, more sectors help
    if name == "wall":
        assert errors[128] < errors[32] < errors[8] < errors[4]
    if name == "canyon":  # then level at 1e-5, the raster's geometry (was 1e-3, method §4.8)
        assert errors[16] < errors[8] < errors[4] and max(errors[n] for n in (32, 64, 128)) < 1e-4
    if name == "plane":
        assert errors[16] < 1e-9  # exact once Ns resolves the plane's azimuth dependence


# measured max error per N; bound asserted 1.5 x
SAMPLE_ERRORS = {
    "plane": {25: 1.0e-2, 121: 2.5e-3, 529: 8.6e-4},
    # canyon at 25: the source at azimuth 30 deg, 45 deg up lies exactly on the wall top
    # seen from the floor's centre line (10 m wall, 10 m away along the ray), so lit or
    # not is decided by +-0.5 deg of horizon error there (0.066 before the near field)
    "canyon": {25: 9.9e-2, 121: 8.8e-3, 529: 5.3e-3},
}


@pytest.mark.parametrize("name", SAMPLE_ERRORS)
def test_error_against_samples(name):
    case = CASES[name]()
    errors = {}
    for n in SAMPLE_ERRORS[name]:
        V = multihillshade_tile(case.z, case.geometry, sky_samples_for_count(n))
        assert np.nanmin(V) >= 0 and np.nanmax(V) <= 1
        errors[n] = _max_error(V, case)
    print(f"\n{name}: " + "  ".join(f"N={n}: {e:.1e}" for n, e in errors.items()))
    for n, e in errors.items():
        assert e <= 1.5 * SAMPLE_ERRORS[name][n], (n, e)
    assert errors[529] < errors[121] < errors[25]


@pytest.mark.slow
def test_error_against_samples_is_not_monotone_in_a_pit():
    """Shadow edges: at 49 sources the pit's floor is worse than at 25 (0.090 vs 0.058)."""
    case = CASES["pit"]()
    errors = {n: _max_error(multihillshade_tile(case.z, case.geometry, sky_samples_for_count(n)),
                            case) for n in (25, 49, 121, 529)}
    print("\npit: " + "  ".join(f"N={n}: {e:.1e}" for n, e in errors.items()))
    assert errors[49] > errors[25]
    assert errors[529] < 0.015 and errors[121] < 0.045


def _edge_profile(full, crop, off):
    """|crop - full| against the distance (cells) from the crop's nearest edge."""
    d = crop - full[off:off + crop.shape[0], off:off + crop.shape[1]]
    n, m = crop.shape
    r, c = np.mgrid[0:n, 0:m]
    edge = np.minimum(np.minimum(r, n - 1 - r), np.minimum(c, m - 1 - c))
    return d, edge


@pytest.mark.parametrize("relief", [100.0, 400.0])
def test_edge_band_with_an_explicit_radius_is_exactly_the_radius(relief, monkeypatch):
    """With RADIUS r a crop of a raster equals the whole raster (same r, same sweep lines)
    exactly beyond r + 1 cell of the crop's edges; inside that band it is only ever too
    bright (terrain beyond the edge is taken as open sky).  Measured on a fractal DEM
    (10 m cells, r = 200 m = 20 cells): up to 0.12 (relief 100 m) / 0.46 (400 m) too
    bright on the edge cells, falling to 0 at 20 cells."""
    z, g = S.fractal_dem(160, 160, relief=relief, cell=10.0, seed=11)
    r = 200.0
    # the same sampling for crop and whole (at relief 400 m the fractal has facets steeper
    # than core.horizon.refine's walls outside the crop: a tile's choice, method §4.8, is its own)
    need = sweep_needs(z, g)
    monkeypatch.setattr(horizons, "sweep_needs", lambda *a, **k: need)
    full, _ = sky_radiance(z, g, 16, radius=r)
    off = 40
    crop, _ = sky_radiance(z[off:-off, off:-off], g.rows(off, 160 - off), 16, radius=r,
                           origin=(off, off), shape=z.shape)
    d, edge = _edge_profile(full, crop, off)
    prof = {k: float(d[edge == k].max()) for k in (0, 5, 10, 15, 19, 20, 21, 25)}
    print(f"\nrelief {relief} m, radius {r:.0f} m = 20 cells, max (crop - whole) by cells "
          "from the edge: " + "  ".join(f"{k}: {v:.4f}" for k, v in prof.items()))
    # darker only on the edge ring itself (Horn's extrapolated normals, measured -0.22 at
    # relief 400 m).  Before the core's monotone line interpolation (commit 5906187) cells
    # inside were darker too, by up to 1.5e-3: a line that leaves the raster ("nothing
    # ahead") deferred wholly to its neighbour line
    print(f"darkest: on the edge ring {d[edge == 0].min():+.4f}, inside {d[edge >= 1].min():+.1e}")
    assert d[edge >= 1].min() >= -1e-12
    assert np.abs(d[edge >= r / 10 + 1]).max() < 1e-12  # rounding only
    assert prof[0] > (0.05 if relief == 100 else 0.3)


@pytest.mark.parametrize("relief, seed", [(100.0, 11), (400.0, 12)])
def test_edge_band_with_the_automatic_radius(relief, seed):
    """The automatic radius follows the steepest facet (method.html §5: a slope facing a raised
    horizon is the sensitive case), so on steep terrain it exceeds a small raster: here
    25 km / 124 km on a 2 km fractal, and a crop differs from the whole raster by more
    than 0.002 as far as 50 cells (its centre) from its edge.  The band is the radius or
    the raster, whichever is smaller: give a DEM a margin of that width."""
    z, g = S.fractal_dem(200, 200, relief=relief, cell=10.0, seed=seed)
    lo, hi, steep = scene_statistics(z, g)
    R = automatic_radius(hi - lo, steep, 0.002)
    full, _ = sky_radiance(z, g, 16)
    off = 50
    crop, _ = sky_radiance(z[off:-off, off:-off], g.rows(off, 200 - off), 16,
                           origin=(off, off), shape=z.shape)
    d, edge = _edge_profile(full, crop, off)
    band = int(edge[d > 0.002].max()) + 1
    print(f"\nrelief {relief} m: automatic radius {R:.0f} m = {R / 10:.0f} cells; a crop "
          f"differs by > 0.002 within {band} cells of its edge, by up to {d.max():.3f}")
    assert d[edge >= 1].min() >= -1e-12  # as above
    assert R > 20 * 200 * 10 / 2  # far beyond this raster
    assert band >= 40 and d.max() < 0.5
