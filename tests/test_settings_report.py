"""skyshade:settingsreport from qgis_process, and its recommendation checked against the dense reference.

The report scores its candidates against the core's own exact ray march
(core/exact_horizons.py); the checks here use tests/reference.py instead,
written separately, on cells the report did not score.
"""
import json

import numpy as np
import pytest
from osgeo import gdal

from conftest import BIG_TUJUNGA, DATA, run_qgis_process
from reference import dense_radiance
from test_reference_accuracy import load_dem
from skyshade.core.settings_eval import (
    P99_FACTOR, Trial, evaluate, pareto, recommend, representative_window,
)
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizons import sky_radiance
from skyshade.core.multihillshade import multihillshade_tile
from skyshade.core.sky_weights import sky_samples_for_count

gdal.UseExceptions()


def test_recommend_picks_the_fastest_that_meets_the_target():
    trials = [Trial("horizon", 8, 0.1, 0.01, 0.03), Trial("horizon", 16, 0.2, 0.003, 0.01),
              Trial("horizon", 32, 0.4, 0.0015, 0.006), Trial("multihillshade", 121, 0.3, 0.004, 0.02)]
    assert recommend(trials, 0.004).setting == 16  # 121 sources: p99 0.02 > 5 x 0.004
    assert recommend(trials, 0.002).setting == 32
    assert recommend(trials, 0.001) is None
    assert [t.setting for t in pareto(trials)] == [8, 16, 32]


def test_representative_window_is_upper_quartile_of_relief():
    z = np.zeros((100, 100))
    z[:50, :50] = np.linspace(0, 100, 50)[None, :]  # rugged corner
    r0, c0, h, w = representative_window(z, 40)
    assert (h, w) == (40, 40)
    assert 0 <= r0 <= 60 and 0 <= c0 <= 60


@pytest.mark.slow
def test_report_from_qgis_process_meets_its_target(plugin_dir_env, tmp_path):
    crop = str(tmp_path / "bt.tif")
    gdal.Translate(crop, str(BIG_TUJUNGA), srcWin=[500, 200, 120, 120])
    html = tmp_path / "report.html"
    target = 0.003
    proc = run_qgis_process(["--json", "run", "skyshade:settingsreport", f"--INPUT={crop}",
                             "--BAND=1", f"--ERROR_TARGET={target}", "--SAMPLE_SIZE=80",
                             f"--OUTPUT_HTML={html}"], plugin_dir_env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    results = json.loads(proc.stdout[proc.stdout.index("{"):])["results"]
    text = html.read_text()
    assert "Recommendation" in text and "data:image/png;base64," in text
    assert "marched exactly over the grid-line surface" in text and "720 azimuths" in text
    assert results["RECOMMENDED_METHOD"] in ("horizon", "multihillshade")
    assert results["AUTO_RADIUS"] > 0
    setting = int(results["RECOMMENDED"])
    # check the recommendation on the crop against the exact march over the grid-line surface
    ds = gdal.Open(crop)
    z = ds.ReadAsArray().astype(np.float64)
    g = GridGeometry.projected(z.shape[0], 30.0, 30.0)
    if results["RECOMMENDED_METHOD"] == "horizon":
        V, _ = sky_radiance(z, g, setting)
    else:
        V = multihillshade_tile(z, g, sky_samples_for_count(setting), True)
    rng = np.random.default_rng(2)
    rows = rng.integers(3, 117, 150)
    cols = rng.integers(3, 117, 150)
    ref, _ = dense_radiance(z, g, rows, cols, n_az=720, grid_lines_only=True)
    err = np.abs(V[rows, cols] - ref)
    print(f"recommended {results['RECOMMENDED_METHOD']} {setting}: mean {err.mean():.4f}, "
          f"p99 {np.percentile(err, 99):.4f} against the dense reference")
    assert err.mean() <= target and np.percentile(err, 99) <= P99_FACTOR * target, err.mean()


SHIPPED_DEMS = sorted(p.name for p in DATA.glob("*.tif"))
CROP = 200  # cells a side: the report's default SAMPLE_SIZE, so its sample is the whole crop
TARGET = 0.002


def checked_cells(z, n=500, seed=7):
    """Up to n valid cells whose 3 x 3 neighbourhood is valid and inside the raster,
    where the reference's Horn normals and the core's agree (method.html section 6)."""
    ok = np.isfinite(z)
    inner = np.zeros_like(ok)
    inner[1:-1, 1:-1] = True
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            inner[1:-1, 1:-1] &= ok[1 + dr:z.shape[0] - 1 + dr, 1 + dc:z.shape[1] - 1 + dc]
    idx = np.flatnonzero(inner)
    idx = np.sort(np.random.default_rng(seed).choice(idx, min(n, idx.size), replace=False))
    return np.unravel_index(idx, z.shape)


def run_setting(trial, z, g):
    if trial.method == "horizon":
        return sky_radiance(z, g, trial.setting)[0]
    return multihillshade_tile(z, g, sky_samples_for_count(trial.setting), True)


@pytest.mark.slow
@pytest.mark.parametrize("dem", SHIPPED_DEMS)
def test_recommendation_meets_its_target_against_the_exact_march(dem):
    """On a rugged crop of every shipped DEM, the setting the report recommends for a
    mean error of 0.002 meets it (mean and p99) against tests/reference.py's exact
    march over the grid-line surface at 720 azimuths, on cells it did not score."""
    z, g = load_dem(DATA / dem)
    r0, c0, h, w = representative_window(z, CROP)
    z = np.ascontiguousarray(z[r0:r0 + h, c0:c0 + w])
    g = g.rows(r0, r0 + h)
    trials, info = evaluate(z, g, TARGET, sample_size=CROP)
    assert info["window"] == (0, 0, h, w) and info["context"] == (0, h, 0, w)
    best = recommend(trials, TARGET)
    assert best is not None, [(t.label, t.mean_error, t.p99_error) for t in trials]
    scored = set(zip(*info["scored"]))
    rows, cols = checked_cells(z)
    fresh = np.array([(r, c) not in scored for r, c in zip(rows, cols)])
    rows, cols = rows[fresh], cols[fresh]
    ref, _ = dense_radiance(z, g, rows, cols, n_az=720, grid_lines_only=True)
    err = np.abs(run_setting(best, z, g)[rows, cols] - ref)
    mean, p99 = err.mean(), np.percentile(err, 99)
    print(f"{dem}: recommended {best.label} (report: {best.mean_error:.4f} / {best.p99_error:.4f}); "
          f"on {rows.size} other cells against tests/reference.py: {mean:.4f} / {p99:.4f}")
    assert rows.size >= 100
    assert mean <= TARGET and p99 <= P99_FACTOR * TARGET, (best.label, mean, p99)


def test_report_radius_never_exceeds_the_diagonal_and_time_scales_by_the_cells_timed():
    """A steep, high relief on a small raster: the automatic radius (relief over the tolerance
    angle) is far beyond the raster, so the report says 'the whole raster' and returns the
    diagonal; the whole-raster estimate scales the trials by the cells they ran on (the sample
    with its context), not by the sample alone (4x too much on Big Tujunga)."""
    from skyshade.algorithms.settingsreport import report_html
    from skyshade.core.settings_eval import whole_raster_seconds
    n = 48
    y, x = np.mgrid[0:n, 0:n]
    z = 400.0 * np.exp(-((x - 20.0) ** 2 + (y - 24.0) ** 2) / 40.0)
    g = GridGeometry.projected(n, 30.0, 30.0)
    trials, info = evaluate(z, g, 0.002, sample_size=24, sectors=(8,), sources=(25,),
                            cells=50, azimuths=32)
    diagonal = np.hypot(n * 30.0, n * 30.0)
    assert info["radius"] > diagonal and info["whole_raster"]
    assert info["radius_used"] == pytest.approx(diagonal)
    assert info["context_cells"] > info["cells"]
    t = trials[0]
    assert whole_raster_seconds(t, info, 4 * info["context_cells"]) == pytest.approx(
        4 * t.seconds)
    text = report_html("x", trials, info, None, 0.002, n * n, None)
    assert "the whole raster" in text and f"{info['radius']:,.0f} m" in text
    assert f"{whole_raster_seconds(t, info, n * n):.1f}</td>" in text
