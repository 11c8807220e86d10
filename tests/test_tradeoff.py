"""The bookkeeping of scripts/tradeoff.py (make bench's time-against-error chart).

The timings themselves are measured by `make bench`; here only the logic that turns rows into
the Pareto front, the ratios and the generated README / help blocks, on made-up rows.
"""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
tradeoff = pytest.importorskip("tradeoff")


def row(dem, family, t, mae, p99, q="V", default=False, **kw):
    r = dict(dem=dem, family=family, method=family, settings=kw.pop("settings", family),
             quantity=q, default=default, time_s=t, mae=mae, p99=p99)
    r.update(kw)
    return r


def rows_fixture():
    return [
        row("bigtujunga", "horizon", 1.0, 0.001, 0.005, default=True, sectors=32,
            sector_value="centre", settings="SECTORS 32"),
        row("bigtujunga", "horizon", 0.3, 0.004, 0.02, sectors=8, sector_value="centre",
            settings="SECTORS 8"),
        row("bigtujunga", "saga", 20.0, 0.006, 0.03, settings="NDIRS 8, RADIUS 10000 m"),
        row("bigtujunga", "gdal", 0.01, 0.25, 0.5),
        row("bigtujunga", "rvt", 0.5, 0.0005, 0.03, q="SVF",
            settings="svf_n_dir 16, svf_r_max 10 px"),
        row("bigtujunga", "horizon", 1.0, 0.002, 0.01, q="SVF", default=True, sectors=32,
            sector_value="centre", settings="SECTORS 32"),
    ]


def test_pareto_front_per_quantity():
    rows = rows_fixture()
    tradeoff.mark_pareto(rows)
    by = {(r["family"], r["quantity"], r["time_s"]): r for r in rows}
    assert by[("horizon", "V", 1.0)]["pareto_mae"]
    assert by[("horizon", "V", 0.3)]["pareto_mae"]
    assert by[("gdal", "V", 0.01)]["pareto_mae"]            # fastest: on the front
    assert not by[("saga", "V", 20.0)]["pareto_mae"]        # slower and worse than ours
    # SVF rows form their own front: RVT's mean is better, ours is not dominated on p99
    assert by[("rvt", "SVF", 0.5)]["pareto_mae"]
    assert not by[("horizon", "SVF", 1.0)]["pareto_mae"]
    assert by[("horizon", "SVF", 1.0)]["pareto_p99"]


def test_ratios_against_default_and_cheapest_match():
    rows = rows_fixture()
    comps = {c["peer"]["family"]: c for c in tradeoff.peer_comparisons(rows)}
    saga = comps["saga"]
    assert saga["default_better"] and saga["ratio_default"] == pytest.approx(20.0)
    assert saga["match"]["settings"] == "SECTORS 8"            # cheapest with both errors <=
    assert saga["ratio_match"] == pytest.approx(20.0 / 0.3)
    assert not comps["rvt"]["default_better"]                  # RVT's mean is lower
    assert "match" not in comps["rvt"]
    assert comps["gdal"]["ratio_default"] < 1                   # GDAL is faster, far worse
    text = " ".join(tradeoff.verdict_lines(rows))
    assert "NOT more accurate on both errors than rvt" in text


def test_readme_block_replaces_todo_then_itself(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("# x\n\n## Accuracy and speed\n\nTODO (accuracy against the dense "
                      "reference and the closed forms; timings from `make bench`).\n\n## Next\n")
    block1 = "<!-- tradeoff:begin x -->\none\n<!-- tradeoff:end -->"
    block2 = "<!-- tradeoff:begin x -->\ntwo\n<!-- tradeoff:end -->"
    assert tradeoff.update_readme(block1, str(readme))
    assert "TODO" not in readme.read_text() and "one" in readme.read_text()
    assert tradeoff.update_readme(block2, str(readme))
    text = readme.read_text()
    assert "two" in text and "one" not in text and text.count("tradeoff:begin") == 1
    assert text.endswith("## Next\n")


def test_html_blocks_inside_the_marker(tmp_path):
    page = tmp_path / "p.html"
    page.write_text("<h2>Accuracy and speed</h2>\n<!-- tradeoff -->\n\n<h2>Reference</h2>\n")
    assert tradeoff.set_html_block(str(page), "chart", "<p>A</p>")
    assert tradeoff.set_html_block(str(page), "figures", "<p>F</p>")
    assert tradeoff.set_html_block(str(page), "chart", "<p>B</p>")
    text = page.read_text()
    assert "<p>A</p>" not in text and "<p>B</p>" in text and "<p>F</p>" in text
    assert text.index("<!-- tradeoff -->") < text.index("<p>B</p>") < \
        text.index("<!-- /tradeoff -->") < text.index("<h2>Reference</h2>")
    assert not tradeoff.set_html_block(str(tmp_path / "missing.html"), "chart", "x")


def test_md_table_html():
    html = tradeoff.md_table_html("| a | b |\n|---|---|\n| **x** | `y` |")
    assert "<th>a</th>" in html and "<b>x</b>" in html and "<code>y</code>" in html


def test_chart_legend_names_the_charted_rows_sectors():
    """The legend's "defaults (SECTORS n)" and fixed-RADIUS entries come from the rows charted
    (it said SECTORS 32 after the default became 48)."""
    import tradeoff_chart
    rows = rows_fixture()
    assert tradeoff_chart._sectors_of(
        rows, lambda r: r["family"] == "horizon" and r["default"]) == "32"
    rows48 = [dict(r, sectors=48) if r.get("default") else r for r in rows]
    rows48.append(row("bigtujunga", "horizon", 0.5, 0.002, 0.01, sectors=48, radius=1000.0,
                      sector_value="centre"))
    assert tradeoff_chart._sectors_of(
        rows48, lambda r: r["family"] == "horizon" and r["default"]) == "48"
    assert tradeoff_chart._sectors_of(
        rows48, lambda r: tradeoff_chart._style_key(r) == "horizon-radius") == "48"
    src = (ROOT / "scripts" / "tradeoff_chart.py").read_text()
    assert "SECTORS 32" not in src


def test_replot_recovers_the_run_description_from_the_shipped_markdown():
    """--replot on a fresh checkout (no build/bench/tradeoff_meta.json) reads the run's
    description back from help/tradeoff.md: what notes_for_chart and the pages need."""
    meta = tradeoff.meta_from_markdown(str(ROOT / "help" / "tradeoff.md"))
    assert set(meta) == {"when", "machine", "surface", "cells", "status"}
    assert meta["status"] and all(": " in s for s in meta["status"])
    notes = tradeoff.notes_for_chart(meta["status"], meta, "x")
    assert meta["machine"] in notes[0] and meta["cells"] in notes[2]
