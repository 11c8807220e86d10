"""The three "sky-view factors" side by side (help/horizon.html, method.html §2.2): their
values on an open plain, an open 30 deg plane, the floor centre of a long street canyon
H/W = 1, and the mean over the shipped Delft lidar DSM, each as the closed form (a dense
quadrature of the analytic horizon, 200,000 azimuths) and as skyshade:horizon's core gives
it at its defaults (48 sectors).  Writes the table between the page's
``<!--sky-view-table-->`` markers; tests/test_sky_view_cosine.py checks that the page shows
what this measures.

    python3 scripts/sky_view_table.py          # rewrite the table in help/horizon.html
    python3 scripts/sky_view_table.py --check  # exit 1 if the page is out of date
"""
import math
import os
import re
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAGE = os.path.join(ROOT, "help", "horizon.html")
START, END = "<!--sky-view-table-->", "<!--/sky-view-table-->"
SLOPE = 30.0
FINE = 200000


def _package():
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    import _pkg  # noqa: F401  (the checkout as package skyshade)


def closed_forms():
    """{scene: (F, Psi, V)} by dense quadrature of the analytic horizons."""
    phi = (np.arange(FINE) + 0.5) * 2 * math.pi / FINE
    k = math.tan(math.radians(SLOPE))
    plane = np.maximum(np.arctan(k * np.cos(phi)), 0.0)          # uphill half sees the plane
    a = 2.0 * 1.0                                                 # 2H/W, H/W = 1
    canyon = np.arctan(a * np.abs(np.cos(phi)))                   # walls across azimuth 0
    out = {"plain": (1.0, 1.0, 1.0)}
    delta = math.radians(SLOPE)
    # V of the tilted plane under its open sky: (1 + cos delta)/2 (method §1)
    out["plane"] = (1 - np.mean(np.sin(plane)), np.mean(np.cos(plane) ** 2),
                    0.5 * (1 + math.cos(delta)))
    psi = np.mean(np.cos(canyon) ** 2)
    out["canyon"] = (1 - np.mean(np.sin(canyon)), psi, psi)      # a level floor: V = Psi
    out["oke"] = math.cos(math.atan(a))
    return out


def _core(z, g):
    from skyshade.core.horizon.horizons import sky_radiance
    from skyshade.core.sky.sky_view import CosineSkyViewSums
    sums = CosineSkyViewSums(z.shape)
    V, F = sky_radiance(z, g, horizon_sink=lambda i, H: sums.add(H))
    psi = sums.value()
    psi[np.isnan(z)] = np.nan
    return F, psi, V


def swept():
    """{scene: (F, Psi, V)} from the core at 48 sectors on rasters of the scenes."""
    _package()
    from skyshade.core.geometry import GridGeometry
    g = GridGeometry.projected(61, 1.0, 1.0)
    out = {"plain": tuple(float(a[30, 30]) for a in _core(np.zeros((61, 61)), g))}
    x = np.arange(61, dtype=np.float64)
    z = np.tile(x * math.tan(math.radians(SLOPE)), (61, 1))     # rising to the east
    out["plane"] = tuple(float(a[30, 30]) for a in _core(z, g))
    # 9 floor cells between one-cell ramps: W = 10 m on the grid-line surface, H = 10 m;
    # long enough that every sector centre meets a wall inside the raster
    prof = np.concatenate([np.full(6, 10.0), np.zeros(9), np.full(6, 10.0)])
    rows = 801
    z = np.tile(prof, (rows, 1))
    out["canyon"] = tuple(float(a[rows // 2, 10]) for a in
                          _core(z, GridGeometry.projected(rows, 1.0, 1.0)))
    from osgeo import gdal
    gdal.UseExceptions()
    ds = gdal.Open(os.path.join(ROOT, "data", "delft_ahn3_dsm_1m.tif"))
    b = ds.GetRasterBand(1)
    z = b.ReadAsArray().astype(np.float64)
    z[z == b.GetNoDataValue()] = np.nan
    gt = ds.GetGeoTransform()
    out["delft"] = tuple(float(np.nanmean(a)) for a in
                         _core(z, GridGeometry.projected(z.shape[0], gt[1], gt[5])))
    return out


def measure():
    return dict(closed=closed_forms(), swept=swept())


ROWS = [
    ("F", "Visible-sky fraction (<code>SKY_VIEW</code>)",
     "1 &minus; (1/2&pi;) &int; sin(max(&Theta;, 0)) d&phi;",
     "RVT, GRASS r.skyview, lidar visualisation and archaeology (Zak&scaron;ek et al. 2011)"),
    ("Psi", "Cosine-weighted sky-view factor, horizontal surface (<code>SKY_VIEW_COSINE</code>)",
     "(1/2&pi;) &int; cos&sup2;(max(&Theta;, 0)) d&phi;",
     "UMEP, SOLWEIG, urban climate (Oke's canyon formula): the diffuse light and the longwave "
     "exchange of a level receiver"),
    ("V", "Diffuse sky shade of the tilted surface (<code>OUTPUT</code>)",
     "(1/&pi;) &int;&int;<sub>visible</sub> cos &gamma; d&omega; (method &sect;2)",
     "the paper's rendering (Kennelly and Stewart), radiation models on slopes, SAGA's "
     "<i>Sky View Factor</i>"),
]


def render(m):
    c, s = m["closed"], m["swept"]
    idx = {"F": 0, "Psi": 1, "V": 2}

    def cell(scene, q):
        return f"{c[scene][idx[q]]:.4f} / {s[scene][idx[q]]:.4f}"
    lines = [START,
             "<table>",
             "  <tr><th>Quantity</th><th>Formula</th><th>Open plain</th>"
             f"<th>Open {SLOPE:g}&deg; plane</th><th>Street canyon H/W = 1, floor centre</th>"
             "<th>Delft lidar DSM, mean</th><th>Who uses it</th></tr>"]
    for q, name, formula, who in ROWS:
        lines.append(f"  <tr><td>{name}</td><td>{formula}</td><td>{cell('plain', q)}</td>"
                     f"<td>{cell('plane', q)}</td><td>{cell('canyon', q)}</td>"
                     f"<td>{s['delft'][idx[q]]:.4f}</td><td>{who}</td></tr>")
    lines += ["</table>",
              f"<p class=\"note\">Each cell: the closed form (a {FINE:,}-azimuth quadrature of "
              "the analytic horizon) / SkyShade's core at 48 sectors (the default), whole "
              "raster, on a raster of the scene (1 m cells; the canyon 9 floor cells between one-cell "
              "ramps, W = 10 m, H = 10 m, 801 rows long). Oke's closed form for the canyon "
              f"floor's centre, cos(atan(2H/W)) = {c['oke']:.4f}, is the cosine-weighted "
              "factor (and V, the floor being level); the visible-sky fraction there is "
              "1 &minus; (2/&pi;) atan(2H/W). Written by <code>scripts/sky_view_table.py</code>."
              "</p>",
              END]
    return "\n".join(lines)


def current(text):
    m = re.search(re.escape(START) + ".*?" + re.escape(END), text, re.S)
    return m.group(0) if m else None


def main(argv):
    table = render(measure())
    text = open(PAGE, encoding="utf-8").read()
    old = current(text)
    if old is None:
        print(f"{PAGE} has no {START} marker")
        return 1
    if "--check" in argv:
        if old != table:
            print("help/horizon.html's sky-view table is out of date: run "
                  "python3 scripts/sky_view_table.py")
            return 1
        return 0
    with open(PAGE, "w", encoding="utf-8") as f:
        f.write(text.replace(old, table))
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
