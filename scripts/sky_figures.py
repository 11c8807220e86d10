"""The skies of issue 17 in pictures: the paper's Figure 3 idea and a coloured sky (method §2).

Kennelly & Stewart's Figure 3 lights a scene with a cos^n spot: the larger n, the narrower the
spot and the sharper its shadows, which a point source draws as hard edges.  On a 500 x 500
crop of Big Tujunga (SRTM 30 m, rows 70-569, columns 350-849, heights as they are) this script
renders, with the plugin's core (what skyshade:horizon and skyshade:pointshade run, 48 sectors,
refined across the spots):

(a) the uniform sky; (b) to (d) a cos^n spot at azimuth 315, altitude 15 deg for n = 10, 50, 400
(SKY 'spot:315,15,N'); (e) the point source of the same direction with its cast shadows black
(the sharp point shadow); (f) a coloured sky, 'overcast:0.3;spot:315,30,50,1,rgb=1/0.85/0.6;
spot:135,35,20,0.6,rgb=0.55/0.7/1' (warm light from the north-west, cool from the south-east),
written as red, green, blue.

Grey panels: 2-98 % stretch of each panel; the coloured one: one 2-98 % stretch over its three
bands, so that colour shows as the sky made it.  Writes help/images/sky_spots_bigtujunga.png, the
captioned sheet, in 256 colours (about 0.5 MB).
Run by `make bench` (with the paper's figures) or alone: ``python scripts/sky_figures.py``.
"""
import io
import os
import sys
import time

import numpy as np
from osgeo import gdal

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401

from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import sky_radiance  # noqa: E402
from skyshade.core.hillshade.multihillshade import pointshade_tile  # noqa: E402
from skyshade.core.sky.sky_tables import sweep_tables  # noqa: E402

gdal.UseExceptions()  # a program: it sets GDAL's error mode itself

IMAGES = os.path.join(ROOT, "help", "images")
DEM = os.path.join(ROOT, "data", "bigtujunga_srtm1_utm11n_30m.tif")
WINDOW = (350, 70, 500, 500)        # col0, row0, cols, rows
AZ, ALT = 315.0, 15.0
COLOUR = "overcast:0.3;spot:315,30,50,1,rgb=1/0.85/0.6;spot:135,35,20,0.6,rgb=0.55/0.7/1"
PANELS = [("(a) uniform sky", "uniform"),
          ("(b) cos^10 spot", f"spot:{AZ:g},{ALT:g},10"),
          ("(c) cos^50 spot", f"spot:{AZ:g},{ALT:g},50"),
          ("(d) cos^400 spot", f"spot:{AZ:g},{ALT:g},400"),
          ("(e) point source, cast shadows", None),
          ("(f) coloured sky", COLOUR)]


def read_crop():
    ds = gdal.Open(DEM)
    c0, r0, nc, nr = WINDOW
    band = ds.GetRasterBand(1)
    z = band.ReadAsArray(c0, r0, nc, nr).astype(np.float64)
    z[z == band.GetNoDataValue()] = np.nan
    gt = ds.GetGeoTransform()
    return z, GridGeometry.projected(nr, gt[1], -gt[5])


def render(z, g, spec):
    """(image, seconds): V (bands, rows, cols) of ``spec``, or the point source's shade."""
    t = time.perf_counter()
    if spec is None:
        G, _ = pointshade_tile(z, g, np.radians(AZ), np.radians(ALT), 1.0)
        img = G[None]
    else:
        V, _ = sky_radiance(z, g, 48, sky=sweep_tables(spec, 48))
        img = V.reshape((-1,) + z.shape)
    return img, time.perf_counter() - t


def to_unit(img):
    lo, hi = np.nanpercentile(img, [2, 98])
    return np.clip((img - lo) / max(hi - lo, 1e-9), 0.0, 1.0)


def main():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    z, g = read_crop()
    fig, axes = plt.subplots(2, 3, figsize=(12, 8.6))
    for ax, (title, spec) in zip(axes.ravel(), PANELS):
        img, sec = render(z, g, spec)
        unit = to_unit(img)
        if unit.shape[0] == 3:
            ax.imshow(np.moveaxis(unit, 0, -1), interpolation="bilinear")
        else:
            ax.imshow(unit[0], cmap="gray", vmin=0, vmax=1, interpolation="bilinear")
        ax.set_title(title, fontsize=11)
        ax.set_axis_off()
        print(f"{title}: {sec:.1f} s")
    fig.suptitle(f"Big Tujunga (SRTM 30 m, 500 x 500): spots at azimuth {AZ:g}, altitude "
                 f"{ALT:g} deg; the larger n, the sharper the shadows, the point source's hard",
                 fontsize=11)
    fig.tight_layout()
    os.makedirs(IMAGES, exist_ok=True)
    sheet = os.path.join(IMAGES, "sky_spots_bigtujunga.png")
    buf = io.BytesIO()
    fig.savefig(buf, dpi=80)
    # an adaptive 256-colour palette: half the size of the full-colour sheet, no visible loss
    from PIL import Image
    Image.open(buf).convert("RGB").quantize(256).save(sheet, optimize=True)
    print("wrote", sheet)


if __name__ == "__main__":
    main()
