"""scripts/demo.py's PNG previews look as QGIS shows the output: the .qml's fixed stretch
(algorithms/styling.py), nodata transparent; the contrast stretch is a separate file."""
import importlib.util
import os
import re

import numpy as np
import pytest
from osgeo import gdal

from conftest import ROOT

gdal.UseExceptions()


def load_demo():
    spec = importlib.util.spec_from_file_location("skyshade_demo", ROOT / "scripts" / "demo.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def tif(path, values, nodata=-9999.0):
    a = np.asarray(values, np.float32)
    ds = gdal.GetDriverByName("GTiff").Create(str(path), a.shape[1], a.shape[0], 1,
                                              gdal.GDT_Float32)
    ds.GetRasterBand(1).WriteArray(a)
    ds.GetRasterBand(1).SetNoDataValue(nodata)
    ds = None
    return str(path)


def test_previews_use_the_qml_stretch_and_transparent_nodata(tmp_path):
    from skyshade.algorithms import styling
    demo = load_demo()
    src = tif(tmp_path / "v.tif", [[0.5, 0.75, 1.0], [0.2, -9999.0, 0.9]])
    fixed, contrast = demo.previews(src, "horizon", str(tmp_path / "v"))
    assert fixed.endswith("v.png") and contrast.endswith("v_contrast.png")
    png = gdal.Open(fixed)
    assert png.RasterCount == 2
    assert png.GetRasterBand(2).GetColorInterpretation() == gdal.GCI_AlphaBand
    gray, alpha = png.GetRasterBand(1).ReadAsArray(), png.GetRasterBand(2).ReadAsArray()
    lo, hi, gradient = styling.stretch_for("horizon", "OUTPUT")
    assert (lo, hi, gradient) == styling.V_STRETCH == (0.5, 1.0, "black-to-white")
    assert gray[0].tolist() == [0, 128, 255] and gray[1, 0] == 0 and gray[1, 2] == 204
    assert alpha.tolist() == [[255, 255, 255], [255, 0, 255]]
    # the contrast stretch: the percentiles, so the darkest valid cell is black there too
    cds = gdal.Open(contrast)
    c = cds.GetRasterBand(1).ReadAsArray()
    assert c[1, 0] == 0 and c[0, 2] == 255 and c[0, 0] > 0


def test_white_to_black_outputs_are_reversed(tmp_path):
    demo = load_demo()
    src = tif(tmp_path / "h.tif", [[0.0, 22.5, 45.0]])
    png = demo.png_preview(src, str(tmp_path / "h.png"), (0.0, 45.0, "white-to-black"))
    ds = gdal.Open(png)
    assert ds.GetRasterBand(1).ReadAsArray().tolist() == [[255, 128, 0]]


@pytest.mark.slow
def test_make_demo_runs_every_registered_algorithm(tmp_path):
    """`make demo` (the README's first command) runs every algorithm qgis_process lists,
    each with what it needs: the horizon profile takes sites of the DEM (POINTS).  On the
    smallest shipped DEM, into a folder of its own."""
    import subprocess
    import sys
    dem = str(ROOT / "data" / "luxembourg_30arcsec_wgs84_nodata.tif")
    proc = subprocess.run([sys.executable, str(ROOT / "scripts" / "demo.py"), "--out",
                           str(tmp_path), dem], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    listed = re.findall(r"(skyshade:\w+) \(", proc.stdout)
    assert "skyshade:horizonprofile" in listed and "skyshade:horizon" in listed
    stem = "luxembourg_30arcsec_wgs84_nodata"
    for alg in listed:
        short = alg.split(":")[1]
        if alg in load_demo().SETUP_ALGORITHMS:
            continue
        made = [n for n in os.listdir(tmp_path) if n.startswith(f"{stem}_{short}.")]
        assert made, (alg, sorted(os.listdir(tmp_path)))
    rows = open(tmp_path / f"{stem}_horizonprofile.csv").read().splitlines()
    assert rows[0].startswith("point_id,azimuth,elevation,distance") and len(rows) > 360
