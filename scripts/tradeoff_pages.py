"""The tables and pages that `make bench`'s tradeoff writes: help/tradeoff.md, the README's
"Accuracy and speed" block and the generated blocks inside the help pages' tradeoff marker."""
import os
import re

from tradeoff_compare import CHARTED, peer_comparisons, verdict_lines
from tradeoff_scoring import DEMS, HELP, N_AZ_REF, README


def _fmt_t(t):
    return f"{t:.3f}" if t < 10 else f"{t:.1f}"


def _fmt_ratio(x):
    return f"{x:.1f}" if x >= 1 else f"{x:.2g}"


def table_md(rows, compact=False):
    head = ("| DEM | method | settings | scored on | time (s) | mean abs. error | p99 | "
            "Pareto (mae/p99) | x horizon default's time |")
    lines = [head, "|" + "---|" * 9]
    for r in rows:
        if compact and not (r["default"] or r["family"] in ("rvt", "saga", "grass", "gdal")):
            continue
        if compact and r["quantity"] == "VIS_LINEAR":
            continue
        par = "/".join("yes" if r.get(f"pareto_{m}") else "-" for m in ("mae", "p99")) \
            if r["quantity"] in CHARTED else "n/a"
        sp = f"{r['speedup_default']:.1f}" if r.get("speedup_default") else ""
        star = " **(default)**" if r["default"] and r["family"] == "horizon" else ""
        lines.append(f"| {r['dem']} | {r['method']}{star} | {r['settings']} | {r['quantity']} | "
                     f"{_fmt_t(r['time_s'])} | {r['mae']:.4f} | {r['p99']:.4f} | {par} | {sp} |")
    return "\n".join(lines)


def ratio_table(rows):
    head = ("| DEM | scored on | peer run | peer time (s) | peer mean / p99 | horizon defaults: "
            "mean / p99 | defaults vs peer | cheapest horizon setting with both errors <= the "
            "peer's | its time (s) | peer time / its time |")
    lines = [head, "|" + "---|" * 10]
    for c in peer_comparisons(rows):
        r, d = c["peer"], c["default"]
        verdict = ("more accurate on both" if c["default_better"] else
                   "**not** more accurate on both") + (
            f", {c['ratio_default']:.1f}x faster" if c["ratio_default"] >= 1 else
            f", {1 / c['ratio_default']:.1f}x slower")
        if "match" in c:
            m = f"{c['match']['settings']} | {_fmt_t(c['match']['time_s'])} | " \
                f"{_fmt_ratio(c['ratio_match'])}"
        else:
            m = "none of the settings run | | "
        lines.append(f"| {c['dem']} | {c['quantity']} | {r['method']}, {r['settings']} | "
                     f"{_fmt_t(r['time_s'])} | {r['mae']:.4f} / {r['p99']:.4f} | "
                     f"{d['mae']:.4f} / {d['p99']:.4f} | {verdict} | {m} |")
    return "\n".join(lines)


def series_table(rows):
    """Our settings side by side on both rasters: time, mean and p99 of V."""
    keys = []
    for r in rows:
        if r["quantity"] == "V" and r["family"] in ("horizon", "multihillshade",
                                                    "multihillshade-noshadow"):
            k = (r["method"], r["settings"])
            if k not in keys:
                keys.append(k)
    dems = [d["key"] for d in DEMS]
    head = "| method | settings | " + " | ".join(
        f"{d}: time (s) | {d}: mean | {d}: p99" for d in dems) + " |"
    lines = [head, "|" + "---|" * (2 + 3 * len(dems))]
    for method, settings in keys:
        cells = []
        for d in dems:
            r = next((x for x in rows if x["dem"] == d and x["quantity"] == "V"
                      and x["method"] == method and x["settings"] == settings), None)
            cells.append(f"{_fmt_t(r['time_s'])} | {r['mae']:.4f} | {r['p99']:.4f}" if r
                         else " | | ")
        star = " **(default)**" if any(x["default"] for x in rows if x["method"] == method
                                       and x["settings"] == settings) else ""
        lines.append(f"| {method}{star} | {settings} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


HOW_TO_READ = (
    "How to read the chart: each point is one run on the same raster, wall time up, error "
    "right, both logarithmic, so lower left is better. The error is measured at sampled "
    "cells ({cells}) against a dense reference (tests/reference.py: exact horizons "
    "along {naz} azimuths out to the raster's edge, the same raster every method saw). The two "
    "left columns score V, the diffuse sky shade (1 on an open plain); the two right columns "
    "the plain sky-view factor 1 - mean sin(horizon), which is what RVT and GRASS compute (our "
    "SKY_VIEW output is scored there, at the same run time). SAGA's *Sky View Factor* output "
    "is slope-aware (the same integral as V) and is scored on V; GDAL's multidirectional "
    "hillshade sees no horizons and is scored on V after scaling an open plain to 1. Points "
    "ringed and joined by the dotted line are on the Pareto front: nothing else in that panel "
    "is both faster and more accurate. The gold star is skyshade:horizon with its defaults.")


def notes_for_chart(status, meta, saga_note):
    return [
        f"Timing: {meta['machine']}. Ours: core calls in-process after the Numba compile, best "
        f"of up to 3 taken in rounds over every setting; "
        f"RVT and GDAL in-process; SAGA: saga_cmd wall time minus its start-up/I-O ({saga_note}).",
        "GRASS: only the r.horizon command is timed inside a GRASS session (session start, import "
        "and export excluded). Ours and SAGA use both cores; RVT, GRASS and GDAL one.",
        f"Reference: {meta['surface']} surface, {N_AZ_REF} azimuths, sampled cells "
        f"{meta['cells']}; "
        "cells sampled away from the edges (margin >= the largest RVT radius).",
        "V = diffuse sky shade (ours; SAGA 'Sky View Factor' is this slope-aware quantity); SVF = plain "
        "visible-sky fraction 1 - mean sin(horizon) (RVT, GRASS, our SKY_VIEW output).",
        "GDAL multidirectional hillshade has no horizons (a local shading), scaled so a plain = 1. "
        "Peers: " + _status_summary(status),
    ]


def _status_summary(status):
    """'ran: RVT rvt-py 2.2.3, ...; skipped: ...' over both rasters."""
    ran, other = [], []
    for st in status:
        what = st.split(": ", 1)[1] if ": " in st else st
        name, _, verdict = what.partition(": ")
        item = name if verdict.startswith("ran") else f"{name} ({verdict})"
        target = ran if verdict.startswith("ran") else other
        if item not in target:
            target.append(item)
    return "ran: " + (", ".join(ran) or "none") + ("; not run: " + "; ".join(other)
                                                   if other else "")


def dedupe_status(status):
    seen, out = set(), []
    for s in status:
        if s not in seen:
            seen.add(s)
            out.append(s)
    return out


def _para(text, width=100):
    import textwrap
    return textwrap.fill(text, width, break_on_hyphens=False, break_long_words=False)


def _bullets(items, width=100):
    import textwrap
    return [textwrap.fill(t, width, initial_indent="- ", subsequent_indent="  ",
                          break_on_hyphens=False, break_long_words=False) for t in items]


def meta_from_markdown(path):
    """The run's description (when, machine, surface, cells, status) back from the
    tradeoff.md that :func:`write_markdown` wrote, for ``--replot`` where the run's
    build/bench/tradeoff_meta.json is gone (a fresh checkout)."""
    import re
    text = open(path).read()
    flat = " ".join(text.split("\n## What it shows")[0].split())
    m = re.search(r"in one run on (.+?): (.+?)\. Every number below", flat)
    fair = " ".join(text.split("## Fairness notes")[1].split("\n## ")[0].split())
    r = re.search(r"Reference: (.+?) surface, \d+ azimuths, sampled cells (.+?); cells", fair)
    peers = text.split("\n## Peers\n")[1].split("\n## ")[0]
    status = [" ".join(b.split()) for b in re.split(r"\n- ", "\n" + peers.strip())[1:]]
    return dict(when=m.group(1), machine=m.group(2), surface=r.group(1), cells=r.group(2),
                status=status)


def write_markdown(rows, path, chart_rel, status, meta, figures=None):
    lines = [
        "# Accuracy and speed: skyshade:horizon, skyshade:multihillshade and the peers",
        "",
        _para("Written by `make bench` (scripts/tradeoff.py and scripts/paper_figures.py) in "
              f"one run on {meta['when']}: {meta['machine']}. Every number below is from that "
              "run; [tradeoff.csv](tradeoff.csv) has every row (and the errors against the "
              "bilinear supremum surface, `mae_sup`, `p99_sup`)."),
        "",
        f"![wall time against error]({chart_rel})",
        "",
        _para(HOW_TO_READ.format(cells=meta["cells"], naz=N_AZ_REF)),
        "",
        "## What it shows",
        "",
    ]
    lines += _bullets(verdict_lines(rows))
    lines += ["", "## Peers against the horizon defaults (same run)", "", ratio_table(rows), ""]
    lines += ["## Our settings", "", series_table(rows), ""]
    lines += ["## Peers", ""] + _bullets(status)
    lines += ["", "## Fairness notes", ""] + _bullets(meta["fairness"])
    lines += ["", "## Every run", "", table_md(rows), ""]
    if figures:
        lines += figures
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


FIG_BEGIN = "<!-- figures:begin -->"
FIG_END = "<!-- figures:end -->"


def existing_figures_section(md_path):
    """The paper-figures section of an earlier tradeoff.md (kept when only the chart is redone)."""
    try:
        text = open(md_path).read()
    except OSError:
        return None
    i, j = text.find(FIG_BEGIN), text.find(FIG_END)
    if i < 0 or j < i:
        return None
    return text[i:j + len(FIG_END)].splitlines()


def readme_block(rows, meta):
    lines = [
        "<!-- tradeoff:begin (written by `make bench`: scripts/tradeoff.py; do not edit by hand) -->",
        "![Wall time against error on Big Tujunga and Delft](help/images/tradeoff.png)",
        "",
        _para(HOW_TO_READ.format(cells=meta["cells"], naz=N_AZ_REF)),
        "",
        _para(f"Measured by `make bench` on {meta['when']} ({meta['machine']}). Every run, the "
              "fairness notes and the paper's Figures 7 to 11 made by the plugin (with their "
              "measured errors) are in [help/tradeoff.md](help/tradeoff.md); every number in "
              "[help/tradeoff.csv](help/tradeoff.csv)."),
        "",
    ]
    lines += _bullets(verdict_lines(rows))
    lines += ["", _para("Each peer against the horizon defaults, and against the cheapest "
                        "horizon setting whose mean and p99 errors are both at most the peer's "
                        "(time ratios from the same run):"), "", ratio_table(rows), "",
              "Our settings on both rasters (error of V):", "", series_table(rows),
              "<!-- tradeoff:end -->"]
    return "\n".join(lines)


def update_readme(block, path=README):
    """Replace the block between the tradeoff markers (or the section's TODO line)."""
    with open(path) as f:
        text = f.read()
    pat = re.compile(r"<!-- tradeoff:begin.*?<!-- tradeoff:end -->", re.S)
    if pat.search(text):
        text = pat.sub(lambda m: block, text)
    else:
        todo = re.compile(r"^TODO \(accuracy against the dense reference.*$", re.M)
        if todo.search(text):
            text = todo.sub(lambda m: block, text, count=1)
        else:
            head = re.compile(r"^## Accuracy and speed\s*$", re.M)
            m = head.search(text)
            if not m:
                print("README: no '## Accuracy and speed' section; not updated")
                return False
            text = text[:m.end()] + "\n\n" + block + "\n" + text[m.end():]
    with open(path, "w") as f:
        f.write(text)
    return True


def _inline_html(text):
    import html as _html
    t = _html.escape(text, quote=False)
    t = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"`(.+?)`", r"<code>\1</code>", t)
    t = re.sub(r"(?<![\w*])\*([^*\s][^*]*?)\*(?![\w*])", r"<i>\1</i>", t)
    t = re.sub(r"\[(.+?)\]\((.+?)\)", r'<a href="\2">\1</a>', t)
    return t


def md_table_html(md):
    """A pipe table (as written above) as an HTML table (cells split at unescaped pipes, so
    empty cells stay cells)."""
    rows = [[c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", ln.strip()[1:-1])]
            for ln in md.splitlines() if ln.startswith("|")]
    if len(rows) < 2:
        return ""
    head, body = rows[0], rows[2:]
    out = ['<table class="tradeoff">',
           "<tr>" + "".join(f"<th>{_inline_html(c)}</th>" for c in head) + "</tr>"]
    for r in body:
        out.append("<tr>" + "".join(f"<td>{_inline_html(c)}</td>" for c in r) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


HTML_MARK = "<!-- tradeoff -->"
HTML_END = "<!-- /tradeoff -->"


def set_html_block(path, name, html):
    """Put ``html`` in the named block inside the page's tradeoff marker (made by the help
    pages' author for this).  Returns False when the page or its marker is missing."""
    if not os.path.exists(path):
        return False
    text = open(path).read()
    i = text.find(HTML_MARK)
    if i < 0:
        return False
    j = text.find(HTML_END, i)
    if j < 0:  # first time: the bare marker becomes a region
        text = text[:i + len(HTML_MARK)] + "\n" + HTML_END + text[i + len(HTML_MARK):]
        j = text.find(HTML_END, i)
    begin, end = f"<!-- tradeoff:{name} (written by make bench) -->", f"<!-- /tradeoff:{name} -->"
    region = text[i + len(HTML_MARK):j]
    block = f"{begin}\n{html}\n{end}"
    pat = re.compile(re.escape(begin.split(" (")[0]) + r".*?" + re.escape(end), re.S)
    if pat.search(region):
        region = pat.sub(lambda m: block, region)
    else:
        region = region.rstrip("\n") + "\n" + block + "\n"
    text = text[:i + len(HTML_MARK)] + region + text[j:]
    with open(path, "w") as f:
        f.write(text)
    return True


def _chart_html(meta):
    return ("<figure>\n  <img src=\"images/tradeoff.png\" alt=\"Wall time against error on Big "
            "Tujunga and Delft, SkyShade and its peers\" style=\"max-width:100%\">\n"
            f"  <figcaption>{_inline_html(HOW_TO_READ.format(cells=meta['cells'], naz=N_AZ_REF))}"
            f" Measured by <code>make bench</code> on {meta['when']} ({meta['machine']}); every "
            "run in <a href=\"tradeoff.md\">tradeoff.md</a> and "
            "<a href=\"tradeoff.csv\">tradeoff.csv</a>.</figcaption>\n</figure>")


def update_help_html(rows, meta, help_dir=HELP):
    horizon = [r for r in rows if r["family"] == "horizon"]
    mh = [r for r in rows if r["family"].startswith("multihillshade")]
    done = []
    html = (_chart_html(meta) + "\n<ul>\n" + "\n".join(
        f"<li>{_inline_html(v)}</li>" for v in verdict_lines(rows)) + "\n</ul>\n"
        "<p>Each peer against the defaults, and against the cheapest setting whose mean and "
        "p99 errors are both at most the peer's (time ratios from the same run):</p>\n"
        + md_table_html(ratio_table(rows)) + "\n<p>SECTORS, SECTOR_VALUE and RADIUS on both "
        "rasters (error of V):</p>\n" + md_table_html(series_table(horizon)))
    if set_html_block(os.path.join(help_dir, "horizon.html"), "chart", html):
        done.append("horizon.html")
    html = (_chart_html(meta) + "\n<p>SAMPLES with and without cast shadows on both rasters "
            "(error of V), beside the horizon technique's defaults:</p>\n"
            + md_table_html(series_table(mh + [r for r in horizon if r["default"]])))
    if set_html_block(os.path.join(help_dir, "multihillshade.html"), "chart", html):
        done.append("multihillshade.html")
    return done
