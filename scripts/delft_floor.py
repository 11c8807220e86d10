"""Where the horizon sweep's error floor on the Delft lidar comes from (method.html §4.8).

Usage:  python scripts/delft_floor.py [decompose] [closed] [table] [time] [outlier]

decompose  Delft 1 m DSM, the 300 cells of tests/test_reference_accuracy.py against
           the tests' independent reference (tests/reference.py, grid-line surface,
           1,440 azimuths): |dV| of the sweep with each of its approximations as
           shipped or removed -- the near field's length (8 or 64 columns, method §4.4:
           beyond it the lines a cell apart, blended, §4.5, answer), one ray or
           SUB_RAYS rays a sector (the azimuth quadrature, §2), and the exact horizons
           at the sectors' own rays (what is left is the quadrature alone).
closed     the closed-form canyon, pit and wall of tests/test_convergence.py: max
           |V - closed form| before (8 columns, one ray) and now, by sectors.
table      mean and p99 of |dV| against SECTORS (16 .. 384), Delft and Big Tujunga.
time       Big Tujunga at the defaults, the sweep as before and now, interleaved
           (process CPU seconds).
outlier    (also after decompose) the worst Delft cell at 48 sectors: the core's and the
           reference's Horn normals there, and V from the core's exact march.

Prints HTML table rows (pasted into help/method.html §4.8).
"""
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import _pkg  # noqa: E402,F401
import reference as ref  # noqa: E402
import synthetic as S  # noqa: E402
from test_reference_accuracy import load_dem, sample_cells, stats  # noqa: E402

from skyshade.core.horizon import horizons as HZ  # noqa: E402
from skyshade.core.horizon import refine as RF  # noqa: E402
from skyshade.core.horizon.direction import NEAR_COLUMNS  # noqa: E402

TRUTH_AZIMUTHS = 1440
SHIPPED = HZ.sweep_needs


def sweep_as(near, rays):
    """Make every HorizonSweep use ``near`` columns and ``rays`` rays a sector (None: as shipped)."""
    HZ.sweep_needs = SHIPPED if near is None else (lambda z, g, core=None: (near, rays))


def row(label, s):
    return (f"<tr><td>{label}</td><td>{s['mean']:.5f}</td><td>{s['p99']:.5f}</td>"
            f"<td>{s['max']:.4f}</td><td>{s['bias']:+.5f}</td></tr>")


def dem(name):
    z, g = load_dem(ROOT / "data" / name)
    rows, cols = sample_cells(z)
    truth, _ = ref.dense_radiance(z, g, rows, cols, n_az=TRUTH_AZIMUTHS, grid_lines_only=True)
    return z, g, rows, cols, truth


def decompose(sectors=(48, 192)):
    z, g, rows, cols, truth = dem("delft_ahn3_dsm_1m.tif")
    print(f"<!-- decompose: Delft, {len(rows)} cells, truth at {TRUTH_AZIMUTHS} azimuths -->")
    for ns in sectors:
        for near, rays, label in ((NEAR_COLUMNS, 1, f"{NEAR_COLUMNS} columns, 1 ray (before)"),
                                  (RF.WALL_NEAR_COLUMNS, 1, f"{RF.WALL_NEAR_COLUMNS} columns, 1 ray"),
                                  (NEAR_COLUMNS, RF.SUB_RAYS, f"{NEAR_COLUMNS} columns, "
                                   f"{RF.SUB_RAYS} rays"),
                                  (None, None, f"{RF.WALL_NEAR_COLUMNS} columns, {RF.SUB_RAYS} "
                                   "rays (now)")):
            sweep_as(near, rays)
            V, _ = HZ.sky_radiance(z, g, ns)
            print(row(f"{ns}: sweep, {label}", stats(V[rows, cols], truth)))
        sweep_as(None, None)
        for k in (1, RF.SUB_RAYS):
            Ve, _ = ref.dense_radiance(z, g, rows, cols, n_az=k * ns, grid_lines_only=True)
            print(row(f"{ns}: exact horizons, {k} ray{'s' if k > 1 else ''} (quadrature alone)",
                      stats(Ve, truth)))
    outlier(z, g, rows, cols, truth)


def outlier(z, g, rows, cols, truth, ns=48):
    """The worst cell: the core's Horn normal, the core's exact march and the sweep there."""
    from skyshade.core.horizon.exact_horizons import exact_radiance
    V, _ = HZ.sky_radiance(z, g, ns)
    i = int(np.argmax(np.abs(V[rows, cols] - truth)))
    r, c = int(rows[i]), int(cols[i])
    sw = HZ.HorizonSweep(z, g)
    p, q = ref.horn_gradient(z, g.dx_rows, g.dy)
    core = exact_radiance(z, g, [r], [c], TRUTH_AZIMUTHS)[0][0]
    print(f"<!-- worst cell at {ns}: row {r} col {c}; Horn q core {sw.Q[r, c]:.3f} reference "
          f"{q[r, c]:.3f}, p core {sw.P[r, c]:.4f} reference {p[r, c]:.4f}; V core exact "
          f"{core:.4f}, sweep {V[r, c]:.4f}, reference {truth[i]:.4f} -->")


CLOSED = {
    "canyon H/W=1": lambda: S.canyon(H=10.0, n_floor=9),
    "pit D/R=1/4": lambda: S.cylindrical_pit(),
    "wall 100 m": lambda: S.extruded_profile(np.r_[np.zeros(30), np.full(12, 100.0)], cell=1.0),
}


def closed(sectors=(16, 48, 128, 192)):
    print("<!-- closed: max |V - closed form| over each case's test points -->")
    for name, make in CLOSED.items():
        case = make()
        r, c, exp = (np.array(v) for v in zip(*case.points))
        cells = []
        for near, rays in ((NEAR_COLUMNS, 1), (None, None)):
            sweep_as(near, rays)
            cells.append([float(np.abs(HZ.sky_radiance(case.z, case.geometry, ns)[0][r, c]
                                       - exp).max()) for ns in sectors])
        sweep_as(None, None)
        wall = bool(RF.wall_cells(case.z, case.geometry).any())
        print(f"<tr><td>{name}{' (walls)' if wall else ''}</td>" + "".join(
            f"<td>{a:.1e} / {b:.1e}</td>" for a, b in zip(*cells)) + "</tr>")


def table(sectors=(16, 32, 48, 96, 192, 384)):
    print("<!-- table: mean / p99 of |dV| against SECTORS -->")
    for name in ("delft_ahn3_dsm_1m.tif", "bigtujunga_srtm1_utm11n_30m.tif"):
        z, g, rows, cols, truth = dem(name)
        out = []
        for ns in sectors:
            V, _ = HZ.sky_radiance(z, g, ns)
            s = stats(V[rows, cols], truth)
            out.append(f"<td>{s['mean']:.5f} / {s['p99']:.5f}</td>")
        print(f"<tr><td>{name.split('_')[0]}</td>" + "".join(out) + "</tr>")


def timing(repeats=3):
    import resource
    z, g = load_dem(ROOT / "data" / "bigtujunga_srtm1_utm11n_30m.tif")

    def cpu():
        u = resource.getrusage(resource.RUSAGE_SELF)
        return u.ru_utime + u.ru_stime

    HZ.sky_radiance(z, g)  # compiled and warm
    spent = {"before": [], "now": []}
    for _ in range(repeats):
        for label, near in (("before", NEAR_COLUMNS), ("now", None)):
            sweep_as(near, 1)
            c0, t0 = cpu(), time.perf_counter()
            HZ.sky_radiance(z, g)
            spent[label].append((cpu() - c0, time.perf_counter() - t0))
    sweep_as(None, None)
    for label, v in spent.items():
        print(f"<!-- time {label}: cpu " + ", ".join(f"{c:.2f}" for c, _ in v) + " s; wall "
              + ", ".join(f"{w:.2f}" for _, w in v) + " s -->")
    b = min(c for c, _ in spent["before"])
    n = min(c for c, _ in spent["now"])
    print(f"<!-- Big Tujunga at the defaults: now / before = {n / b:.3f} (least CPU time) -->")


if __name__ == "__main__":
    todo = sys.argv[1:] or ["decompose", "closed", "table", "time"]
    for what in todo:
        {"decompose": decompose, "closed": closed, "table": table, "time": timing,
         "outlier": lambda: outlier(*dem("delft_ahn3_dsm_1m.tif"))}[what]()
        sys.stdout.flush()
