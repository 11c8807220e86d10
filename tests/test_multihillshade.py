"""skyshade:multihillshade, the paper's GIS-based technique (section 3.1, method.html §7).

Figures measured here (QGIS 3.22, GDAL 3.6.2), asserted with margin below:
* open plain: 1 within GDAL's Byte quantisation for every Table 1 count;
* open 30 deg plane: error ~ 1/N (N * error 0.2 .. 0.6, as the exact sum in test_sky_weights);
* shadows off: the weighted sum of GDAL's own hillshades of the file, to rounding;
* shadows on, 529 sources vs skyshade:horizon at 64 sectors: rms 0.0033 on a 300 x 300 crop of
  Big Tujunga (asserted < 0.01; 0.0101 at 121 sources), rms 0.0054 on Delft lidar (asserted
  < 0.02; 0.0109 before the horizon core marched each cell's near field on its own ray);
* Colorado in degrees, 121 sources vs horizon at 32 sectors: rms 0.0047 (asserted < 0.01);
* deep pit (horizon 87 deg all round): only the zenith lights the floor, too bright by
  0.254 / 0.065 / 0.015 at 25 / 121 / 529 sources, under the bound 2 (1 - cos e) cos delta;
* plain beside a smooth ridge: shadow-edge steps of 10.3 grey levels at 25 sources, 1.0 at 529.
"""
import math

import numpy as np
import pytest
from osgeo import gdal
from qgis.core import QgsProcessingException, QgsProcessingFeedback

from mh_helpers import (
    BIG_TUJUNGA, COLORADO, DELFT, complete_windows, crop, gdal_hillshade_file, read, rms, run,
    write_tif)
from skyshade.core.hillshade.gdal_hillshade import DECODE, QUANTUM, TileHillshader, encode_expected
from skyshade.core.geometry import GridGeometry
from skyshade.core.horizon.horizons import HorizonSweep
from skyshade.core.sky.sky_weights import TABLE1_COUNTS, sky_samples_for_count

pytestmark = pytest.mark.usefixtures("skyshade_provider")


class LogFeedback(QgsProcessingFeedback):
    """Collects the log; cancels once progress passes ``cancel_at`` percent."""

    def __init__(self, cancel_at=None):
        super().__init__()
        self.lines = []
        self.cancel_at = cancel_at
        self.connect_progress = self.progressChanged.connect(self._progress)

    def _progress(self, value):
        if self.cancel_at is not None and value >= self.cancel_at:
            self.cancel()

    def pushInfo(self, info):  # noqa: N802
        self.lines.append(info)
        super().pushInfo(info)

    @property
    def text(self):
        return "\n".join(self.lines)


# -- GDAL's hillshade, in-process ------------------------------------------------------------


def measure_encoding(cos_values=None):
    """Hillshade an analytic plane per cos(gamma) and return (expected cos, GDAL bytes).

    A horizontal plane lit from altitude ``asin(c)`` has cos(gamma) = c exactly,
    which pins the encoding (to catch a GDAL change).
    """
    if cos_values is None:
        cos_values = np.linspace(0.0, 1.0, 101)
    z = np.zeros((5, 5))

    class _G:
        dx_rows = np.ones(5)
        dy = 1.0

    hs = TileHillshader(z, _G)
    got = []
    for c in cos_values:
        alt = math.degrees(math.asin(min(1.0, max(0.0, float(c)))))
        got.append(int(hs.shade_bytes(0.0, alt)[2, 2]))
    return np.asarray(cos_values, dtype=np.float64), np.asarray(got, dtype=np.uint8)


def test_gdal_hillshade_encoding_is_pinned():
    """GDAL 3.6: Byte = round(1 + 254 cos gamma), 1 where cos gamma <= 0, 0 = nodata.

    If this fails, GDAL changed its hillshade encoding: update gdal_hillshade.DECODE.
    """
    c, got = measure_encoding(np.linspace(0.0, 1.0, 1001))
    expected = encode_expected(c)
    x = 1.0 + 254.0 * c
    near_tie = np.abs(x - np.floor(x) - 0.5) < 1e-4  # float32 inside GDAL decides those
    assert np.array_equal(got[~near_tie], expected[~near_tie]), gdal.__version__
    assert np.all(np.abs(got[near_tie].astype(int) - expected[near_tie].astype(int)) <= 1)
    assert got[0] == 1 and got[-1] == 255
    assert np.abs(DECODE[got] - c).max() <= QUANTUM + 1e-9
    # a cell facing away from the light: 1; a nodata cell: 0
    z = np.array([[0, 0, 0], [0, 0, 0], [0, 0, np.nan]], dtype=float) + np.arange(3)[None, :] * 10.0

    class G:
        dx_rows = np.ones(3)
        dy = 1.0

    b = TileHillshader(z, G).shade_bytes(90.0, 10.0)  # light from the east, slope faces west
    assert b[1, 1] == 1 and b[2, 2] == 0
    assert DECODE[0] != DECODE[0] and DECODE[1] == 0.0 and DECODE[255] == 1.0


@pytest.mark.parametrize("geographic", [False, True])
def test_tile_hillshader_uses_the_cores_normals(geographic):
    """GDAL's complete 3x3 windows equal the core's Horn normals; edges/nodata take the core's."""
    rng = np.random.default_rng(1)
    z = np.cumsum(np.cumsum(rng.normal(size=(200, 60)), 0), 1) * 30 + 2000
    z[10:13, 20:22] = np.nan
    if geographic:
        g = GridGeometry.geographic(200, 60.0, 1 / 120, 1 / 120)
    else:
        g = GridGeometry.projected(200, 2.0, 3.0)
    sweep = HorizonSweep(z, g)
    P, Q = sweep.P, sweep.Q
    hs = TileHillshader(z, g, P, Q)
    assert (len(hs.bands) > 1) == geographic
    ok = np.isfinite(z)
    for az, alt in [(315, 45), (100, 20), (0, 90), (200, 5)]:
        b = hs.shade_bytes(az, alt)
        phi, th = math.radians(az), math.radians(alt)
        cg = (math.sin(th) - (P * math.sin(phi) + Q * math.cos(phi)) * math.cos(th)) \
            / np.sqrt(1 + P * P + Q * Q)
        d = b.astype(int) - encode_expected(np.where(ok, cg, 0.0)).astype(int)
        assert np.abs(d[ok]).max() <= 1
        # projected: identical but for float32 rounding; geographic: one row-band dx per
        # 0.5 % of cos(lat), still within one grey level
        assert np.mean(d[ok] != 0) < (0.08 if geographic else 0.002)
        assert np.all(b[~ok] == 0)


# -- closed forms ------------------------------------------------------------------------------


def test_open_plain_is_one_for_every_count(tmp_path):
    path = write_tif(tmp_path / "plain.tif", np.full((12, 14), 250.0), dx=10.0)
    for n in TABLE1_COUNTS:
        s = sky_samples_for_count(n)
        V = run("multihillshade", tmp_path / f"p{n}.tif", INPUT=path, SAMPLES=n)
        # each source's Byte rounding is at most 1/508; normalised by sum w sin(theta)
        bound = QUANTUM / s.plain_response()
        assert np.all(np.isfinite(V))
        assert np.abs(V - 1.0).max() <= bound + 1e-6, (n, np.abs(V - 1).max(), bound)


def test_open_tilted_plane_converges_as_one_over_n(tmp_path):
    delta = math.radians(30.0)
    aspect = math.radians(20.0)
    rows, cols, dx = 16, 16, 10.0
    yy, xx = np.mgrid[0:rows, 0:cols]
    # downslope towards the aspect azimuth
    z = -math.tan(delta) * (xx * dx * math.sin(aspect) - yy * dx * math.cos(aspect))
    path = write_tif(tmp_path / "plane.tif", z + 500.0, dx=dx)
    exact = (1 + math.cos(delta)) / 2
    print("\n N    V - (1 + cos 30)/2   N * |error|")
    errs = {}
    for n in TABLE1_COUNTS:
        V = run("multihillshade", tmp_path / f"t{n}.tif", INPUT=path, SAMPLES=n)
        errs[n] = float(np.mean(V) - exact)
        assert np.ptp(V) < 2e-4  # the same at every cell, edges included (a rare byte flips)
        print(f"{n:4d}  {errs[n]:+.5f}            {abs(errs[n]) * n:.2f}")
    for n, e in errs.items():
        s = sky_samples_for_count(n)
        # discretisation (~0.65 / N, test_sky_weights) plus Byte rounding
        assert abs(e) <= 0.65 / n + QUANTUM / s.plain_response(), (n, e)
    assert abs(errs[529]) < abs(errs[25]) / 8


# -- against GDAL and against skyshade:horizon -----------------------------------------------


@pytest.mark.parametrize("source, window", [(BIG_TUJUNGA, (300, 200, 100, 90)),
                                            (DELFT, None)])
def test_without_shadows_it_is_the_weighted_sum_of_gdal_hillshades(tmp_path, source, window):
    path = crop(source, tmp_path / "dem.tif", *window) if window else str(source)
    z = read(path)
    for n in (25, 121):
        s = sky_samples_for_count(n)
        V = run("multihillshade", tmp_path / f"mh{n}.tif", INPUT=path, SAMPLES=n, SHADOWS=False)
        acc = s.zenith_weight * gdal_hillshade_file(path, 0.0, 90.0)
        for th, w in zip(s.ring_inclinations, s.ring_weights):
            for phi in s.azimuths:
                acc += w * gdal_hillshade_file(path, math.degrees(phi), math.degrees(th))
        # the algorithm clips GDAL's Byte rounding above 1 (no V exceeds an open plain)
        ref = np.minimum(acc / s.plain_response(), 1.0)
        ok = complete_windows(z)  # GDAL's own rule at edges/nodata differs by design
        d = (V - ref)[ok]
        print(f"\n{source.name} N={n}: max |V - sum of GDAL hillshades| = {np.abs(d).max():.2e}")
        # float32 rounding flips a rare byte (GDAL 3.13: one cell of the zenith source, the
        # heaviest): each flip moves V by at most one byte of its source's weight
        one_byte = max(s.zenith_weight, max(s.ring_weights)) / 254.0 / s.plain_response()
        assert np.abs(d).max() <= one_byte * 1.01
        assert np.count_nonzero(np.abs(d) > 1e-6) <= max(3, d.size // 200)  # rare: <= 0.5 %
        assert np.all(np.isnan(V[~np.isfinite(z)]))


def _horizon(tmp_path, path, sectors=64):
    return run("horizon", tmp_path / f"horizon{sectors}.tif", INPUT=path, SECTORS=sectors)


@pytest.mark.slow
def test_shadowed_529_matches_horizon_technique_big_tujunga(tmp_path):
    path = crop(BIG_TUJUNGA, tmp_path / "bt300.tif", 400, 150, 300, 300)
    Vh = _horizon(tmp_path, path)
    fb = LogFeedback()
    import processing
    res = processing.run("skyshade:multihillshade",
                         {"INPUT": path, "BAND": 1, "SAMPLES": 529,
                          "OUTPUT": str(tmp_path / "mh529.tif")}, feedback=fb)
    V = read(res["OUTPUT"])
    err = rms(V - Vh)
    print(f"\nBig Tujunga 300x300: rms(multihillshade 529 - horizon 64) = {err:.4f}, "
          f"mean {np.nanmean(V - Vh):+.4f}")
    assert err < 0.01  # measured 0.0033
    # the log names the sources and the time shares
    assert "529 point sources" in fb.text
    assert "gdal" in fb.text and "shadows" in fb.text and "accumulate" in fb.text
    V121 = run("multihillshade", tmp_path / "mh121.tif", INPUT=path, SAMPLES=121)
    err121 = rms(V121 - Vh)
    print(f"  121 sources: rms {err121:.4f}")
    assert err < err121 < 0.02


@pytest.mark.slow
def test_shadowed_529_matches_horizon_technique_delft_lidar(tmp_path):
    Vh = _horizon(tmp_path, str(DELFT))
    V = run("multihillshade", tmp_path / "mh529.tif", INPUT=str(DELFT), SAMPLES=529)
    err = rms(V - Vh)
    print(f"\nDelft lidar: rms(multihillshade 529 - horizon 64) = {err:.4f}")
    assert err < 0.02  # measured 0.0054
    assert np.array_equal(np.isnan(V), np.isnan(Vh))


def test_geographic_raster_uses_metric_cells(tmp_path):
    """Colorado in degrees (cos(lat) 0.77..0.82): multi-hillshade agrees with the horizon one."""
    path = crop(COLORADO, tmp_path / "co.tif", 200, 0, 120, 160)
    Vh = _horizon(tmp_path, path, 32)
    V = run("multihillshade", tmp_path / "mh.tif", INPUT=path, SAMPLES=121)
    err = rms(V - Vh)
    print(f"\nColorado (degrees) 120x160: rms(multihillshade 121 - horizon 32) = {err:.4f}")
    assert err < 0.01


# -- known limits, measured ---------------------------------------------------------------------


def test_zenith_blind_spot_in_a_deep_pit(tmp_path):
    """Horizons above 90 deg - e all round: only the never-shadowed zenith lights the floor.

    Too bright by (1 - cos e) / sum(w sin theta) - V, under 2 (1 - cos e) cos delta
    (measured 0.254, 0.065, 0.015 at 25, 121, 529 sources).
    """
    n, c = 41, 20
    yy, xx = np.mgrid[0:n, 0:n]
    z = np.where(np.hypot(yy - c, xx - c) <= 4.0, -100.0, 0.0) + 100.0
    path = write_tif(tmp_path / "pit.tif", z, dx=1.0)
    Vh = _horizon(tmp_path, path)
    print("\n N    floor V   horizon V   excess   2(1-cos e)")
    for count in (25, 121, 529):
        s = sky_samples_for_count(count)
        V = run("multihillshade", tmp_path / f"pit{count}.tif", INPUT=path, SAMPLES=count)
        e = s.spacing
        excess = V[c, c] - Vh[c, c]
        print(f"{count:4d}  {V[c, c]:.4f}    {Vh[c, c]:.4f}     {excess:.4f}   "
              f"{2 * (1 - math.cos(e)):.4f}")
        assert abs(V[c, c] - s.zenith_weight / s.plain_response()) < 2 * QUANTUM
        assert 0.8 * 2 * (1 - math.cos(e)) < excess <= 2 * (1 - math.cos(e))


def test_shadow_banding_25_vs_529_on_a_smooth_plain(tmp_path):
    """Each source's shadow edge is a step of about pi/(2N): measured 10.3 grey levels at 25
    sources, 1.0 at 529, on the plain north of a smooth ridge (residual against the horizon
    technique, whose profile is smooth)."""
    rows, cols, dx = 160, 300, 10.0
    yy = np.mgrid[0:rows, 0:cols][0] * dx
    z = 150.0 * np.exp(-((yy - 1200.0) / 150.0) ** 2) + 100.0
    path = write_tif(tmp_path / "ridge.tif", z, dx=dx)
    Vh = _horizon(tmp_path, path, 128)
    prof = (slice(2, 100), cols // 2)
    steps = {}
    for count in (25, 529):
        V = run("multihillshade", tmp_path / f"r{count}.tif", INPUT=path, SAMPLES=count)
        steps[count] = float(np.abs(np.diff((V - Vh)[prof])).max()) * 255
    print(f"\nlargest shadow step on the plain: {steps[25]:.1f} grey levels at 25 sources, "
          f"{steps[529]:.1f} at 529 (255 pi/2N: {255 * math.pi / 50:.0f} and "
          f"{255 * math.pi / 1058:.1f})")
    assert steps[25] > 7.0
    assert steps[529] < 1.6
    assert steps[25] > 5 * steps[529]


# -- the point-shadow combination, tiles, parameters, cancel -----------------------------------


def test_point_shadow_weight_darkens_exactly_the_cast_shadows(tmp_path):
    path = crop(BIG_TUJUNGA, tmp_path / "bt.tif", 300, 200, 80, 70)
    V0 = run("multihillshade", tmp_path / "v0.tif", INPUT=path, SAMPLES=49)
    V1 = run("multihillshade", tmp_path / "v1.tif", INPUT=path, SAMPLES=49, SHADOW_WEIGHT=0.2,
             SHADOW_AZIMUTH=45.0, SHADOW_ALTITUDE=30.0)
    P1 = run("pointshade", tmp_path / "p1.tif", INPUT=path, AZIMUTH=45.0, ALTITUDE=30.0,
             SHADOW_DARKENING=1.0)
    P0 = run("pointshade", tmp_path / "p0.tif", INPUT=path, AZIMUTH=45.0, ALTITUDE=30.0,
             SHADOW_DARKENING=0.0)
    shadow = (P0 > 0) & (P1 == 0)
    lit = (P0 > 0) & (P1 == P0)
    assert shadow.sum() > 100 and lit.sum() > 100
    ratio = V1 / V0
    assert np.allclose(ratio[shadow], 0.8, atol=1e-6)   # (4 V + V S) / 5 with S = 0
    assert np.allclose(ratio[lit], 1.0, atol=1e-6)      # lit cells unaffected


def test_tiles_equal_one_tile(tmp_path):
    path = crop(BIG_TUJUNGA, tmp_path / "bt.tif", 200, 100, 150, 130)
    params = dict(INPUT=path, SAMPLES=49, RADIUS=600.0, SHADOW_WEIGHT=0.2)
    V1 = run("multihillshade", tmp_path / "one.tif", TILE_SIZE=0, **params)
    V4 = run("multihillshade", tmp_path / "tiles.tif", TILE_SIZE=48, **params)
    assert np.abs(V1 - V4).max() < 1e-6


def test_automatic_radius_is_exact(tmp_path):
    """relief / tan(lowest ring): nothing farther can shadow any source.  Against a search
    as far as any two cells of the raster lie apart, by the same method (both radii span
    fewer columns than DIRECT_MARCH_COLUMNS: the direct march, method §4.9; a radius past
    the diagonal would be the unlimited line sweep, another approximation)."""
    path = crop(BIG_TUJUNGA, tmp_path / "bt.tif", 200, 100, 120, 100)
    ds = gdal.Open(str(path))
    cell = ds.GetGeoTransform()[1]
    diagonal = math.hypot(ds.RasterXSize - 1, ds.RasterYSize - 1) * cell
    ds = None
    Va = run("multihillshade", tmp_path / "auto.tif", INPUT=path, SAMPLES=25, TILE_SIZE=40)
    Vu = run("multihillshade", tmp_path / "unl.tif", INPUT=path, SAMPLES=25, TILE_SIZE=0,
             RADIUS=0.999 * diagonal)
    assert np.abs(Va - Vu).max() < 1e-6


def test_output_keeps_grid_and_nodata(tmp_path):
    V = run("multihillshade", tmp_path / "d.tif", INPUT=str(DELFT), SAMPLES=25)
    z = read(DELFT)
    assert V.shape == z.shape
    assert np.array_equal(np.isnan(V), np.isnan(z))
    src, out = gdal.Open(str(DELFT)), gdal.Open(str(tmp_path / "d.tif"))
    assert src.GetGeoTransform() == out.GetGeoTransform()
    assert out.GetRasterBand(1).DataType == gdal.GDT_Float32
    assert np.nanmax(V) <= 1.0 + 0.01 and np.nanmin(V) >= 0.0


@pytest.mark.parametrize("bad", [100, 120, 16, 1])
def test_uneven_sample_count_is_refused_listing_valid_counts(tmp_path, bad):
    import processing
    with pytest.raises(QgsProcessingException) as exc:
        processing.run("skyshade:multihillshade",
                       {"INPUT": str(DELFT), "BAND": 1, "SAMPLES": bad,
                        "OUTPUT": str(tmp_path / "x.tif")})
    msg = str(exc.value)
    assert "SAMPLES" in msg and "25, 49, 81, 121, 225, 529" in msg


def test_bad_shadow_weight_is_refused(tmp_path):
    import processing
    with pytest.raises(QgsProcessingException):
        processing.run("skyshade:multihillshade",
                       {"INPUT": str(DELFT), "BAND": 1, "SHADOW_WEIGHT": 0.5,
                        "SHADOW_ALTITUDE": 0.0, "OUTPUT": str(tmp_path / "x.tif")})


def test_cancel_between_sources(tmp_path):
    import processing
    fb = LogFeedback(cancel_at=20)
    with pytest.raises(QgsProcessingException) as exc:
        processing.run("skyshade:multihillshade",
                       {"INPUT": str(DELFT), "BAND": 1, "SAMPLES": 121,
                        "OUTPUT": str(tmp_path / "c.tif")}, feedback=fb)
    assert "ancel" in str(exc.value)
