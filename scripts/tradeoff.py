"""`make bench`: wall time against error, SkyShade and the tools a QGIS user would pick instead.

One run (:func:`run_tradeoff`) times and scores, on the same two rasters:

* ``skyshade:horizon`` through its core (:func:`core.horizon.horizons.sky_radiance`, in-process, after
  the Numba kernels are compiled) over SECTORS 4..256, the three SECTOR_VALUE choices and a few
  fixed RADIUS values, with the plugin's default planning (automatic radius, earth curvature
  when the plugin would model it);
* ``skyshade:multihillshade`` through its tile loop (:func:`core.hillshade.multihillshade.multihillshade_tile`)
  over SAMPLES 25..529, with and without cast shadows;
* the peers: RVT's sky-view factor (PyPI ``rvt-py``, in-process), SAGA's *Sky View Factor*
  (``saga_cmd ta_lighting 3``), GRASS ``r.horizon`` (inside a GRASS session, sky-view factor
  from its horizon angles) and GDAL's multidirectional hillshade (in-process
  ``gdal.DEMProcessing``).  A peer that is not installed is skipped with a message.

Error is measured at a few hundred sampled cells against tests/reference.py's dense reference
(720 azimuths, exact horizons out to the edge of the same raster): V for V-type outputs (ours,
SAGA's "Sky View Factor", which is slope-aware: the same integral as V), the plain sky-view
factor 1 - mean sin(horizon) for RVT, GRASS and our SKY_VIEW output.  Cells are sampled away
from the raster edges (a margin as wide as the largest peer search radius), so that edge rules
(RVT mirrors the raster, the others see open sky) do not enter the comparison.

Writes help/tradeoff.csv, help/images/tradeoff.png and help/tradeoff.md, and the README's
"Accuracy and speed" block between ``<!-- tradeoff:begin -->`` and ``<!-- tradeoff:end -->``.
Run alone: ``NUMBA_CACHE_DIR=build/numba-cache .venv/bin/python scripts/tradeoff.py``.

The parts: :mod:`tradeoff_scoring` (rasters, sampled cells, reference, timing, CSV rows),
:mod:`tradeoff_skyshade` (our runs), :mod:`tradeoff_peers` (the peers' runs),
:mod:`tradeoff_compare` (Pareto fronts, ratios, verdicts), :mod:`tradeoff_chart` (the PNG),
:mod:`tradeoff_pages` (markdown, README and help blocks); this module runs them.
"""
import argparse
import json
import os
import shutil
import sys
import time

import tradeoff_scoring  # noqa: F401  (sys.path: scripts/, tests/, the checkout as 'skyshade')
from tradeoff_chart import plot, save_compact  # noqa: F401  (paper_figures)
from tradeoff_compare import (  # noqa: F401  (tests/test_tradeoff.py)
    add_ratios, mark_pareto, peer_comparisons, ratio_lines, verdict_lines)
from tradeoff_pages import (  # noqa: F401  (tests/test_tradeoff.py, paper_figures)
    FIG_BEGIN, FIG_END, dedupe_status, existing_figures_section, md_table_html, meta_from_markdown,
    notes_for_chart, readme_block, set_html_block, table_md, update_help_html, update_readme,
    write_markdown)
from tradeoff_peers import ensure_peers, gdal_rows, grass_rows, rvt_rows, saga_rows
from tradeoff_scoring import (  # noqa: F401  (paper_figures)
    DELFT, DEMS, HELP, META_JSON, MH_COUNTS, N_AZ_REF, ROOT, WORK, Reference, grid_lines_kw,
    load, read_band, read_csv, sample_cells, write_csv)
from tradeoff_skyshade import DEFAULT_SECTORS, horizon_rows, multihillshade_rows  # noqa: F401


def machine_description():
    try:
        cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo")
                    if ln.startswith("model name")), "?")
    except OSError:
        cpu = "?"
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    import numba
    return (f"{os.cpu_count()} cores ({cpu}), Numba {numba.__version__} with "
            f"{numba.get_num_threads()} threads, load average {load:.1f} at the start")


def run_tradeoff(out_dir=HELP, peers=True, install=True, log=print, update_readme_block=True,
                 figures_md=None, update_html=True):
    """Time and score every method on both rasters; write the CSV, chart and markdown under
    ``out_dir`` (help/) and the README block.  Returns the rows (dicts, FIELDS and more)."""
    t_start = time.perf_counter()
    meta = dict(when=time.strftime("%Y-%m-%d %H:%M"), machine=machine_description())
    # from scratch: no earlier output survives a failed run
    for old in (os.path.join(out_dir, "tradeoff.csv"),
                os.path.join(out_dir, "images", "tradeoff.png")):
        if os.path.exists(old):
            os.remove(old)
    shutil.rmtree(WORK, ignore_errors=True)
    if peers and install:
        ensure_peers(log)
    rows, status = [], []
    surfaces = set()
    cells = []
    for dem in DEMS:
        path = dem["path"]()
        z, g = load(path)
        rr, cc = sample_cells(z, margin=dem["margin"])
        R = Reference(z, g, rr, cc)
        surfaces.add(R.surface)
        cells.append(f"{dem['key']} {len(rr)}")
        log(f"{dem['title']}: {z.shape[1]} x {z.shape[0]} cells, {len(rr)} sampled, "
            f"reference {R.seconds:.1f} s")
        rows += horizon_rows(dem, z, g, R, log)
        rows += multihillshade_rows(dem, z, g, R, log)
        if peers:
            work = os.path.join(WORK, dem["key"])
            for fn in (lambda: rvt_rows(dem, z, g, R, log),
                       lambda: saga_rows(dem, path, z, g, R, log, work),
                       lambda: grass_rows(dem, path, z, g, R, log, work),
                       lambda: gdal_rows(dem, path, z, g, R, log)):
                try:
                    got, st = fn()
                except Exception as exc:  # a broken peer is skipped, never faked
                    got, st = [], f"failed: {type(exc).__name__}: {exc}"
                    log(f"  peer {st}")
                rows += got
                status.append(f"{dem['key']}: {st}")
    meta["surface"] = " and ".join(sorted(surfaces))
    meta["cells"] = ", ".join(cells)
    mark_pareto(rows)
    add_ratios(rows)
    ratios = ratio_lines(rows)
    saga_st = [s for s in status if "SAGA" in s and "subtracted" in s]
    saga_note = ", ".join(f"{s.split(':')[0]} {s.split('(')[-1].rstrip(')')}" for s in saga_st)
    notes = notes_for_chart(dedupe_status(status), meta, saga_note or "SAGA not run")
    meta["fairness"] = notes[:4]
    chart = os.path.join(out_dir, "images", "tradeoff.png")
    plot(rows, chart, notes)
    write_csv(rows, os.path.join(out_dir, "tradeoff.csv"))
    md = os.path.join(out_dir, "tradeoff.md")
    if figures_md is None:
        figures_md = existing_figures_section(md)
    write_markdown(rows, md, "images/tradeoff.png", dedupe_status(status), meta, figures_md)
    if update_readme_block:
        update_readme(readme_block(rows, meta))
    if update_html:
        pages = update_help_html(rows, meta, out_dir)
        log(f"help pages updated (inside their <!-- tradeoff --> marker): {', '.join(pages)}")
    with open(META_JSON, "w") as f:
        json.dump(dict(meta, status=status), f, indent=1)
    log(f"tradeoff: {len(rows)} rows in {time.perf_counter() - t_start:.0f} s -> "
        f"{os.path.relpath(chart, ROOT)}, help/tradeoff.csv, help/tradeoff.md")
    for s in verdict_lines(rows) + ratios:
        log("  " + s)
    run_tradeoff.meta = meta
    run_tradeoff.status = status
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-peers", action="store_true", help="only SkyShade's algorithms")
    parser.add_argument("--no-install", action="store_true", help="install no missing peer")
    parser.add_argument("--no-readme", action="store_true", help="leave README.md alone")
    parser.add_argument("--no-html", action="store_true",
                        help="leave the help pages' <!-- tradeoff --> blocks alone")
    parser.add_argument("--replot", action="store_true",
                        help="redo the chart, markdown, README and help blocks from the last "
                             "run's help/tradeoff.csv (no timing)")
    args = parser.parse_args(argv)
    if args.replot:
        rows = read_csv(os.path.join(HELP, "tradeoff.csv"))
        md = os.path.join(HELP, "tradeoff.md")
        # the run's own record, else what its tradeoff.md says (a fresh checkout has no build/)
        meta = json.load(open(META_JSON)) if os.path.exists(META_JSON) else \
            meta_from_markdown(md)
        status = dedupe_status(meta.pop("status"))
        saga_st = [s for s in status if "SAGA" in s and "subtracted" in s]
        saga_note = ", ".join(f"{s.split(':')[0]} {s.split('(')[-1].rstrip(')')}" for s in saga_st)
        notes = notes_for_chart(status, meta, saga_note or "SAGA not run")
        meta["fairness"] = notes[:4]
        plot(rows, os.path.join(HELP, "images", "tradeoff.png"), notes)
        write_markdown(rows, md, "images/tradeoff.png", status, meta,
                       existing_figures_section(md))
        if not args.no_readme:
            update_readme(readme_block(rows, meta))
        if not args.no_html:
            update_help_html(rows, meta)
        return 0
    rows = run_tradeoff(HELP, peers=not args.no_peers, install=not args.no_install,
                        update_readme_block=not args.no_readme, update_html=not args.no_html)
    print(table_md(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
