"""The paper's figures in the help (scripts/paper_figures.py, run by `make bench`).

The renderings are made by qgis_process in `make bench`; here: Figure 9's weights are the
paper's equation 2 (and the help's table shows them), the help's figure blocks and
tradeoff.md section are what the script writes from help/paper_figures.csv (so a page cannot
drift from the run), the CSV survives ``--only`` (read back and written unchanged), and
Figure 11 holds the paper's observation (529 sources closer to the horizon technique than 121).
"""
import math
import pathlib
import shutil
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
pf = pytest.importorskip("paper_figures")

from skyshade.core.sky.sky_weights import TABLE1_COUNTS, sky_samples_for_count  # noqa: E402

CSV = ROOT / "help" / "paper_figures.csv"


def test_figure9_weights_are_equation_2_and_sum_to_one():
    table = pf.weights_table()
    assert [t[0] for t in table] == list(TABLE1_COUNTS)
    for n, e_deg, th_deg, w, wz, total in table:
        e = math.radians(e_deg)
        th = np.radians(th_deg)
        assert e == pytest.approx(math.pi / math.sqrt(n) / (1 + 1 / math.sqrt(n)), rel=1e-12)
        np.testing.assert_allclose(th, (np.arange(1, th.size + 1) - 0.5) * e, rtol=1e-12)
        # the paper's equation 2 with a = e, written out
        np.testing.assert_allclose(
            w, (e / (2 * math.pi)) * (np.sin(th + e / 2) - np.sin(th - e / 2)), rtol=1e-12)
        assert wz == pytest.approx(1 - math.cos(e), rel=1e-12)
        assert wz > 3 * w[-1]  # "very much larger than the other weights": left out of the plot
        s = sky_samples_for_count(n)
        assert total == pytest.approx(1.0, abs=1e-12) and s.count == n
        assert 4 * (th.size + 1) == s.n_azimuths  # the table's "rings x azimuths"


def test_the_help_shows_figure9_and_figure11():
    page = (ROOT / "help" / "multihillshade.html").read_text()
    assert pf.weights_html() in page
    for name in (pf.SHEETS["fig9"], pf.SHEETS["fig11"]):
        assert f'src="images/{name}"' in page
        path = ROOT / "help" / "images" / name
        assert path.exists() and path.stat().st_size < 1_000_000, name


def test_figure_blocks_are_what_the_script_writes_from_the_csv(tmp_path):
    rows = pf.read_rows(str(CSV))
    help_copy = tmp_path / "help"
    shutil.copytree(ROOT / "help", help_copy, ignore=shutil.ignore_patterns("images"))
    pf.update_help_html(rows, help_dir=str(help_copy))
    pf.update_markdown(rows, md=str(help_copy / "tradeoff.md"))
    for name in ("horizon.html", "multihillshade.html", "pointshade.html", "tradeoff.md"):
        assert (help_copy / name).read_text() == (ROOT / "help" / name).read_text(), (
            f"help/{name} differs from what scripts/paper_figures.py writes from "
            "help/paper_figures.csv")


def test_the_csv_round_trips_through_only(tmp_path):
    """``--only`` keeps the other figures' rows: read back and written, the CSV is unchanged."""
    pf.write_rows(pf.read_rows(str(CSV)), str(tmp_path / "again.csv"))
    assert (tmp_path / "again.csv").read_bytes() == CSV.read_bytes()


def test_figure11_is_the_papers_comparison_on_a_500_cell_scene():
    rows = {r["panel"]: r for r in pf.read_rows(str(CSV)) if r["figure"] == "fig11"}
    assert set(rows) == {"121", "529", "horizon"}
    assert pf.FIG11_SIZE == 500
    # the paper: 529 sources shade smoothly where 121 still show artifacts
    assert rows["529"]["mae"] < rows["121"]["mae"] / 2
    assert rows["529"]["p99"] < rows["121"]["p99"] / 2
    assert rows["horizon"]["mae"] < rows["529"]["mae"]
    assert all(r["cells"] == pf.N_CELLS for r in rows.values())
