"""scripts/bench_far.py writes its sizes' rows of help/benchmarks.md by name: a size it ran
replaces that size's row, a size new to the table goes among the size rows in order of size,
and every other row stays as it was."""
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def bench_far():
    sys.path.insert(0, str(ROOT / "scripts"))
    import bench_far
    return bench_far


TABLE = """# Benchmarks

| what | measured |
|---|---|
| a small case | 1 s |
| defaults, 1,000 x 1,000 fractal, 1 m cells | 5 s, peak RSS 0.39 GiB, exact sweep |
| defaults, 4,000 x 4,000 fractal, 1 m cells | 29 s, peak RSS 1.20 GiB, exact sweep |
| another case | 2 s |
"""


def result(n, seconds, gib, path="exact sweep"):
    return {"n": n, "seconds": seconds, "peak": gib * 2 ** 30, "path": path}


def test_a_size_run_again_replaces_its_row_and_a_new_size_goes_in_order(tmp_path, bench_far):
    md = tmp_path / "benchmarks.md"
    md.write_text(TABLE, encoding="utf-8")
    bench_far.update_benchmarks([result(4000, 31.2, 1.25), result(2000, 9.4, 0.5),
                                 result(10000, 400, 1.3, "far field")], path=str(md))
    lines = md.read_text(encoding="utf-8").split("\n")
    rows = [line for line in lines if line.startswith("| ")]
    assert rows == [
        "| what | measured |",
        "| a small case | 1 s |",
        "| defaults, 1,000 x 1,000 fractal, 1 m cells | 5 s, peak RSS 0.39 GiB, exact sweep |",
        "| defaults, 2,000 x 2,000 fractal, 1 m cells | 9 s, peak RSS 0.50 GiB, exact sweep |",
        "| defaults, 4,000 x 4,000 fractal, 1 m cells | 31 s, peak RSS 1.25 GiB, exact sweep |",
        "| defaults, 10,000 x 10,000 fractal, 1 m cells | 400 s, peak RSS 1.30 GiB, far field |",
        "| another case | 2 s |",
    ]
    assert lines[:2] == ["# Benchmarks", ""] and lines[-1] == ""


def test_a_size_smaller_than_every_row_goes_first_among_them(tmp_path, bench_far):
    md = tmp_path / "benchmarks.md"
    md.write_text(TABLE, encoding="utf-8")
    bench_far.update_benchmarks([result(500, 1, 0.2)], path=str(md))
    rows = [line for line in md.read_text(encoding="utf-8").split("\n")
            if line.startswith("| ")]
    assert rows[2].startswith("| defaults, 500 x 500 fractal") and rows[1] == "| a small case | 1 s |"
    assert len(rows) == 6
