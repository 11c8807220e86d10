"""What the dialogs promise: help text on every parameter of every algorithm (the settings
report's too), the point-shadow knobs (off by default) in the Advanced section, and no tag for
an output that does not exist ("openness")."""
import pytest

from conftest import ROOT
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


def test_no_openness_tag(skyshade_provider):
    for name in expected_algorithms():
        assert "openness" not in [t.lower() for t in algorithm(name).tags()], name
    tags = [line for line in (ROOT / "metadata.txt").read_text().splitlines()
            if line.startswith("tags=")]
    assert tags and "openness" not in tags[0].lower()
