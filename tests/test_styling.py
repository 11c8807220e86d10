"""Output styling: a fixed stretch per kind of output (the same in every run, whatever the
scene), no statistics sidecar, and a .qml sidecar that never restyles another raster or replaces
a user's style."""
import os
import shutil

import pytest

from conftest import DATA, DELFT

LUX = DATA / "luxembourg_30arcsec_wgs84_nodata.tif"


def qml_stretch(path):
    """(min, max, gradient) of the gray renderer a .qml describes."""
    import xml.etree.ElementTree as ET

    root = ET.parse(str(path)).getroot()
    renderer = root.find(".//rasterrenderer")
    assert renderer is not None and renderer.get("type") == "singlebandgray", path
    ce = renderer.find("contrastEnhancement")
    return (float(ce.find("minValue").text), float(ce.find("maxValue").text),
            renderer.get("gradient"))


def run(alg, dem, out, **extra):
    import processing

    return processing.run(f"skyshade:{alg}", {"INPUT": str(dem), "OUTPUT": str(out), **extra})


def test_v_stretch_is_the_same_for_every_scene(skyshade_provider, tmp_path):
    """Delft (urban lidar) and Luxembourg (V 0.995..1) get the one documented stretch."""
    from skyshade.algorithms.styling import V_STRETCH

    stretches = []
    for dem in (DELFT, LUX):
        out = tmp_path / f"{dem.stem}_v.tif"
        run("horizon", dem, out, SECTORS=8)
        stretches.append(qml_stretch(out.with_suffix(".qml")))
    assert stretches[0] == stretches[1] == (V_STRETCH[0], V_STRETCH[1], "BlackToWhite")


def test_each_output_kind_has_its_documented_stretch(skyshade_provider, tmp_path):
    from skyshade.algorithms.styling import HORIZON_STRETCH, SHADE_STRETCH, V_STRETCH

    run("horizon", DELFT, tmp_path / "v.tif", SECTORS=8,
        SKY_VIEW=str(tmp_path / "svf.tif"), HORIZONS=str(tmp_path / "hz.tif"))
    run("pointshade", DELFT, tmp_path / "s.tif")
    assert qml_stretch(tmp_path / "v.qml")[:2] == V_STRETCH[:2]
    assert qml_stretch(tmp_path / "svf.qml")[:2] == V_STRETCH[:2]
    assert qml_stretch(tmp_path / "hz.qml") == (*HORIZON_STRETCH[:2], "WhiteToBlack")
    assert qml_stretch(tmp_path / "s.qml") == (*SHADE_STRETCH[:2], "BlackToWhite")


def test_no_statistics_sidecar_is_written(skyshade_provider, tmp_path):
    run("horizon", DELFT, tmp_path / "v.tif", SECTORS=8)
    assert sorted(os.listdir(tmp_path)) == ["v.qml", "v.tif"]


def test_output_named_like_the_input_leaves_the_inputs_style_alone(skyshade_provider,
                                                                   tmp_path):
    """mydem.tif + output mydem.tiff: both would read mydem.qml; the user's stays as it was."""
    dem = tmp_path / "mydem.tif"
    shutil.copy(DELFT, dem)
    user_style = tmp_path / "mydem.qml"
    user_style.write_text("<qgis>the user's own style</qgis>")
    run("horizon", dem, tmp_path / "mydem.tiff", SECTORS=8)
    assert (tmp_path / "mydem.tiff").exists()
    assert user_style.read_text() == "<qgis>the user's own style</qgis>"

    user_style.unlink()  # and no sidecar that would restyle the input either
    run("horizon", dem, tmp_path / "mydem.tiff", SECTORS=8)
    assert not user_style.exists()


def test_a_users_style_of_the_output_name_is_kept_and_our_own_is_replaced(skyshade_provider,
                                                                          tmp_path):
    out = tmp_path / "v.tif"
    style = tmp_path / "v.qml"
    style.write_text("<qgis>mine</qgis>")
    run("horizon", DELFT, out, SECTORS=8)
    assert style.read_text() == "<qgis>mine</qgis>"
    style.unlink()
    run("horizon", DELFT, out, SECTORS=8)
    first = style.read_text()
    assert "singlebandgray" in first
    run("horizon", DELFT, out, SECTORS=8)  # a rerun replaces SkyShade's own sidecar
    assert qml_stretch(style) == qml_stretch(tmp_path / "v.qml")


@pytest.mark.parametrize("kind", ["V", "hillshade", "horizons"])
def test_sidecar_opens_styled(skyshade_provider, tmp_path, kind):
    """QGIS opening the output later (drag and drop) finds the fixed stretch."""
    from qgis.core import QgsRasterLayer

    from skyshade.algorithms import styling

    if kind == "hillshade":
        out = tmp_path / "s.tif"
        run("pointshade", DELFT, out)
        want = styling.SHADE_STRETCH
    elif kind == "horizons":
        out = tmp_path / "hz.tif"
        run("horizon", DELFT, tmp_path / "v.tif", SECTORS=8, HORIZONS=str(out))
        want = styling.HORIZON_STRETCH
    else:
        out = tmp_path / "v.tif"
        run("horizon", DELFT, out, SECTORS=8)
        want = styling.V_STRETCH
    layer = QgsRasterLayer(str(out), "x", "gdal")
    assert layer.isValid()
    ce = layer.renderer().contrastEnhancement()
    assert (ce.minimumValue(), ce.maximumValue()) == want[:2]
