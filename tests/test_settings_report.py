"""skyshade:settingsreport from qgis_process, and its recommendation checked against the dense reference."""
import json

import numpy as np
import pytest
from osgeo import gdal

from conftest import BIG_TUJUNGA, run_qgis_process
from reference import dense_radiance
from skyshade.core.settings_eval import Trial, pareto, recommend, representative_window
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizons import sky_radiance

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
    assert results["RECOMMENDED_METHOD"] in ("horizon", "multihillshade")
    assert results["AUTO_RADIUS"] > 0
    setting = int(results["RECOMMENDED"])
    # check the recommendation on the crop against the dense bilinear reference
    ds = gdal.Open(crop)
    z = ds.ReadAsArray().astype(np.float64)
    g = GridGeometry.projected(z.shape[0], 30.0, 30.0)
    if results["RECOMMENDED_METHOD"] == "horizon":
        V, _ = sky_radiance(z, g, setting)
    else:
        from skyshade.core.multihillshade import multihillshade_tile
        from skyshade.core.sky_weights import sky_samples_for_count
        V = multihillshade_tile(z, g, sky_samples_for_count(setting), True)
    rng = np.random.default_rng(2)
    rows = rng.integers(3, 117, 150)
    cols = rng.integers(3, 117, 150)
    ref, _ = dense_radiance(z, g, rows, cols, n_az=360)
    err = np.abs(V[rows, cols] - ref)
    print(f"recommended {results['RECOMMENDED_METHOD']} {setting}: mean {err.mean():.4f}, "
          f"p99 {np.percentile(err, 99):.4f} against the dense reference")
    assert err.mean() <= target, err.mean()
