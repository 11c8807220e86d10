"""`make bench`: the benchmark's errors that the prose quotes, copied from help/tradeoff.csv.

The trade-off benchmark (scripts/tradeoff.py) writes every run's error to help/tradeoff.csv and
its own tables; where the README or a help page quotes one of those figures in a sentence (the
Delft error at 48 sectors, say), the figure sits in a marker::

    <!--tn:KEY-->VALUE<!--/tn-->

KEY is ``<dem>_<quantity>_<sectors>_<mean|p99>`` of the horizon algorithm at the centre ray
and the automatic radius (e.g. ``delft_v_48_p99``); VALUE is the CSV's number to 4 decimals.
scripts/bench.py runs this after the benchmark; tests/test_tradeoff_quotes.py fails when a
page shows another value than the CSV (a stale copy), or a key the CSV lacks.

Run alone: ``python3 scripts/tradeoff_quotes.py`` (``--check``: write nothing, exit 1 on a
difference). Standard library only.
"""
import argparse
import csv
import glob
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CSV = os.path.join(ROOT, "help", "tradeoff.csv")
MARKER = re.compile(r"<!--tn:([a-z0-9_]+)-->(.*?)<!--/tn-->", re.S)
STATS = {"mean": "mae", "p99": "p99"}
# the pages whose sentences quote these figures: each must keep its markers
PAGES = {
    "README.md": ["delft_v_48_mean", "delft_v_48_p99"],
    "help/horizon.html": ["delft_v_48_mean", "delft_v_48_p99"],
}


def values(csv_path=CSV):
    """{key: "0.0057"} of every horizon run at the centre ray and the automatic radius."""
    out = {}
    with open(csv_path, encoding="utf-8", newline="") as f:
        for row in csv.DictReader(f):
            if (row["method"] != "skyshade:horizon" or row["sector_value"] != "centre"
                    or row["radius"] or not row["sectors"]):
                continue
            for stat, column in STATS.items():
                key = f"{row['dem']}_{row['quantity'].lower()}_{row['sectors']}_{stat}"
                out[key] = f"{float(row[column]):.4f}"
    return out


def pages(root=ROOT):
    found = sorted(glob.glob(os.path.join(root, "help", "*.html"))
                   + glob.glob(os.path.join(root, "help", "*.md"))
                   + [os.path.join(root, "README.md")])
    return [p for p in found if os.path.exists(p)]


def markers(text):
    return MARKER.findall(text)


def update(vals, root=ROOT, check=False, log=print):
    """Write ``vals`` into every marker; returns [(page, key, shown, value)] that differed."""
    diffs = []
    for path in pages(root):
        with open(path, encoding="utf-8") as f:
            text = f.read()

        def sub(mo, rel=os.path.relpath(path, root)):
            key, shown = mo.group(1), mo.group(2)
            if key in vals and shown != vals[key]:
                diffs.append((rel, key, shown, vals[key]))
                return f"<!--tn:{key}-->{vals[key]}<!--/tn-->"
            return mo.group(0)

        new = MARKER.sub(sub, text)
        if new != text and not check:
            with open(path, "w", encoding="utf-8") as f:
                f.write(new)
    for d in diffs:
        log(f"  {'differs' if check else 'updated'}: {d[0]} {d[1]}: {d[2]} -> {d[3]}")
    return diffs


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args(argv)
    diffs = update(values(), check=args.check)
    print(f"tradeoff quotes: {len(diffs)} page values {'differ' if args.check else 'changed'}")
    return 1 if (args.check and diffs) else 0


if __name__ == "__main__":
    sys.exit(main())
