"""Model builder parity: every parameter and output of every SkyShade algorithm works as a model
input and output (through a saved and reloaded .model3), and the example model
help/relief_composite.model3 loads, is what scripts/make_model.py builds, validates as the model
designer validates it (no red child, no message), lists DEM first, and runs from Python, through
the designer's checks and from ``qgis_process run help/relief_composite.model3``.
"""
import importlib.util
import json

import numpy as np
import pytest
from osgeo import gdal

from conftest import DELFT, ROOT, run_qgis_process
from test_plugin import expected_algorithms
from skyshade.core.horizon.horizons import DEFAULT_SECTORS

gdal.UseExceptions()

MODEL = ROOT / "help" / "relief_composite.model3"
SHADERS = [n for n in ("horizon", "multihillshade", "pointshade") if n in expected_algorithms()]
# small settings, so that each model runs in about a second on the Delft DSM
FAST = {"multihillshade": {"SAMPLES": 25}, "horizon": {"SECTORS": 8}}


def load_make_model():
    spec = importlib.util.spec_from_file_location("skyshade_make_model",
                                                  ROOT / "scripts" / "make_model.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def load_model(path=MODEL):
    from qgis.core import QgsProcessingModelAlgorithm

    model = QgsProcessingModelAlgorithm()
    assert model.fromFile(str(path)), f"QGIS cannot read {path}"
    return model


def read(path):
    ds = gdal.Open(str(path))
    band = ds.GetRasterBand(1)
    return band.ReadAsArray().astype(np.float64), band.GetNoDataValue()


# --------------------------------------------------------------------------------------------
# Every parameter and output as model input and output
# --------------------------------------------------------------------------------------------
def model_exposing_everything(alg_id):
    """A one-child model whose inputs are every parameter of ``alg_id`` (same names) and
    whose outputs are every output of it."""
    from qgis.core import (
        QgsApplication,
        QgsProcessingDestinationParameter,
        QgsProcessingModelAlgorithm,
        QgsProcessingModelChildAlgorithm,
        QgsProcessingModelChildParameterSource,
        QgsProcessingModelOutput,
        QgsProcessingModelParameter,
    )

    alg = QgsApplication.processingRegistry().algorithmById(alg_id)
    model = QgsProcessingModelAlgorithm(f"all of {alg_id}", "tests", "everything")
    child = QgsProcessingModelChildAlgorithm(alg_id)
    child.setChildId("alg")
    outputs = {}
    for p in alg.parameterDefinitions():
        if isinstance(p, QgsProcessingDestinationParameter):
            out = QgsProcessingModelOutput(p.name(), p.description())
            out.setChildId("alg")
            out.setChildOutputName(p.name())
            outputs[p.name()] = out
            continue
        model.addModelParameter(p.clone(), QgsProcessingModelParameter(p.name()))
        child.addParameterSources(
            p.name(), [QgsProcessingModelChildParameterSource.fromModelParameter(p.name())])
    child.setModelOutputs(outputs)
    model.addChildAlgorithm(child)
    model.updateDestinationParameters()
    return alg, model


@pytest.mark.parametrize("name", SHADERS)
def test_every_parameter_and_output_works_in_a_model(skyshade_provider, tmp_path, name):
    import processing
    from qgis.core import QgsProcessingDestinationParameter

    alg, built = model_exposing_everything(f"skyshade:{name}")
    path = tmp_path / f"{name}.model3"
    assert built.toFile(str(path))
    model = load_model(path)  # what a saved model gives back

    inputs = [p for p in alg.parameterDefinitions()
              if not isinstance(p, QgsProcessingDestinationParameter)]
    model_inputs = {p.name(): p for p in model.parameterDefinitions()
                    if not isinstance(p, QgsProcessingDestinationParameter)}
    assert set(model_inputs) == {p.name() for p in inputs}
    for p in inputs:  # the definitions survive the round trip: type, default, flags, range
        q = model_inputs[p.name()]
        assert q.type() == p.type() and q.defaultValue() == p.defaultValue(), p.name()
        assert q.flags() == p.flags(), p.name()
        if p.type() == "number":
            assert (q.minimum(), q.maximum(), q.dataType()) == \
                (p.minimum(), p.maximum(), p.dataType()), p.name()
    from model_compat import model_output_parameter

    outputs = [o.name() for o in alg.outputDefinitions()]
    # "alg:OUTPUT" on 3.22, named after the output's description on 3.40+
    dest = {o: model_output_parameter(model, "alg", o) for o in outputs}
    destinations = {d.name() for d in model.destinationParameterDefinitions()}
    assert destinations == set(dest.values()) and len(destinations) == len(outputs)

    # every input given a value (its default, explicitly), every output a file
    params = {p.name(): p.defaultValue() for p in inputs if p.defaultValue() is not None}
    params.update({"INPUT": str(DELFT), "BAND": 1, **FAST.get(name, {})})
    inputs_only = dict(params)
    params.update({dest[o]: str(tmp_path / f"{o}.tif") for o in outputs})
    results = processing.run(model, params)
    for o in outputs:
        assert results[dest[o]] == str(tmp_path / f"{o}.tif"), o
        assert (tmp_path / f"{o}.tif").exists(), o

    # the model computes what the algorithm computes on its own
    alone = processing.run(f"skyshade:{name}", {**inputs_only,
                                                "OUTPUT": str(tmp_path / "alone.tif")})
    a, _ = read(tmp_path / "OUTPUT.tif")
    b, _ = read(alone["OUTPUT"])
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-6)


# --------------------------------------------------------------------------------------------
# The example model
# --------------------------------------------------------------------------------------------
EXPECTED_INPUTS = {"DEM", "SECTORS", "SUN_AZIMUTH", "SUN_ALTITUDE", "SUN_WEIGHT"}


def test_example_model_loads(skyshade_provider):
    model = load_model()
    assert model.displayName() == "Relief composite"
    children = model.childAlgorithms()
    assert {c.algorithmId() for c in children.values()} == {
        "skyshade:horizon", "skyshade:pointshade", "gdal:rastercalculator"}
    for cid, child in children.items():
        assert child.algorithm() is not None, f"{cid}: {child.algorithmId()} is not available"
    names = {p.name() for p in model.parameterDefinitions()}
    assert names == EXPECTED_INPUTS | {"blend:COMPOSITE"}
    assert [o.name() for o in model.outputDefinitions()] == ["blend:COMPOSITE"]
    assert model.shortHelpString() or model.helpContent()


def test_example_model_is_what_make_model_builds(skyshade_provider, tmp_path):
    """help/relief_composite.model3 is regenerated by scripts/make_model.py, not hand-edited."""
    mm = load_make_model()
    built = mm.build_model()
    path = tmp_path / "built.model3"
    assert built.toFile(str(path))
    # Qt writes XML attributes in a per-process hash order: compare the trees, not the text
    assert xml_tree(path) == xml_tree(MODEL), \
        "help/relief_composite.model3 differs from scripts/make_model.py: run `make model`"


def xml_tree(path):
    """The model file as a comparable tree, without what only the writer's QGIS version
    decides: the keys 3.26+ add (tests/model_compat.py's MODEL_WRITER_KEYS), and the name of a
    model output's destination parameter ("blend:COMPOSITE" from 3.22, after the output's
    description from 3.40 on), which is read from its child and output instead."""
    import xml.etree.ElementTree as ET

    from model_compat import MODEL_WRITER_KEYS

    root = ET.parse(str(path)).getroot()
    # the model's map is the document's root element (<Option type="Map">)
    top = root if root.find("Option[@name='model_name']") is not None else root.find("Option")
    for key in MODEL_WRITER_KEYS:
        for e in top.findall(f"Option[@name='{key}']"):
            top.remove(e)
    defs = top.find("Option[@name='parameterDefinitions']")
    for d in list(defs) if defs is not None else []:
        meta = d.find("Option[@name='metadata']")
        if meta is None:
            continue
        child = meta.find("Option[@name='_modelChildId']")
        output = meta.find("Option[@name='_modelChildOutputName']")
        if child is not None and output is not None:
            name = f"{child.get('value')}:{output.get('value')}"
            d.set("name", name)
            d.find("Option[@name='name']").set("value", name)
        for e in meta.findall("Option"):
            if e.get("name", "").startswith("_modelChild"):
                meta.remove(e)
        if not len(meta):
            meta.attrib.pop("type", None)

    def canon(e):
        return (e.tag, tuple(sorted(e.attrib.items())), (e.text or "").strip(),
                tuple(sorted(canon(c) for c in e)))

    return canon(root)


def test_example_model_validates_as_the_designer_does(skyshade_provider):
    """No red child, no "Parameter ... is mandatory": what Run in the designer checks first."""
    from model_compat import validate_child, validate_model

    model = load_model()
    ok, issues = validate_model(model)
    assert ok and issues == [], issues
    for child_id in model.childAlgorithms():
        ok, issues = validate_child(model, child_id)
        assert ok and issues == [], (child_id, issues)


def test_validation_catches_a_child_parameter_left_unset(skyshade_provider):
    """The check above can fail: a child parameter without a value is reported by name."""
    from model_compat import validate_child, validate_model

    from qgis.core import QgsProcessingModelAlgorithm

    saved = load_model().toVariant()
    del saved["children"]["diffuse"]["params"]["INPUT"]  # no default: refused on every version
    model = QgsProcessingModelAlgorithm()
    assert model.loadVariant(saved)
    ok, issues = validate_child(model, "diffuse")
    assert not ok and any("INPUT" in i for i in issues), issues
    ok, issues = validate_model(model)
    assert not ok and any("INPUT" in i for i in issues), issues


def test_example_model_lists_the_dem_first(skyshade_provider):
    """The run dialog shows the inputs in this order (by name on 3.22)."""
    model = load_model()  # held: the definitions belong to it
    names = [p.name() for p in model.parameterDefinitions()]
    assert names[0] == "DEM", names


def test_example_model_runs_as_the_designer_runs_it(skyshade_provider, tmp_path):
    """Only the DEM given, as in the run dialog with its defaults: the parameter check the
    dialog makes, then the algorithm run the dialog's task makes (QgsProcessingAlgorithm.run)."""
    from qgis.core import QgsProcessingContext, QgsProcessingFeedback, QgsProject

    model = load_model()
    out = tmp_path / "composite.tif"
    params = {"DEM": str(DELFT), "blend:COMPOSITE": str(out)}
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    feedback = QgsProcessingFeedback()
    ok, message = model.checkParameterValues(params, context)
    assert ok, message
    results, ok = model.run(params, context, feedback)
    assert ok, feedback.textLog() if hasattr(feedback, "textLog") else "model run failed"
    assert results["blend:COMPOSITE"] == str(out)
    check_composite(out, expected_composite(tmp_path))


def expected_composite(tmp_path, weight=0.2, sectors=DEFAULT_SECTORS, azimuth=315.0,
                       altitude=45.0):
    import processing

    v = processing.run("skyshade:horizon", {"INPUT": str(DELFT), "BAND": 1, "SECTORS": sectors,
                                            "OUTPUT": str(tmp_path / "v.tif")})["OUTPUT"]
    s = processing.run("skyshade:pointshade", {
        "INPUT": str(DELFT), "BAND": 1, "AZIMUTH": azimuth, "ALTITUDE": altitude,
        "OUTPUT": str(tmp_path / "s.tif")})["OUTPUT"]
    (V, nd), (S, _) = read(v), read(s)
    out = (1 - weight) * V + weight * S
    out[V == nd] = np.nan
    return out


def check_composite(path, expected):
    got, nodata = read(path)
    assert nodata == -9999.0
    holes = np.isnan(expected)
    assert np.array_equal(got == nodata, holes), "nodata where the DEM has none, or not kept"
    np.testing.assert_allclose(got[~holes], expected[~holes], rtol=0, atol=1e-5)


def test_example_model_runs_from_python(skyshade_provider, tmp_path):
    import processing

    out = tmp_path / "composite.tif"
    results = processing.run(load_model(), {"DEM": str(DELFT), "SECTORS": 16,
                                            "SUN_WEIGHT": 0.3, "blend:COMPOSITE": str(out)})
    assert results["blend:COMPOSITE"] == str(out)
    check_composite(out, expected_composite(tmp_path, weight=0.3, sectors=16))


@pytest.mark.slow
def test_example_model_runs_from_qgis_process(plugin_dir_env, skyshade_provider, tmp_path):
    """Only DEM and the output given: 3.22 must still apply the model's defaults."""
    out = tmp_path / "composite.tif"
    proc = run_qgis_process(["--json", "run", str(MODEL), f"--DEM={DELFT}",
                             f"--blend:COMPOSITE={out}"], plugin_dir_env)
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, log
    assert "Traceback" not in log
    doc = json.loads(proc.stdout[proc.stdout.index("{"):])
    assert doc["results"] == {"blend:COMPOSITE": str(out)}
    check_composite(out, expected_composite(tmp_path))


def test_example_model_bad_parameter_fails_from_qgis_process(plugin_dir_env, tmp_path):
    out = tmp_path / "composite.tif"
    proc = run_qgis_process(["run", str(MODEL), f"--DEM={DELFT}", "--SECTORS=2",
                             f"--blend:COMPOSITE={out}"], plugin_dir_env)
    assert proc.returncode != 0
    assert "SECTORS" in proc.stdout + proc.stderr
    assert not out.exists()


def test_example_model_help_from_qgis_process(plugin_dir_env):
    proc = run_qgis_process(["help", str(MODEL)], plugin_dir_env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for name in sorted(EXPECTED_INPUTS) + ["blend:COMPOSITE"]:
        assert f"\n{name}: " in proc.stdout, name
