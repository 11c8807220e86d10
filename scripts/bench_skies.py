"""`make bench`: the cost of each sky relative to the uniform V (issue 17, method §2).

On a 1000 x 1000 fractal DEM (30 m cells, unlimited radius) at the default 48 sectors, the
core's ``sky_radiance`` under each sky against the uniform sky, timed interleaved (uniform, sky,
uniform, sky, ...), best of ``repeats`` each.  The sky's tables are built once per run before
the tile loop (``sky_tables.sweep_tables``) and timed apart.  A spot narrower than half a sector
refines the sectors across it (more directions swept), so the table gives the sectors swept and
the cost per swept sector beside the total.

Standalone (``python scripts/bench_skies.py``) it prints the table and replaces the sky rows of
help/benchmarks.md; scripts/bench.py adds the same rows to the table it writes.
"""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "tests"))
import _pkg  # noqa: E402,F401
from skyshade.core.geometry import GridGeometry  # noqa: E402
from skyshade.core.horizon.horizons import sky_radiance  # noqa: E402
from skyshade.core.sky.sky_tables import sweep_tables  # noqa: E402
from synthetic import spectral_fractal as fractal  # noqa: E402

SKIES = ["overcast", "spot:315,45,10,1", "spot:315,45,50,1", "spot:315,45,400,1",
         "overcast:0.3;spot:315,45,50,1,rgb=1/0.9/0.7;spot:135,30,20,0.5,rgb=0.6/0.7/1"]
PREFIX = "sky cost, "
MD = os.path.join(ROOT, "help", "benchmarks.md")


def sky_costs(n=1000, sectors=48, repeats=3, log=print):
    """Rows ``(what, measured)``: each sky's time relative to the uniform V."""
    z = fractal(n, n, seed=1)
    g = GridGeometry.projected(n, 30.0, 30.0)
    for spec in SKIES:                         # compile / load the cache
        sky_radiance(z[:64, :64], g.rows(0, 64), 4, sky=spec)
    rows = []
    for spec in SKIES:
        t0 = time.perf_counter()
        tables = sweep_tables(spec, sectors)
        t_tab = time.perf_counter() - t0
        best_u = best_s = float("inf")
        for _ in range(repeats):
            t0 = time.perf_counter()
            sky_radiance(z, g, sectors)
            best_u = min(best_u, time.perf_counter() - t0)
            t0 = time.perf_counter()
            sky_radiance(z, g, sectors, sky=tables)
            best_s = min(best_s, time.perf_counter() - t0)
        swept = tables.n_sectors
        ratio = best_s / best_u
        per = ratio * sectors / swept
        rows.append((f"{PREFIX}{spec} ({tables.bands} band{'s' if tables.bands > 1 else ''}), "
                     f"{n} x {n}, {sectors} sectors",
                     f"{best_s:.2f} s vs uniform {best_u:.2f} s: {ratio:.2f}x "
                     f"({swept} sectors swept, {per:.2f}x per swept sector; tables "
                     f"{t_tab:.2f} s, {tables.n_angles} angles; target < 1.3x; load average "
                     f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)"))
        log(f"{rows[-1][0]}  {rows[-1][1]}")
    return rows


def update_markdown(rows, path=MD):
    """Replace the sky rows of help/benchmarks.md's table (append them where there are none)."""
    with open(path, encoding="utf-8") as f:
        lines = [ln for ln in f.read().splitlines() if not ln.startswith(f"| {PREFIX}")]
    lines += [f"| {name} | {value} |" for name, value in rows]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    print(os.popen("uptime").read().strip())
    update_markdown(sky_costs())
