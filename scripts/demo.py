"""`make demo`: render the sample DEMs with every registered skyshade algorithm.

Every algorithm that ``qgis_process list`` shows under ``skyshade:`` is run on each DEM with
INPUT, BAND=1 and its main raster output (and no other parameter, so each runs on its defaults);
the GeoTIFFs and 8-bit PNG previews go to build/demo/ and their paths are printed.  An
algorithm that takes POINTS (the horizon profile) gets three sites of the DEM (its centre and
two points between it and the corners, ``<dem>_sites.geojson``) and writes its table as CSV
and its polar plots as HTML. A preview
``<dem>_<algorithm>.png`` is drawn as QGIS draws the output: the same fixed stretch as the
``.qml`` beside it (algorithms/styling.py: V 0.5 black to 1 white, the hillshade 0 to 1) and
nodata transparent; ``<dem>_<algorithm>_contrast.png`` stretches the 1st to 99th percentile
instead, to show detail the fixed stretch keeps pale. Exits non-zero if any run fails.
"""
import argparse
import os
import re
import sys
import time

import numpy as np
from osgeo import gdal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qgisenv  # noqa: E402

sys.path.insert(0, os.path.join(qgisenv.ROOT, "tests"))
import _pkg  # noqa: E402,F401  (the checkout as package "skyshade")
from skyshade.algorithms.styling import stretch_for  # noqa: E402

ROOT = qgisenv.ROOT
DEMS = ["data/bigtujunga_srtm1_utm11n_30m.tif", "data/delft_ahn3_dsm_1m.tif"]
SETUP_ALGORITHMS = {"skyshade:installnumba"}

gdal.UseExceptions()
gdal.SetConfigOption("GDAL_PAM_ENABLED", "NO")  # no .aux.xml beside the previews


def skyshade_algorithms(env):
    """[(id, display name)] of every registered skyshade algorithm."""
    out = qgisenv.run_qgis_process(["list"], env, check=True).stdout
    algs = []
    for line in out.splitlines():
        m = re.match(r"^\s+(skyshade:\S+)\s+(.*\S)\s*$", line)
        if m:
            algs.append((m.group(1), m.group(2)))
    return algs


def algorithm_arguments(alg_id, env):
    """{name: argument type} from ``qgis_process help`` (the Arguments section)."""
    out = qgisenv.run_qgis_process(["help", alg_id], env, check=True).stdout
    args, section, current = {}, None, None
    for line in out.splitlines():
        if line.startswith("----"):
            continue
        if line and not line[0].isspace() and not re.match(r"^[A-Z0-9_]+: ", line):
            section = line.strip()
            continue
        if section == "Arguments":
            m = re.match(r"^([A-Z0-9_]+): ", line)
            if m:
                current = m.group(1)
                args[current] = ""
            else:
                t = re.match(r"^\s+Argument type:\s*(\S+)", line)
                if t and current:
                    args[current] = t.group(1)
    return args


def main_output(args):
    if "OUTPUT" in args:
        return "OUTPUT"
    dests = [k for k, v in args.items() if v == "rasterDestination"]
    if dests:
        return dests[0]
    return "OUTPUT_HTML" if "OUTPUT_HTML" in args else None


def demo_sites(dem_path, path):
    """A GeoJSON point layer of three sites of the DEM, in its CRS: the centre and the points
    halfway from it to the north-west and south-east corners."""
    from osgeo import ogr, osr
    ds = gdal.Open(dem_path)
    x0, dx, _, y0, _, dy = ds.GetGeoTransform()
    w, h = ds.RasterXSize * dx, ds.RasterYSize * dy
    srs = osr.SpatialReference()
    srs.ImportFromWkt(ds.GetProjection())
    if os.path.exists(path):
        os.remove(path)
    out = ogr.GetDriverByName("GeoJSON").CreateDataSource(path)
    layer = out.CreateLayer("sites", srs, ogr.wkbPoint)
    layer.CreateField(ogr.FieldDefn("name", ogr.OFTString))
    for name, fx, fy in (("centre", 0.5, 0.5), ("north-west", 0.25, 0.25),
                         ("south-east", 0.75, 0.75)):
        f = ogr.Feature(layer.GetLayerDefn())
        f.SetField("name", name)
        point = ogr.Geometry(ogr.wkbPoint)
        point.AddPoint_2D(x0 + fx * w, y0 + fy * h)
        f.SetGeometry(point)
        layer.CreateFeature(f)
    out = None
    return path


def png_preview(tif, png, stretch=None, lo_pct=1.0, hi_pct=99.0):
    """8-bit gray + alpha PNG of band 1: ``stretch`` = (value drawn black-or-white first,
    value at the other end, "black-to-white" or "white-to-black"), as QGIS draws the layer
    styled by algorithms/styling.py; None stretches the lo_pct..hi_pct percentiles. Nodata
    is transparent (alpha 0), as in QGIS, not black."""
    ds = gdal.Open(tif)
    band = ds.GetRasterBand(1)
    a = band.ReadAsArray().astype(np.float64)
    nd = band.GetNoDataValue()
    ok = np.isfinite(a) if nd is None else np.isfinite(a) & (a != nd)
    if not ok.any():
        raise RuntimeError(f"{tif} holds only nodata")
    if stretch is None:
        lo, hi = np.percentile(a[ok], [lo_pct, hi_pct])
        reverse = False
    else:
        lo, hi, gradient = stretch
        reverse = gradient == "white-to-black"
    if not hi > lo:
        hi = lo + 1e-9
    t = np.clip((a[ok] - lo) / (hi - lo), 0, 1)
    gray = np.zeros(a.shape, np.uint8)
    gray[ok] = np.round(255 * (1 - t if reverse else t)).astype(np.uint8)
    alpha = np.where(ok, 255, 0).astype(np.uint8)
    mem = gdal.GetDriverByName("MEM").Create("", a.shape[1], a.shape[0], 2, gdal.GDT_Byte)
    mem.GetRasterBand(1).WriteArray(gray)
    mem.GetRasterBand(2).WriteArray(alpha)
    mem.GetRasterBand(2).SetColorInterpretation(gdal.GCI_AlphaBand)
    gdal.GetDriverByName("PNG").CreateCopy(png, mem)
    return png


def previews(tif, algorithm, out_stem, param="OUTPUT"):
    """The QGIS-like preview (out_stem.png) and the contrast stretch (out_stem_contrast.png)."""
    return [png_preview(tif, out_stem + ".png", stretch_for(algorithm, param)),
            png_preview(tif, out_stem + "_contrast.png")]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "demo"))
    parser.add_argument("dems", nargs="*", default=DEMS)
    opts = parser.parse_args(argv)
    os.makedirs(opts.out, exist_ok=True)
    env = qgisenv.project_env()
    algs = skyshade_algorithms(env)
    if not algs:
        print("no skyshade algorithm is registered (is the plugin enabled?)", file=sys.stderr)
        return 1
    print("SkyShade algorithms: " + ", ".join(f"{i} ({n})" for i, n in algs))
    failures, written = [], []
    for alg_id, _name in algs:
        if alg_id in SETUP_ALGORITHMS:
            continue  # takes no DEM (installs Numba)
        args = algorithm_arguments(alg_id, env)
        out_name = main_output(args)
        if "INPUT" not in args or out_name is None:
            failures.append(f"{alg_id}: no INPUT or raster/HTML output parameter ({sorted(args)})")
            continue
        short = alg_id.split(":", 1)[1]
        report = out_name == "OUTPUT_HTML"
        # a report (the settings report) times many settings: once, on the first DEM
        for dem in opts.dems[:1] if report else opts.dems:
            dem_path = os.path.join(ROOT, dem) if not os.path.isabs(dem) else dem
            stem = os.path.splitext(os.path.basename(dem_path))[0]
            sites = "POINTS" in args
            ext = "html" if report else "csv" if sites else "tif"
            tif = os.path.join(opts.out, f"{stem}_{short}.{ext}")
            cmd = ["run", alg_id, f"--INPUT={dem_path}", f"--{out_name}={tif}"]
            if sites:  # a table at points: the DEM's sites, and the polar plots beside it
                points = demo_sites(dem_path, os.path.join(opts.out, f"{stem}_sites.geojson"))
                cmd += [f"--POINTS={points}",
                        f"--OUTPUT_HTML={os.path.join(opts.out, f'{stem}_{short}.html')}"]
            if "BAND" in args:
                cmd.insert(3, "--BAND=1")  # 3.22's qgis_process does not apply the band default
            t0 = time.perf_counter()
            proc = qgisenv.run_qgis_process(cmd, env)
            dt = time.perf_counter() - t0
            if proc.returncode != 0 or not os.path.exists(tif):
                failures.append(f"{alg_id} on {dem}: exit {proc.returncode}\n"
                                f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
                continue
            written.append(tif)
            if sites:
                written.append(os.path.join(opts.out, f"{stem}_{short}.html"))
            elif not report:
                written += previews(tif, short, os.path.join(opts.out, f"{stem}_{short}"),
                                    out_name)
            print(f"{alg_id:28s} {os.path.basename(dem_path):36s} {dt:6.1f} s")
    print("\nWritten:")
    for path in written:
        print("  " + os.path.relpath(path, os.getcwd()))
    if failures:
        print("\nFAILED:\n" + "\n".join(failures), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
