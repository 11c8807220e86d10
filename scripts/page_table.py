"""A measured table written between a pair of markers in a help page: the command line of
scripts/small_radius.py and scripts/whole_search.py."""
import argparse
import os
import re


def write_page(block, page, markers):
    """``block`` between the page's ``markers`` (the one pair of them)."""
    start, end = markers
    text = open(page, encoding="utf-8").read()
    new, n = re.subn(re.escape(start) + ".*?" + re.escape(end),
                     lambda m: start + "\n" + block + "\n" + end, text, flags=re.S)
    if n != 1:
        raise SystemExit(f"{page}: no {start} ... {end} block")
    with open(page, "w", encoding="utf-8") as f:
        f.write(new)


def main(argv, doc, measure, table, page, markers):
    """Measure (``measure()``, rows), make the block (``table(rows, load at the start)``),
    print it and, unless --no-page, write it into ``page``."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--no-page", action="store_true", help="print only")
    args = parser.parse_args(argv)
    load = os.getloadavg()[0]
    block = table(measure(), load)
    print(block)
    if not args.no_page:
        write_page(block, page, markers)
    return 0
