"""The far field through processing.run (issue 13): tiles of TILE_SIZE with a halo of the
plan's near radius, every tile's sweep given the raster's pyramid.

A 600 x 600 DEM of 10 m cells is far below the size at which a run takes the far field, so
the tests lower ``core.horizon.far_field.MIN_CELLS``; TOLERANCE 0.01 gives a near radius
of 720 m (a halo of 74 cells) and two coarse levels.  Results must not depend on TILE_SIZE
(1e-6; one tile, 3 x 3 and 2 x 2 tiles), the log must say which levels were used, and the
far field must stay within its error bound of the exact sweep.
"""
import numpy as np
import pytest

from mh_helpers import read, write_tif
from synthetic import fractal_dem
from feedbacks import LogFeedback

pytestmark = [pytest.mark.usefixtures("skyshade_provider"), pytest.mark.slow]


@pytest.fixture(scope="module")
def dem(tmp_path_factory):
    z = fractal_dem(600, 600, relief=150.0, cell=10.0, seed=4)[0]
    return write_tif(tmp_path_factory.mktemp("far") / "dem.tif", z, dx=10.0)


@pytest.fixture
def far_on(monkeypatch):
    from skyshade.core.horizon import far_field
    monkeypatch.setattr(far_field, "MIN_CELLS", 0)


def _run(alg, dem, tmp_path, name, **params):
    import processing
    fb = LogFeedback()
    out = {"OUTPUT": str(tmp_path / f"{name}.tif")}
    if alg == "horizon":
        out["SKY_VIEW"] = str(tmp_path / f"{name}_svf.tif")
        out["HORIZONS"] = str(tmp_path / f"{name}_h.tif")
    processing.run(f"skyshade:{alg}", {"INPUT": dem, "BAND": 1, **out, **params}, feedback=fb)
    return {k: read(v) for k, v in out.items()}, fb.text


def _close(a, b, tol):
    assert np.array_equal(np.isnan(a), np.isnan(b))
    fin = np.isfinite(a)
    return float(np.abs(a[fin] - b[fin]).max())


def test_horizon_far_field_independent_of_tile_size(dem, tmp_path, far_on):
    common = {"SECTORS": 16, "TOLERANCE": 0.01}
    runs = {t: _run("horizon", dem, tmp_path, f"t{t}", TILE_SIZE=t, **common) for t in (0, 128, 400)}
    log = runs[128][1]
    assert "Far field: full resolution to 480 m" in log and "8x8 cells" in log, log
    assert "Far-field pyramid: 2 level(s)" in log
    assert "9 tile(s)" in log and "4 tile(s)" in runs[400][1], log
    for t in (128, 400):
        for k in ("OUTPUT", "SKY_VIEW", "HORIZONS"):
            assert _close(runs[t][0][k], runs[0][0][k], 1e-6) <= (1e-6 if k != "HORIZONS" else 1e-4), (t, k)


def test_horizon_far_field_within_its_bound_of_exact(dem, tmp_path, monkeypatch):
    exact, log = _run("horizon", dem, tmp_path, "exact", SECTORS=16, TOLERANCE=0.01, TILE_SIZE=0)
    assert "Far field" not in log
    from skyshade.core.horizon import far_field
    monkeypatch.setattr(far_field, "MIN_CELLS", 0)
    far, log = _run("horizon", dem, tmp_path, "far", SECTORS=16, TOLERANCE=0.01, TILE_SIZE=200)
    v0, v1 = exact["OUTPUT"], far["OUTPUT"]
    fin = np.isfinite(v0)
    d = np.abs(v0[fin] - v1[fin])
    assert 0 < d.max() <= 0.008, d.max()  # the far field is used, within its bound
    assert d.mean() < 1e-3


@pytest.mark.parametrize("alg, params", [("pointshade", {"ALTITUDE": 3.0}),
                                         ("multihillshade", {"SAMPLES": 25, "SHADOW_WEIGHT": 0.2, "SHADOW_ALTITUDE": 3.0})])
def test_shadows_far_field_independent_of_tile_size(dem, tmp_path, far_on, alg, params):
    a, log = _run(alg, dem, tmp_path, "one", TILE_SIZE=0, **params)
    b, log_b = _run(alg, dem, tmp_path, "tiled", TILE_SIZE=128, **params)
    assert "Far field" in log and "tile(s)" in log_b, log
    assert _close(a["OUTPUT"], b["OUTPUT"], 1e-6) <= 1e-6
