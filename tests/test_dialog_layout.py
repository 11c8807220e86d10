"""What the dialogs promise: help text on every parameter of every algorithm (the settings
report's too), the point-shadow knobs (off by default) in the Advanced section, and the
"openness" tag exactly where the outputs exist (skyshade:horizon's POSITIVE_OPENNESS and
NEGATIVE_OPENNESS, and the plugin's metadata)."""
import pytest

from conftest import ROOT
from test_dialogs import gui  # noqa: F401  (the fixture)
from test_plugin import expected_algorithms

POINT_SHADOW = ("SHADOW_WEIGHT", "SHADOW_AZIMUTH", "SHADOW_ALTITUDE")


def algorithm(name):
    from qgis.core import QgsApplication

    return QgsApplication.processingRegistry().algorithmById(f"skyshade:{name}")


@pytest.mark.parametrize("name", sorted(expected_algorithms()))
def test_every_parameter_has_help(skyshade_provider, name):
    alg = algorithm(name)
    missing = [p.name() for p in alg.parameterDefinitions() if not p.help().strip()]
    assert not missing, f"{name}: no help text for {missing}"


@pytest.mark.parametrize("name", sorted(expected_algorithms()))
def test_point_shadow_knobs_are_advanced(skyshade_provider, name):
    from skyshade.algorithms import compat

    alg = algorithm(name)
    knobs = [alg.parameterDefinition(n) for n in POINT_SHADOW]
    knobs = [p for p in knobs if p is not None]
    if name in ("horizon", "multihillshade"):
        assert len(knobs) == 3
    for p in knobs:
        assert p.flags() & compat.FLAG_ADVANCED, f"{name}.{p.name()} is in the main section"


def test_openness_tag_where_openness_is_offered(skyshade_provider):
    """The tag only on the algorithm that writes openness (and the plugin offering it)."""
    for name in expected_algorithms():
        alg = algorithm(name)
        offers = any("OPENNESS" in d.name() for d in alg.destinationParameterDefinitions())
        tagged = "openness" in [t.lower() for t in alg.tags()]
        assert tagged == offers == (name == "horizon"), name
    for out in ("POSITIVE_OPENNESS", "NEGATIVE_OPENNESS"):
        assert algorithm("horizon").parameterDefinition(out) is not None
    tags = [line for line in (ROOT / "metadata.txt").read_text().splitlines()
            if line.startswith("tags=")]
    assert tags and "openness" in tags[0].lower().split("=", 1)[1].split(",")


def test_samples_is_a_choice_of_valid_counts_and_stays_a_count(gui):
    """The toolbox dialog offers the valid counts; what it hands the algorithm is the count
    itself, so qgis_process --SAMPLES=121, processing.run and saved models are unchanged."""
    from processing.gui.AlgorithmDialog import AlgorithmDialog
    from qgis.core import QgsApplication, QgsProcessingParameterNumber
    from qgis.PyQt.QtWidgets import QComboBox

    from skyshade.core.sky.sky_weights import valid_counts

    alg = QgsApplication.processingRegistry().createAlgorithmById("skyshade:multihillshade")
    assert isinstance(alg.parameterDefinition("SAMPLES"), QgsProcessingParameterNumber)
    dialog = AlgorithmDialog(alg)
    try:
        from qgis.core import QgsProcessingContext

        wrapper = dialog.mainWidget().wrappers["SAMPLES"]
        combo = wrapper.wrappedWidget()
        assert isinstance(combo, QComboBox)
        counts = [combo.itemData(i) for i in range(combo.count())]
        assert counts == valid_counts() and 100 not in counts and 9 in counts
        assert wrapper.parameterValue() == 121
        context = QgsProcessingContext()
        wrapper.setParameterValue(529, context)
        assert wrapper.parameterValue() == 529 and "529" in combo.currentText()
        wrapper.setParameterValue("25", context)  # as a batch file or a string setting gives it
        assert wrapper.parameterValue() == 25
        # what the dialog hands the algorithm: the count itself
        from conftest import DELFT

        dialog.mainWidget().wrappers["INPUT"].setParameterValue(str(DELFT), context)
        assert dialog.mainWidget().createProcessingParameters()["SAMPLES"] == 25
    finally:
        dialog.deleteLater()


def test_samples_in_the_model_designer_keeps_qgis_widget(gui):
    """The designer's widget can take SAMPLES from a model input, as for any number."""
    from processing.modeler.ModelerParametersDialog import ModelerParametersDialog
    from qgis.core import QgsApplication, QgsProcessingModelAlgorithm
    from qgis.gui import QgsProcessingModelerParameterWidget

    alg = QgsApplication.processingRegistry().createAlgorithmById("skyshade:multihillshade")
    dialog = ModelerParametersDialog(alg, QgsProcessingModelAlgorithm("m", "g"))
    try:
        assert isinstance(dialog.widget.widget.wrappers["SAMPLES"],
                          QgsProcessingModelerParameterWidget)
    finally:
        dialog.deleteLater()
