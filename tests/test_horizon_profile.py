"""skyshade:horizonprofile, the horizon profile at points, through processing.run.

* Against the independent exact march of tests/reference.py (``dense_horizons(...,
  grid_lines_only=True)``, the grid-line surface of method §3) at 20 points of two shipped
  DEMs: mean |d elevation| <= 0.05 deg.
* The distance to a single crest (a synthetic ridge): within one cell of the crest's.
* Points off the DEM or on nodata: a warning naming them and no rows; an empty layer, a
  layer whose CRS cannot be transformed and points on no valid terrain: a
  QgsProcessingException naming POINTS.  Multipoints split, another CRS reprojected, the
  HTML's polar plots; one qgis_process run.
"""
import math
import os

import numpy as np
import pytest
from osgeo import gdal, osr
from qgis.core import (QgsCoordinateReferenceSystem, QgsCoordinateTransform, QgsFeature,
                       QgsGeometry, QgsPointXY, QgsProcessingContext, QgsProcessingException,
                       QgsProject, QgsVectorLayer)

import reference as ref
from conftest import BIG_TUJUNGA, DELFT, run_qgis_process
from feedbacks import LogFeedback
from test_reference_accuracy import load_dem

EARTH_RADIUS = 6371008.8
gdal.UseExceptions()


def point_layer(xys, crs="EPSG:32611", multi=None):
    """A memory point layer: one feature per (x, y), or per list of (x, y) (a multipoint)."""
    kind = "MultiPoint" if multi else "Point"
    layer = QgsVectorLayer(f"{kind}?crs={crs}" if crs else kind, "points", "memory")
    feats = []
    for xy in xys:
        f = QgsFeature()
        if multi:
            f.setGeometry(QgsGeometry.fromMultiPointXY([QgsPointXY(*p) for p in xy]))
        else:
            f.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(*xy)))
        feats.append(f)
    layer.dataProvider().addFeatures(feats)
    layer.updateExtents()
    return layer


def cell_centre(gt, r, c):
    return gt[0] + (c + 0.5) * gt[1], gt[3] + (r + 0.5) * gt[5]


def run(dem, points, feedback=None, **params):
    """processing.run; returns (rows {(point_id, part): [(az, el, dist)]}, result)."""
    import processing
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    res = processing.run("skyshade:horizonprofile",
                         dict({"INPUT": str(dem), "POINTS": points, "OUTPUT": "memory:"},
                              **params), context=context, feedback=feedback or LogFeedback())
    out = res["OUTPUT"]
    layer = out if isinstance(out, QgsVectorLayer) else context.getMapLayer(out)
    rows = {}
    for f in layer.getFeatures():
        a = f.attributes()
        el = np.nan if a[2] is None or a[2] == "" or str(a[2]) == "NULL" else float(a[2])
        d = np.nan if a[3] is None or str(a[3]) == "NULL" else float(a[3])
        rows.setdefault((int(a[0]), int(a[4])), []).append((float(a[1]), el, d))
    return rows, res


def raster(path, z, gt, epsg=32611, nodata=-9999.0):
    ds = gdal.GetDriverByName("GTiff").Create(str(path), z.shape[1], z.shape[0], 1,
                                              gdal.GDT_Float32)
    ds.SetGeoTransform(gt)
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    ds.SetProjection(srs.ExportToWkt())
    b = ds.GetRasterBand(1)
    b.SetNoDataValue(nodata)
    b.WriteArray(np.where(np.isnan(z), nodata, z).astype(np.float32))
    ds = None
    return path


@pytest.mark.parametrize("path,epsg", [(BIG_TUJUNGA, "EPSG:32611"), (DELFT, "EPSG:28992")],
                         ids=["bigtujunga", "delft"])
def test_against_the_exact_march_at_20_points(skyshade_provider, path, epsg):
    z, g = load_dem(path)
    gt = gdal.Open(str(path)).GetGeoTransform()
    ok = np.zeros(z.shape, bool)
    ok[3:-3, 3:-3] = True
    ok &= np.isfinite(z)
    rng = np.random.default_rng(24)
    idx = rng.choice(np.flatnonzero(ok), 20, replace=False)
    rr, cc = np.unravel_index(idx, z.shape)
    layer = point_layer([cell_centre(gt, r, c) for r, c in zip(rr, cc)], crs=epsg)
    rows, _ = run(path, layer, AZIMUTHS=72, RADIUS=1e7)       # the whole raster
    # the reach spans the raster: curvature where it drops terrain by more than 0.1 m over it
    extent = math.hypot(z.shape[1] * gt[1], z.shape[0] * -gt[5])
    curvature = extent ** 2 / (2 * EARTH_RADIUS) > 0.1
    phis = np.radians(np.arange(72) * 5.0)
    want = np.degrees(np.arctan(ref.dense_horizons(z, g, rr, cc, phis=phis,
                                                   grid_lines_only=True, curvature=curvature)))
    got = np.array([[e for _, e, _ in rows[(f.id(), 0)]] for f in layer.getFeatures()])
    az = np.array([[a for a, _, _ in rows[(f.id(), 0)]] for f in layer.getFeatures()])
    assert np.allclose(az, np.arange(72) * 5.0)
    d = np.abs(got - want)
    assert np.isfinite(d).mean() > 0.95
    assert np.nanmean(d) <= 0.05, np.nanmean(d)


def ridge(tmp_path, D_cells=30, H=50.0, cell=10.0):
    """A plain with one north-south ridge of height H, one cell wide, D_cells east of the
    centre cell: the grid-line surface's only crest is the ridge's column line."""
    n = 121
    z = np.zeros((n, n))
    c0 = 40
    z[:, c0 + D_cells] = H
    gt = (500000.0, cell, 0.0, 4000000.0, 0.0, -cell)
    return raster(tmp_path / "ridge.tif", z, gt), gt, (60, c0), D_cells * cell, H


def test_distance_to_a_single_crest(skyshade_provider, tmp_path):
    path, gt, (r, c), D, H = ridge(tmp_path)
    rows, _ = run(path, point_layer([cell_centre(gt, r, c)]), AZIMUTHS=36, RADIUS=1e6)
    (prof,) = rows.values()
    # the reach spans the raster (1.7 km): the earth's curvature drops the crest by d^2 / 2R
    drop = 1.0 / (2 * EARTH_RADIUS) if (121 * 10.0 * math.sqrt(2)) ** 2 / (
        2 * EARTH_RADIUS) > 0.1 else 0.0
    checked = 0
    for az, el, dist in prof:
        s = math.sin(math.radians(az))
        if s > 0.5:                                   # towards the ridge, within 60 deg of east
            crest = D / s
            assert abs(dist - crest) <= 10.0, (az, dist, crest)
            want = math.degrees(math.atan((H - drop * crest ** 2) / crest))
            assert abs(el - want) < 1e-6, (az, el, want)
            checked += 1
        elif s < -0.1:          # away from it: the level plain, a little below with curvature
            assert -0.001 < el <= 0.0, (az, el)
    assert checked >= 10


def test_warnings_name_points_off_the_dem_and_on_nodata(skyshade_provider, tmp_path):
    z = np.zeros((40, 40))
    z[10:14, 10:14] = np.nan
    gt = (500000.0, 10.0, 0.0, 4000000.0, 0.0, -10.0)
    path = raster(tmp_path / "holes.tif", z, gt)
    layer = point_layer([cell_centre(gt, 20, 20), cell_centre(gt, 12, 12),
                         cell_centre(gt, 20, 80), cell_centre(gt, 25, 25)])
    ids = [f.id() for f in layer.getFeatures()]
    fb = LogFeedback()
    rows, _ = run(path, layer, fb, AZIMUTHS=8)
    assert set(rows) == {(ids[0], 0), (ids[3], 0)}
    assert all(len(v) == 8 for v in rows.values())
    warnings = [line for line in fb.lines if line.startswith("WARNING")]
    off = [w for w in warnings if "off the DEM" in w]
    hole = [w for w in warnings if "nodata" in w]
    assert len(off) == 1 and f"feature id {ids[2]}." in off[0] and "POINTS" in off[0]
    assert len(hole) == 1 and f"feature id {ids[1]}." in hole[0]


def test_multipoints_split_and_another_crs(skyshade_provider, tmp_path):
    path, gt, (r, c), D, H = ridge(tmp_path)
    a, b = cell_centre(gt, r, c), cell_centre(gt, r + 5, c - 3)
    rows, _ = run(path, point_layer([[a, b]], multi=True), AZIMUTHS=16)
    assert {k[1] for k in rows} == {0, 1} and len({k[0] for k in rows}) == 1
    # the same points in WGS 84 degrees give the same profiles
    t = QgsCoordinateTransform(QgsCoordinateReferenceSystem("EPSG:32611"),
                               QgsCoordinateReferenceSystem("EPSG:4326"), QgsProject.instance())
    lonlat = [t.transform(QgsPointXY(*p)) for p in (a, b)]
    rows2, _ = run(path, point_layer([(p.x(), p.y()) for p in lonlat], crs="EPSG:4326"),
                   AZIMUTHS=16)
    got = sorted(v for v in rows2.values())
    want = sorted(v for v in rows.values())
    assert np.allclose(np.array(got, dtype=float), np.array(want, dtype=float), equal_nan=True)


def test_html_has_one_polar_plot_per_point(skyshade_provider, tmp_path):
    path, gt, (r, c), D, H = ridge(tmp_path)
    html = tmp_path / "plots.html"
    _, res = run(path, point_layer([cell_centre(gt, r, c), cell_centre(gt, r - 9, c + 2)]),
                 AZIMUTHS=48, OUTPUT_HTML=str(html))
    assert res["OUTPUT_HTML"] == str(html)
    text = html.read_text()
    assert text.count("<svg") == 2 and text.count("<figure>") == 2
    assert "highest horizon" in text


@pytest.mark.parametrize("case", ["empty", "no crs", "all on nodata", "all off"])
def test_errors_name_points(skyshade_provider, tmp_path, case):
    z = np.zeros((30, 30))
    z[5:10, 5:10] = np.nan
    gt = (500000.0, 10.0, 0.0, 4000000.0, 0.0, -10.0)
    path = raster(tmp_path / "dem.tif", z, gt)
    layer = {"empty": lambda: point_layer([]),
             "no crs": lambda: point_layer([cell_centre(gt, 20, 20)], crs=None),
             "all on nodata": lambda: point_layer([cell_centre(gt, 6, 6),
                                                   cell_centre(gt, 8, 7)]),
             "all off": lambda: point_layer([(0.0, 0.0)])}[case]()
    with pytest.raises(QgsProcessingException) as e:
        run(path, layer, AZIMUTHS=8)
    assert "POINTS" in str(e.value), str(e.value)
    assert "Traceback" not in str(e.value)


@pytest.mark.slow  # qgis_process starts QGIS and loads the kernels: 15-40 s on a loaded machine
def test_qgis_process_writes_the_table(plugin_dir_env, tmp_path):
    import csv
    import json
    path, gt, (r, c), D, H = ridge(tmp_path)
    pts = tmp_path / "pts.geojson"
    x, y = cell_centre(gt, r, c)
    pts.write_text(json.dumps({"type": "FeatureCollection", "crs": {"type": "name", "properties":
                               {"name": "urn:ogc:def:crs:EPSG::32611"}}, "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Point",
                                                            "coordinates": [x, y]}}]}))
    out = tmp_path / "profile.csv"
    proc = run_qgis_process(["run", "skyshade:horizonprofile", f"--INPUT={path}",
                             f"--POINTS={pts}", "--AZIMUTHS=48", f"--OUTPUT={out}"],
                            plugin_dir_env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    with open(out, newline="") as f:
        table = list(csv.DictReader(f))
    assert len(table) == 48
    assert list(table[0]) == ["point_id", "azimuth", "elevation", "distance", "part"]
    east = [t for t in table if float(t["azimuth"]) == 90.0][0]
    assert abs(float(east["distance"]) - D) <= 10.0
    # within the earth's curvature drop over D (300 m: 0.0013 deg), which the reach may model
    assert abs(float(east["elevation"]) - math.degrees(math.atan(H / D))) < 0.005
    assert not os.path.exists(tmp_path / "profile.html")
