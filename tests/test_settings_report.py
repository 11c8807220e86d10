"""skyshade:settingsreport from qgis_process, and its recommendation checked against the dense reference.

The report scores its candidates against the core's own exact ray march
(core/horizon/exact_horizons.py); the checks here use tests/reference.py instead,
written separately, on cells the report did not score.
"""
import json

import numpy as np
import pytest
from osgeo import gdal

from conftest import BIG_TUJUNGA, DATA, run_qgis_process
from reference import dense_radiance
from test_reference_accuracy import load_dem
from skyshade.core.run.settings_eval import (P99_FACTOR, Trial, evaluate, pareto, recommend,
                                             representative_window)
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import sky_radiance
from skyshade.core.hillshade.multihillshade import multihillshade_tile
from skyshade.core.sky.sky_weights import sky_samples_for_count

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
    # the prediction the report stands by, in its outputs and its advice
    assert results["RECOMMENDED_SECONDS"] > 0
    assert f"predicted time for the whole raster on this machine " \
           f"{results['RECOMMENDED_SECONDS']:.2f} s" in text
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


def test_report_radius_never_exceeds_the_diagonal_and_states_its_prediction():
    """A steep, high relief on a small raster: the automatic radius (relief over the tolerance
    angle) is far beyond the raster, so the report says 'the whole raster' and returns the
    diagonal; every trial is timed at the sample's two sizes, and the report states each
    setting's predicted whole-raster time (the recommendation's in its advice)."""
    from skyshade.algorithms.settingsreport import estimates, report_html
    from skyshade.core.run.planning import Scene
    from skyshade.core.run.settings_eval import whole_raster_seconds
    n = 48
    y, x = np.mgrid[0:n, 0:n]
    z = 400.0 * np.exp(-((x - 20.0) ** 2 + (y - 24.0) ** 2) / 40.0)
    g = GridGeometry.projected(n, 30.0, 30.0)
    trials, info = evaluate(z, g, 0.2, sample_size=24, sectors=(8,), sources=(25,),
                            cells=50, azimuths=32)
    diagonal = np.hypot(n * 30.0, n * 30.0)
    assert info["radius"] > diagonal and info["whole_raster"]
    assert info["radius_used"] == pytest.approx(diagonal)
    assert info["context_cells"] > info["cells"]
    assert 0 < info["small_cells"] < info["context_cells"]
    assert all(t.small_seconds is not None and t.small_seconds > 0 for t in trials)
    best = recommend(trials, 0.2)
    assert best is not None
    scene = Scene(float(z.min()), float(z.max()), 1.0, False)
    predicted = estimates(trials, info, z.shape, g, scene)
    assert predicted == [whole_raster_seconds(t, info, n * n, [n * n]) for t in trials]
    text = report_html("x", trials, info, best, 0.2, predicted, None)
    assert "the whole raster" in text and f"{info['radius']:,.0f} m" in text
    for t, p in zip(trials, predicted):
        assert f"<td>{p:.2f}</td>" in text
    assert f"predicted time for the whole raster on this machine {predicted[trials.index(best)]:.2f} s" in text


def test_recommend_takes_the_smallest_setting_of_each_method_that_meets_the_target():
    """A noisy timing (64 sectors timed faster than 32) cannot recommend the dearer setting
    of the same method; between the methods the faster one wins."""
    trials = [Trial("horizon", 32, 0.5, 0.001, 0.004), Trial("horizon", 64, 0.4, 0.0005, 0.002),
              Trial("multihillshade", 529, 0.45, 0.0019, 0.009)]
    assert recommend(trials, 0.002).label == "multihillshade 529 sources"
    trials[2].seconds = 0.6
    assert recommend(trials, 0.002).label == "horizon 32 sectors"


def test_cost_fit_recovers_a_fixed_part_and_a_part_per_cell():
    """Made-up timings on a line: the fit returns it and predicts a bigger raster on it;
    scaling by cell count alone would over-predict by the fixed part times the scale."""
    from skyshade.core.run.run_time import CostFit, RunOverhead, fit_cost
    a, b = 0.2, 2e-6
    fit = fit_cost(40_000, a + b * 40_000, 160_000, a + b * 160_000)
    assert fit.fixed == pytest.approx(a) and fit.per_cell == pytest.approx(b)
    assert fit.seconds(770_000) == pytest.approx(a + b * 770_000)
    scaled = (a + b * 160_000) * 770_000 / 160_000
    assert scaled > 1.4 * fit.seconds(770_000)
    # tiles: the line at each read window; the overhead once per run
    assert fit.run_seconds([100_000, 50_000]) == pytest.approx(2 * a + b * 150_000)
    assert RunOverhead(0.01, 1e-7).seconds(1_000_000) == pytest.approx(0.11)
    # noise: a small timing above the large one, or a negative fixed part, is clamped
    noisy = fit_cost(40_000, 0.5, 160_000, 0.4)
    assert 0 <= noisy.fixed <= 0.9 * 0.4 and noisy.seconds(160_000) == pytest.approx(0.4)
    assert noisy.per_cell > 0
    steep = fit_cost(40_000, 0.01, 160_000, 0.2)
    assert steep.fixed == 0.0 and steep.seconds(160_000) == pytest.approx(0.2)
    # one size only: proportional
    assert fit_cost(0, None, 1000, 0.3) == CostFit(0.0, 0.3 / 1000)


def test_small_window_and_run_tiles():
    """The smaller timing window is centred and about a quarter of the sample; the run's
    tiles are the algorithms' plan (one tile where the radius reaches across the raster,
    several read windows with halos where it does not)."""
    from skyshade.core.run.planning import Scene
    from skyshade.core.run.run_time import run_tile_cells, small_window
    rs, cs = small_window((400, 300))
    assert (rs, cs) == (slice(100, 300), slice(75, 225))
    assert small_window((10, 10)) == (slice(1, 9), slice(1, 9))
    g = GridGeometry.projected(3000, 10.0, 10.0)
    steep = Scene(0.0, 2000.0, 1.2, False)
    assert run_tile_cells("horizon", 48, (3000, 3000), g, steep) == [9_000_000]
    gentle = Scene(0.0, 5.0, 0.01, False)  # a few hundred metres of radius
    tiles = run_tile_cells("horizon", 48, (3000, 3000), g, gentle)
    assert len(tiles) > 1 and sum(tiles) > 9_000_000
    assert len(run_tile_cells("multihillshade", 121, (3000, 3000), g, gentle)) > 1


def test_help_shows_the_settings_check():
    """help/settingsreport.html's predicted-against-measured table is what
    scripts/settings_report_check.py renders from help/settings_report_check.csv (the
    measurement itself is the script's, in `make bench`: no timing here), one row per
    shipped DEM."""
    import importlib.util
    from conftest import ROOT
    spec = importlib.util.spec_from_file_location(
        "settings_report_check", ROOT / "scripts" / "settings_report_check.py")
    src = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(src)
    rows = src.read_csv()
    assert sorted(r["dem"] for r in rows) == SHIPPED_DEMS
    page = (ROOT / "help" / "settingsreport.html").read_text(encoding="utf-8")
    assert src.current(page) == src.render(rows), "run scripts/settings_report_check.py --render"
