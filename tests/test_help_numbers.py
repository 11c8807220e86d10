"""The help's numbers about the techniques' limits agree with a fresh measurement.

scripts/help_numbers.py (run by `make bench`) measures each claim on a small synthetic scene
and writes it into the pages' ``<!--hn:KEY-->VALUE<!--/hn-->`` markers.  Here each claim is
measured again and every marker of its keys, on every page, must show that value; the pages
named in ``help_numbers.PAGES`` must carry their keys (a marker removed with its sentence
fails).  The claims' own logic is checked beside them: a canyon along a source azimuth
exceeds the pit's zenith-cap bound, a pit stays under it, the plane converges as 1/N.
"""
import importlib.util
import math
import re

import pytest

from conftest import ROOT

_spec = importlib.util.spec_from_file_location("help_numbers", ROOT / "scripts" / "help_numbers.py")
hn = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(hn)

from skyshade.core.sky.sky_weights import sky_samples_for_count  # noqa: E402


def shown(key):
    """{page: [values shown]} of every marker of ``key`` (HTML minus as '-')."""
    out = {}
    for path in hn.pages(str(ROOT)):
        text = open(path, encoding="utf-8").read()
        vals = [v.replace("&minus;", "-") for k, v in hn.markers(text) if k == key]
        if vals:
            out[path[len(str(ROOT)) + 1:]] = vals
    return out


def assert_pages_show(measured):
    want = {k: v.replace("&minus;", "-") for k, v in hn.formatted(measured).items()}
    for key, value in want.items():
        for page, vals in shown(key).items():
            assert all(v == value for v in vals), (
                f"{page} shows {key} = {vals}, measured {value}: run scripts/help_numbers.py")
    for page, keys in hn.PAGES.items():
        for key in keys:
            if key in want:
                assert page in shown(key), f"{page} lost its {key} marker"


def test_every_marker_is_a_known_claim():
    known = {f"{p}_{n}" for p in ("canyon", "pit", "plane") for n in hn.COUNTS} | {
        "canyon1m_121", "canyon_cap_121", "max_32", "max_48", "centre_48", "plane_exact"}
    for path in hn.pages(str(ROOT)):
        for key, _ in hn.markers(open(path, encoding="utf-8").read()):
            assert key in known, (path, key)


def test_canyon_blind_spot_matches_the_help():
    """+0.079 at 121 sources (300 m deep, 30 m floor of 10 m cells): above the pit's bound
    2 (1 - cos e) = 0.068, because the two azimuths along the canyon stay lit."""
    m = {f"canyon_{n}": hn.canyon_excess(n) for n in hn.COUNTS}
    m["canyon1m_121"] = hn.canyon_excess(121, cell=1.0, n_floor=29)
    assert_pages_show(m)
    e = sky_samples_for_count(121).spacing
    assert m["canyon_121"] > 2 * (1 - math.cos(e))  # why the help no longer calls it a bound
    assert m["canyon1m_121"] > m["canyon_121"] > m["canyon_529"] > 0


def test_pit_blind_spot_matches_the_help_and_its_bound():
    m = {f"pit_{n}": hn.pit_excess(n) for n in hn.COUNTS}
    assert_pages_show(m)
    for n in hn.COUNTS:
        e = sky_samples_for_count(n).spacing
        assert 0.8 * 2 * (1 - math.cos(e)) < m[f"pit_{n}"] <= 2 * (1 - math.cos(e))


@pytest.mark.slow  # 11-13 s on a loaded 2-core machine (the max mode's 4 sub-rays)
def test_sector_max_bias_matches_the_help():
    m = {"max_32": hn.sector_value_bias(32), "max_48": hn.sector_value_bias(48)}
    assert_pages_show(m)
    assert m["max_32"] < m["max_48"] < 0
    # the dialog's help string quotes the same (no marker possible in a tr() string); it is
    # SECTOR_VALUE's help in the parameter table
    src = (ROOT / "core" / "run" / "parameters.py").read_text()
    for key in ("max_48", "max_32"):
        assert f"{abs(m[key]):.3f}" in re.sub(r'"\s*"', "", src), key


def test_open_plane_matches_the_help():
    m = {f"plane_{n}": hn.open_plane(n) for n in hn.COUNTS}
    m["plane_exact"] = (1 + math.cos(math.radians(30))) / 2
    assert_pages_show(m)
    for n in hn.COUNTS:
        assert 0.1 / n < m["plane_exact"] - m[f"plane_{n}"] < 0.65 / n  # "about 0.3/N"


def test_the_checker_catches_a_stale_number(tmp_path):
    page = tmp_path / "help"
    page.mkdir()
    (page / "x.html").write_text("too bright by <!--hn:canyon_121-->+0.068<!--/hn--> here")
    diffs = hn.update({"canyon_121": "+0.079"}, root=str(tmp_path), check=True, log=lambda s: 0)
    assert diffs == [("help/x.html", "canyon_121", "+0.068", "+0.079")]
    assert "+0.068" in (page / "x.html").read_text()
    hn.update({"canyon_121": "+0.079"}, root=str(tmp_path), log=lambda s: 0)
    assert (page / "x.html").read_text() == "too bright by <!--hn:canyon_121-->+0.079<!--/hn--> here"
