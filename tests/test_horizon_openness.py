"""skyshade:horizon's openness outputs and its outputs on demand, through processing.run.

* POSITIVE_OPENNESS / NEGATIVE_OPENNESS against closed forms (help/method.html §2.1, §9): an
  open plane is 90 at any slope (its horizons atan(G cos(phi - a)) cancel in pairs); a pit's
  axis is 90 - atan(D / R) positive and 90 negative, the mesa that is the pit upside down the
  reverse; a canyon floor 90 - mean_i Theta_i (its analytic horizons), 90 negative.  Test
  points 2 or more cells from a break of slope, as everywhere in method §9: on a V valley's
  crease itself the sweep's blend between lines (method §4.5) errs by up to 0.3 deg in one
  direction, 0.04-0.3 deg in openness (an exact ray march there gives the closed form).
* tiled = untiled to 1e-6, with nodata and a search radius;
* OUTPUT left out: a sky-view-factor-only run writes the same sky-view factor, bit for bit,
  and no V; no output at all is refused, naming OUTPUT;
* the outputs load with the documented openness stretch.
"""
import math

import numpy as np
import pytest

import synthetic as S
from mh_helpers import read, write_tif

SECTORS = 32
PHIS = (np.arange(SECTORS) + 0.5) * (2.0 * math.pi / SECTORS)  # the algorithm's sector centres


@pytest.fixture(scope="module")
def provider(skyshade_provider):
    return skyshade_provider


def run(tmp_path, z, name, dx=1.0, outputs=("POSITIVE_OPENNESS", "NEGATIVE_OPENNESS"),
        **params):
    """processing.run of skyshade:horizon on ``z``; {output name: array} of ``outputs``."""
    import processing

    p = {"INPUT": write_tif(tmp_path / f"{name}_in.tif", z, dx=dx), "BAND": 1,
         "SECTORS": SECTORS}
    for o in outputs:
        p[o] = str(tmp_path / f"{name}_{o.lower()}.tif")
    p.update(params)
    res = processing.run("skyshade:horizon", p)
    return {o: read(res[o]) for o in outputs}, res


def test_open_plane_is_90_at_any_slope(provider, tmp_path):
    case = S.tilted_plane(25.0, 120.0, n=41, dx=5.0)
    out, _ = run(tmp_path, case.z, "plane", dx=5.0)
    for r, c, _ in case.points:
        assert abs(out["POSITIVE_OPENNESS"][r, c] - 90.0) < 1e-4, (r, c)
        assert abs(out["NEGATIVE_OPENNESS"][r, c] - 90.0) < 1e-4, (r, c)


def test_positive_openness_weighs_a_skys_refined_sectors_by_width(provider, tmp_path):
    """Under a narrow spot the sky's sectors are refined around it (unequal widths); openness
    is still the mean over azimuth, so on an open plane it stays 90 (an unweighted mean of
    the refined sectors leans towards the spot's uphill azimuth: several degrees below)."""
    case = S.tilted_plane(25.0, 120.0, n=41, dx=5.0)
    out, _ = run(tmp_path, case.z, "plane_spot", dx=5.0, outputs=("POSITIVE_OPENNESS",),
                 SKY="spot:300,30,400,1")
    for r, c, _ in case.points:
        assert abs(out["POSITIVE_OPENNESS"][r, c] - 90.0) < 0.05, (r, c)


def test_pit_and_mesa(provider, tmp_path):
    case = S.cylindrical_pit(R_cells=30.5, D=12.0, cell=2.0)
    rc, cc = case.info["centre"]
    expect = 90.0 - np.degrees(case.horizon(rc, cc, PHIS)).mean()
    assert abs(expect - (90.0 - math.degrees(math.atan(12.0 / (31.0 * 2.0))))) < 1e-9
    pit, _ = run(tmp_path, case.z, "pit", dx=2.0, RADIUS=1000.0)
    mesa, _ = run(tmp_path, -case.z, "mesa", dx=2.0, RADIUS=1000.0)
    # the staircase rim leaves ~0.2-0.3 cells of ambiguity in R, 0.18 deg per metre of R here:
    # measured 0.095 deg (R 0.27 cells beyond the closed form's), the closed form 10.95 below 90
    assert abs(pit["POSITIVE_OPENNESS"][rc, cc] - expect) < 0.15
    assert abs(pit["NEGATIVE_OPENNESS"][rc, cc] - 90.0) < 1e-4
    assert abs(mesa["NEGATIVE_OPENNESS"][rc, cc] - expect) < 0.15
    assert abs(mesa["POSITIVE_OPENNESS"][rc, cc] - 90.0) < 1e-4
    # the sweep of -z of the mesa is the pit's own sweep
    assert abs(mesa["NEGATIVE_OPENNESS"][rc, cc] - pit["POSITIVE_OPENNESS"][rc, cc]) < 1e-5


def test_canyon_floor(provider, tmp_path):
    case = S.canyon(H=10.0, n_floor=9, cell=1.0)
    out, _ = run(tmp_path, case.z, "canyon", RADIUS=10000.0)
    floor = [(r, c) for (r, c, v) in case.points if v < 1.0]
    assert floor
    for r, c in floor:
        expect = 90.0 - np.degrees(case.horizon(r, c, PHIS)).mean()
        assert expect < 60.0
        assert abs(out["POSITIVE_OPENNESS"][r, c] - expect) < 0.05, (r, c)
        assert abs(out["NEGATIVE_OPENNESS"][r, c] - 90.0) < 1e-4, (r, c)


def _fractal():
    z = S.fractal_dem(90, 70, relief=300.0, seed=11)[0]
    z[30:34, 20:25] = np.nan
    return z


def test_tiled_equals_untiled(provider, tmp_path):
    z = _fractal()
    one, _ = run(tmp_path, z, "one", dx=10.0, RADIUS=150.0, TILE_SIZE=0)
    tiled, _ = run(tmp_path, z, "tiled", dx=10.0, RADIUS=150.0, TILE_SIZE=24)
    for name, a in one.items():
        b = tiled[name]
        assert np.array_equal(np.isnan(a), np.isnan(b)), name
        assert np.nanmax(np.abs(a - b)) < 1e-6, name
        assert np.nanmax(a) - np.nanmin(a) > 20.0, name  # the fractal is not flat


def test_sky_view_only_skips_v_and_gives_the_same_bits(provider, tmp_path):
    z = _fractal()
    both, _ = run(tmp_path, z, "both", dx=10.0, outputs=("OUTPUT", "SKY_VIEW"))
    alone, res = run(tmp_path, z, "alone", dx=10.0, outputs=("SKY_VIEW",))
    assert np.array_equal(both["SKY_VIEW"], alone["SKY_VIEW"], equal_nan=True)
    assert not res.get("OUTPUT")
    written = sorted(p.name for p in tmp_path.glob("alone*") if "_in." not in p.name)
    assert written == ["alone_sky_view.qml", "alone_sky_view.tif"]


def test_no_output_at_all_is_refused_naming_output(provider, tmp_path):
    import processing
    from qgis.core import QgsProcessingException

    dem = write_tif(tmp_path / "dem.tif", _fractal(), dx=10.0)
    with pytest.raises(QgsProcessingException) as err:
        processing.run("skyshade:horizon", {"INPUT": dem, "BAND": 1})
    msg = str(err.value)
    assert "OUTPUT" in msg and "SKY_VIEW" in msg and "NEGATIVE_OPENNESS" in msg, msg
    # the same without an exception: the model designer's and qgis_process's check
    from qgis.core import QgsApplication, QgsProcessingContext

    alg = QgsApplication.processingRegistry().createAlgorithmById("skyshade:horizon")
    ok, msg = alg.checkParameterValues({"INPUT": dem, "BAND": 1}, QgsProcessingContext())
    assert not ok and "OUTPUT" in msg
    ok, _ = alg.checkParameterValues({"INPUT": dem, "BAND": 1,
                                      "NEGATIVE_OPENNESS": str(tmp_path / "n.tif")},
                                     QgsProcessingContext())
    assert ok


def test_openness_outputs_load_with_their_stretch(provider, tmp_path):
    from test_styling import qml_stretch

    from skyshade.algorithms.styling import OPENNESS_STRETCH

    run(tmp_path, _fractal(), "st", dx=10.0)
    for o in ("positive_openness", "negative_openness"):
        assert qml_stretch(tmp_path / f"st_{o}.qml") == (*OPENNESS_STRETCH[:2], "BlackToWhite")
        assert not (tmp_path / f"st_{o}.tif.aux.xml").exists()


def test_a_model_step_asked_only_for_the_sky_view_factor(provider, tmp_path):
    """In a model, an optional destination that is neither a model output nor used downstream
    gets no value: the step runs without V (no temporary V is written) and the model still
    validates and runs."""
    import processing
    from qgis.core import (
        QgsProcessingFeedback,
        QgsProcessingModelAlgorithm,
        QgsProcessingModelChildAlgorithm,
        QgsProcessingModelChildParameterSource,
        QgsProcessingModelOutput,
        QgsProcessingModelParameter,
        QgsProcessingParameterRasterLayer,
    )

    from model_compat import model_output_parameter

    model = QgsProcessingModelAlgorithm("svf only", "tests", "svf")
    model.addModelParameter(QgsProcessingParameterRasterLayer("DEM", "DEM"),
                            QgsProcessingModelParameter("DEM"))
    child = QgsProcessingModelChildAlgorithm("skyshade:horizon")
    child.setChildId("hz")
    child.addParameterSources(
        "INPUT", [QgsProcessingModelChildParameterSource.fromModelParameter("DEM")])
    child.addParameterSources("BAND", [QgsProcessingModelChildParameterSource.fromStaticValue(1)])
    child.addParameterSources(
        "SECTORS", [QgsProcessingModelChildParameterSource.fromStaticValue(SECTORS)])
    out = QgsProcessingModelOutput("SKY_VIEW", "Sky-view factor")
    out.setChildId("hz")
    out.setChildOutputName("SKY_VIEW")
    child.setModelOutputs({"SKY_VIEW": out})
    model.addChildAlgorithm(child)
    model.updateDestinationParameters()
    dem = write_tif(tmp_path / "dem.tif", _fractal(), dx=10.0)

    class Log(QgsProcessingFeedback):
        text = []

        def pushInfo(self, info):  # noqa: N802
            self.text.append(info)
            super().pushInfo(info)

        def pushCommandInfo(self, info):  # noqa: N802
            self.text.append(info)
            super().pushCommandInfo(info)

    log = Log()
    dest = model_output_parameter(model, "hz", "SKY_VIEW")
    res = processing.run(model, {"DEM": dem, dest: str(tmp_path / "svf.tif")}, feedback=log)
    assert res[dest] == str(tmp_path / "svf.tif")
    alone, _ = run(tmp_path, _fractal(), "alone", dx=10.0, outputs=("SKY_VIEW",))
    assert np.array_equal(read(tmp_path / "svf.tif"), alone["SKY_VIEW"], equal_nan=True)
    # what the model handed its step (QGIS logs it as the model's results): no OUTPUT
    inputs = [t.split("'CHILD_RESULTS'")[0] for t in log.text if "'CHILD_INPUTS'" in t]
    assert inputs and "'SKY_VIEW'" in inputs[0] and "'OUTPUT'" not in inputs[0], log.text


@pytest.mark.slow
def test_qgis_process_openness_without_v_and_nothing_refused(plugin_dir_env, tmp_path):
    """qgis_process: outputs not given are not written (results: null); no output at all exits
    non-zero naming OUTPUT, without a traceback."""
    import json

    from conftest import DELFT, run_qgis_process

    pos, neg = tmp_path / "pos.tif", tmp_path / "neg.tif"
    proc = run_qgis_process(["--json", "run", "skyshade:horizon", f"--INPUT={DELFT}",
                             "--BAND=1", "--SECTORS=8", "--RADIUS=20",
                             f"--POSITIVE_OPENNESS={pos}", f"--NEGATIVE_OPENNESS={neg}"],
                            plugin_dir_env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    results = json.loads(proc.stdout[proc.stdout.index("{"):])["results"]
    assert results["POSITIVE_OPENNESS"] == str(pos) and results["NEGATIVE_OPENNESS"] == str(neg)
    assert not results.get("OUTPUT") and not results.get("SKY_VIEW")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["neg.qml", "neg.tif", "pos.qml",
                                                          "pos.tif"]
    a, b = read(pos), read(neg)
    assert np.isfinite(a).mean() > 0.9 and np.array_equal(np.isnan(a), np.isnan(b))
    assert 0.0 <= np.nanmin(a) and np.nanmax(a) <= 180.0 and np.nanmax(np.abs(a - b)) > 10.0
    proc = run_qgis_process(["run", "skyshade:horizon", f"--INPUT={DELFT}", "--BAND=1"],
                            plugin_dir_env)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "OUTPUT" in text and "Traceback" not in text, text
