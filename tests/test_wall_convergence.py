"""More sectors, less error beside walls (issue 27; method.html §4.8).

On the Delft lidar DSM the sweep's error used to level off near 0.0008 mean and 0.007
p99 whatever the sectors (the blend between lines a cell apart beyond an 8-column near
field, method §4.4-4.5, and one ray a sector).  A tile with walls is now swept with a
64-column near field and 3 rays a sector (core/horizon/refine.py).  Targets against the tests'
independent reference (tests/reference.py, grid-line surface, 1,440 azimuths): at 48
sectors mean |dV| <= 0.001 and p99 <= 0.005; at 192 mean <= 0.0005 and p99 <= 0.002.
The fast test takes a crop of Delft and fewer cells; the slow one the 300 cells of
tests/test_reference_accuracy.py.
"""
import pathlib

import numpy as np
import pytest

import reference as ref
import synthetic as S
from test_reference_accuracy import load_dem, sample_cells, stats

from skyshade.core.horizon import horizons as HZ
from skyshade.core.horizon.direction import NEAR_COLUMNS
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import sky_radiance
from skyshade.core.horizon.refine import SUB_RAYS, WALL_NEAR_COLUMNS, sweep_needs, wall_cells

DELFT = pathlib.Path(__file__).resolve().parents[1] / "data" / "delft_ahn3_dsm_1m.tif"
TARGETS = {48: (0.001, 0.005), 192: (0.0005, 0.002)}


def _delft(crop=None):
    if not DELFT.exists():
        pytest.skip(f"{DELFT} missing")
    z, g = load_dem(DELFT)
    if crop is not None:
        r0, r1, c0, c1 = crop
        z, g = np.ascontiguousarray(z[r0:r1, c0:c1]), g.rows(r0, r1)
    return z, g


def _errors(z, g, n_cells, sectors):
    rows, cols = sample_cells(z, n=n_cells)
    truth, _ = ref.dense_radiance(z, g, rows, cols, n_az=1440, grid_lines_only=True)
    out = {}
    for ns in sectors:
        V, _ = sky_radiance(z, g, ns)
        out[ns] = stats(V[rows, cols], truth)
    print("\n" + "  ".join(f"{ns}: mean {s['mean']:.5f} p99 {s['p99']:.5f} max {s['max']:.4f}"
                           for ns, s in out.items()))
    return out


def _assert_targets(errors):
    for ns, (mean, p99) in TARGETS.items():
        s = errors[ns]
        assert s["mean"] <= mean and s["p99"] <= p99, (ns, s)
    assert errors[192]["mean"] < errors[48]["mean"]
    assert errors[192]["p99"] < errors[48]["p99"]


def test_delft_crop_converges_with_sectors():
    z, g = _delft((60, 160, 80, 180))
    assert sweep_needs(z, g) == (WALL_NEAR_COLUMNS, SUB_RAYS)
    _assert_targets(_errors(z, g, 100, (48, 192)))


@pytest.mark.slow
def test_delft_converges_with_sectors():
    z, g = _delft()
    _assert_targets(_errors(z, g, 300, (48, 96, 192)))


def test_walls_found_only_where_they_stand():
    """A box building on a plain is a wall (its cells and those within reach);
    a fractal DEM of natural slopes has none and keeps the plain sweep."""
    z = np.zeros((60, 60))
    z[20:30, 25:35] = 12.0
    g = GridGeometry.projected(60, 1.0, -1.0)
    mask = wall_cells(z, g, reach=4)
    # the step's both sides are walls (rows 19 and 20), and the cells within 4 of them
    assert mask[20, 25] and mask[19, 30] and mask[15, 30] and not mask[14, 30]
    assert not mask[50, 50]
    assert sweep_needs(z, g) == (WALL_NEAR_COLUMNS, SUB_RAYS)
    assert sweep_needs(z, g, core=(50, 60, 50, 60)) == (NEAR_COLUMNS, 1)
    zf, gf = S.fractal_dem(128, 128, cell=30.0, seed=5, beta=3.6, relief=600.0)
    assert not wall_cells(zf, gf).any()
    assert sweep_needs(zf, gf) == (NEAR_COLUMNS, 1)


def _walls_by_definition(z, g, reach):
    """WALL_SLOPE's walls and the cells within ``reach`` of one, cell by cell."""
    from skyshade.core.horizon.refine import WALL_SLOPE
    n, m = z.shape
    wall = np.zeros((n, m), dtype=bool)
    for r in range(n):
        for c in range(m):
            for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
                if 0 <= r + dr < n and 0 <= c + dc < m:
                    d = np.hypot(dc * g.dx_rows[r], dr * g.dy)
                    if abs(z[r + dr, c + dc] - z[r, c]) > WALL_SLOPE * d:  # NaN: False
                        wall[r, c] = wall[r + dr, c + dc] = True
    near = np.zeros_like(wall)
    for r in range(n):
        for c in range(m):
            near[r, c] = (not np.isnan(z[r, c])) and wall[max(0, r - reach):r + reach + 1,
                                                          max(0, c - reach):c + reach + 1].any()
    return near


@pytest.mark.parametrize("seed", range(4))
def test_walls_and_their_reach_match_the_definition(seed, monkeypatch):
    """wall_cells' blocks of rows (of 8 here, so that steps cross them) and its dilations
    (a byte a cell) find the cells of the definition: steps to the 8 neighbours, NaN
    never a wall, the square of the reach clipped at the edges; on geographic rows too."""
    from skyshade.core.horizon import refine
    monkeypatch.setattr(refine, "WALL_BLOCK_ROWS", 8)
    rng = np.random.default_rng(seed)
    n, m = 30 + 7 * seed, 41 - 5 * seed
    z = rng.normal(0.0, 1.0, (n, m)).cumsum(axis=0) * 3.0
    z[rng.random((n, m)) < 0.05] = np.nan
    z[n // 2:, m // 3:] += 40.0
    g = (GridGeometry.geographic(n, 52.0, 0.0001, -0.0001) if seed % 2 else
         GridGeometry.projected(n, 2.0, -3.0))
    for reach in (0, 1, 3, 7, 16):
        got = wall_cells(z, g, reach=reach)
        assert np.array_equal(got, _walls_by_definition(z, g, reach)), reach
    assert got.any() and not got.all()


def test_a_tile_without_walls_is_swept_as_before(monkeypatch):
    """No wall: bit for bit the sweep of 8 columns and one ray a sector."""
    z, g = S.fractal_dem(64, 64, cell=30.0, seed=3, beta=3.6, relief=600.0)
    V0, S0 = sky_radiance(z, g, 16)
    monkeypatch.setattr(HZ, "sweep_needs", lambda z, g, core=None: (NEAR_COLUMNS, 1))
    V1, S1 = sky_radiance(z, g, 16)
    assert np.array_equal(V0, V1) and np.array_equal(S0, S1)
