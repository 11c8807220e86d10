"""The benchmark's errors quoted in sentences (README, help pages) are the CSV's: every
``<!--tn:KEY-->VALUE<!--/tn-->`` shows help/tradeoff.csv's value (scripts/tradeoff_quotes.py,
run by `make bench`), the pages that quote them keep their markers, and no other value is
typed beside them for the Delft error at 48 sectors."""
import importlib.util
import re

from conftest import ROOT

_spec = importlib.util.spec_from_file_location("tradeoff_quotes",
                                               ROOT / "scripts" / "tradeoff_quotes.py")
tq = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tq)


def test_every_quote_is_the_csv_value():
    vals = tq.values()
    assert vals["delft_v_48_p99"] == "0.0057" or re.fullmatch(r"0\.\d{4}", vals["delft_v_48_p99"])
    seen = 0
    for path in tq.pages(str(ROOT)):
        text = open(path, encoding="utf-8").read()
        for key, shown in tq.markers(text):
            assert key in vals, f"{path}: {key} is not in help/tradeoff.csv"
            assert shown == vals[key], (f"{path}: {key} shows {shown}, help/tradeoff.csv has "
                                        f"{vals[key]}: run scripts/tradeoff_quotes.py")
            seen += 1
    assert seen >= sum(len(keys) for keys in tq.PAGES.values())
    for rel, keys in tq.PAGES.items():
        found = {k for k, _ in tq.markers((ROOT / rel).read_text(encoding="utf-8"))}
        assert set(keys) <= found, f"{rel} lost its markers {set(keys) - found}"


def test_a_stale_copy_is_found_and_rewritten(tmp_path):
    (tmp_path / "help").mkdir()
    page = tmp_path / "help" / "x.html"
    page.write_text("Delft p99 <!--tn:delft_v_48_p99-->0.0077<!--/tn--> here")
    vals = tq.values()
    diffs = tq.update(vals, root=str(tmp_path), check=True, log=lambda s: None)
    assert diffs == [("help/x.html", "delft_v_48_p99", "0.0077", vals["delft_v_48_p99"])]
    assert "0.0077" in page.read_text()
    tq.update(vals, root=str(tmp_path), log=lambda s: None)
    assert f"-->{vals['delft_v_48_p99']}<!--" in page.read_text()


def test_no_other_delft_48_sector_p99_is_typed_in_prose():
    """The figures once typed by hand for Delft at 48 sectors (0.0077, 0.0056) are gone from
    the sentences that quote the benchmark."""
    for rel in tq.PAGES:
        text = (ROOT / rel).read_text(encoding="utf-8")
        for typed in ("0.0077 p99", "99th percentile 0.0077", "(0.0013, 0.0077)",
                      "0.0056 p99 at 48"):
            assert typed not in text, (rel, typed)
