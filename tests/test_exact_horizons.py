"""core/horizon/exact_horizons.py, the settings report's truth, against the tests' own ray march
(tests/reference.py, written separately) and a closed form (method.html section 9)."""
import numpy as np
import pytest

import synthetic as S
from reference import dense_horizons, dense_radiance
from test_reference_accuracy import load_dem
from conftest import DELFT
from skyshade.core.horizon.exact_horizons import azimuths, exact_horizons, exact_radiance


def _interior_cells(z, n, seed):
    ok = np.isfinite(z)
    inner = np.zeros_like(ok)
    inner[2:-2, 2:-2] = True
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            inner &= np.roll(np.roll(ok, dr, 0), dc, 1)
    idx = np.random.default_rng(seed).choice(np.flatnonzero(inner), n, replace=False)
    return np.unravel_index(np.sort(idx), z.shape)


@pytest.mark.parametrize("grid_lines_only", [True, False])
def test_horizons_equal_the_tests_own_march_on_lidar(grid_lines_only):
    """Delft lidar (walls, nodata): the same horizons as tests/reference.py, ray by ray,
    with a radius and earth curvature too."""
    z, g = load_dem(DELFT)
    rows, cols = _interior_cells(z, 40, 1)
    phis = azimuths(90)
    for radius, curvature in ((0.0, False), (37.5, True)):
        H = exact_horizons(z, g, rows, cols, phis, radius, curvature, grid_lines_only)
        R = dense_horizons(z, g, rows, cols, phis=phis, radius=radius, curvature=curvature,
                           grid_lines_only=grid_lines_only)
        assert np.isfinite(H).mean() > 0.5
        np.testing.assert_allclose(H, R, rtol=0, atol=1e-12)


def test_radiance_equals_the_tests_own_on_a_geographic_fractal():
    """V and SVF from the core's normals and sector term equal the reference's, away
    from edges (where the two Horn conventions differ), on a geographic grid."""
    z, _ = S.fractal_dem(64, 72, cell=30.0, seed=3)
    from skyshade.core.geometry import GridGeometry
    g = GridGeometry.geographic(z.shape[0], 61.0, 1 / 1200, 1 / 1200)
    rows, cols = _interior_cells(z, 30, 2)
    V, SVF = exact_radiance(z, g, rows, cols, 360)
    Vr, Sr = dense_radiance(z, g, rows, cols, n_az=360, grid_lines_only=True)
    np.testing.assert_allclose(V, Vr, rtol=0, atol=1e-12)
    np.testing.assert_allclose(SVF, Sr, rtol=0, atol=1e-12)
    assert V.std() > 0.02  # a scene with shading to get wrong


def test_canyon_closed_form():
    """Oke's canyon (method.html section 9.2) at 720 azimuths, floor and wall tops."""
    z, g, points = S.canyon(H=10.0)
    rows = np.array([p[0] for p in points])
    cols = np.array([p[1] for p in points])
    want = np.array([p[2] for p in points])
    V, _ = exact_radiance(z, g, rows, cols)
    assert want.min() < 0.5
    np.testing.assert_allclose(V, want, rtol=0, atol=3e-4)


def test_nodata_cell_and_empty_input():
    z = np.full((5, 5), 3.0)
    z[2, 2] = np.nan
    from skyshade.core.geometry import GridGeometry
    g = GridGeometry.projected(5, 1.0, 1.0)
    V, SVF = exact_radiance(z, g, [2, 0], [2, 0], 8)
    assert np.isnan(V[0]) and np.isnan(SVF[0])
    assert V[1] == pytest.approx(1.0, abs=1e-12) and SVF[1] == pytest.approx(1.0, abs=1e-12)
    assert exact_horizons(z, g, [], [], azimuths(8)).shape == (0, 8)
