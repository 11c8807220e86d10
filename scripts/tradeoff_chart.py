"""The time-against-error chart of `make bench`'s tradeoff (help/images/tradeoff.png)."""
import os

from tradeoff_compare import CHARTED, default_row, short_label
from tradeoff_scoring import DEMS
from tradeoff_skyshade import DEFAULT_SECTORS


STYLE = {
    "horizon": dict(color="#1f5fbf", marker="o", label="skyshade:horizon, centre ray, SECTORS 4..256"),
    "horizon-sub": dict(color="#5b8fe0", marker="s", label="skyshade:horizon, mean/max of 4 sub-rays"),
    "horizon-radius": dict(color="#8fb3ee", marker="v", label="skyshade:horizon, SECTORS {radius_sectors}, fixed RADIUS"),
    "multihillshade": dict(color="#2a9d3f", marker="^", label="skyshade:multihillshade, shadows on, SAMPLES 25..529"),
    "multihillshade-noshadow": dict(color="#8fd19e", marker="^", label="skyshade:multihillshade, shadows off"),
    "rvt": dict(color="#e07b00", marker="P", label="RVT sky_view_factor (SVF)"),
    "saga": dict(color="#c0392b", marker="D", label="SAGA Sky View Factor (slope-aware: V)"),
    "grass": dict(color="#7d3c98", marker="X", label="GRASS r.horizon -> SVF"),
    "gdal": dict(color="#555555", marker="*", label="GDAL multidirectional hillshade (no horizons)"),
}


def _sectors_of(rows, keep):
    """The SECTORS of the rows kept, as the chart's legend names them ('48', or '32/48' if a
    run mixed them); the plugin's default when no row says."""
    got = sorted({int(float(r["sectors"])) for r in rows
                  if keep(r) and r.get("sectors") not in (None, "")})
    return "/".join(str(v) for v in got) or str(DEFAULT_SECTORS)


def _style_key(r):
    if r["family"] == "horizon":
        if r.get("radius") is not None:
            return "horizon-radius"
        return "horizon" if r.get("sector_value") == "centre" else "horizon-sub"
    return r["family"]


def plot(rows, path, notes):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(22, 11.5))
    panels = [("V", "mae"), ("V", "p99"), ("SVF", "mae"), ("SVF", "p99")]
    qname = {"V": "diffuse sky shade V", "SVF": "sky-view factor (visible-sky fraction)"}
    mname = {"mae": "mean absolute error", "p99": "99th percentile of |error|"}
    for i, dem in enumerate(DEMS):
        for j, (q, metric) in enumerate(panels):
            ax = axes[i, j]
            pts = [r for r in rows if r["dem"] == dem["key"] and r["quantity"] == q]
            if not pts:
                ax.set_visible(False)
                continue
            for key, st in STYLE.items():
                sel = [r for r in pts if _style_key(r) == key]
                if not sel:
                    continue
                if key in ("horizon", "multihillshade", "multihillshade-noshadow"):
                    sel = sorted(sel, key=lambda r: r.get("sectors") or r.get("samples"))
                    ax.plot([max(r[metric], 1e-6) for r in sel], [r["time_s"] for r in sel],
                            "-" if key != "multihillshade-noshadow" else "--",
                            color=st["color"], lw=1, alpha=0.7)
                ax.scatter([max(r[metric], 1e-6) for r in sel], [r["time_s"] for r in sel],
                           color=st["color"], marker=st["marker"], s=46, zorder=3,
                           edgecolor="none")
                for r in sel:
                    ax.annotate(short_label(r), (max(r[metric], 1e-6), r["time_s"]), fontsize=6.5,
                                xytext=(3, 3), textcoords="offset points", color=st["color"])
            front = sorted([r for r in pts if r.get(f"pareto_{metric}")],
                           key=lambda r: r["time_s"])
            if front:
                xs, ys = [], []
                for r in front:
                    if xs:
                        xs.append(xs[-1])
                        ys.append(r["time_s"])
                    xs.append(max(r[metric], 1e-6))
                    ys.append(r["time_s"])
                ax.plot(xs, ys, color="black", lw=0.8, ls=":", zorder=2)
                ax.scatter([max(r[metric], 1e-6) for r in front], [r["time_s"] for r in front],
                           s=130, facecolor="none", edgecolor="black", lw=0.8, zorder=4)
            d = default_row(rows, dem["key"], q)
            if d is not None:
                ax.scatter([max(d[metric], 1e-6)], [d["time_s"]], s=320, marker="*",
                           facecolor="gold", edgecolor="black", zorder=5)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.grid(True, which="both", alpha=0.25)
            ax.set_xlabel(f"{mname[metric]} of {q}")
            if j == 0 or j == 2:
                ax.set_ylabel("wall time (s)")
            ax.set_title(f"{dem['title']}\n{qname[q]}: {mname[metric]}", fontsize=9.5)
    from matplotlib.lines import Line2D
    present = {_style_key(r) for r in rows if r["quantity"] in CHARTED}
    # the legend names the settings of the rows charted (the CSV's), never a constant
    default_sectors = _sectors_of(rows, lambda r: r["family"] == "horizon" and r["default"])
    radius_sectors = _sectors_of(rows, lambda r: _style_key(r) == "horizon-radius")
    handles = [Line2D([], [], color=st["color"], marker=st["marker"], ls="none", markersize=7,
                      label=st["label"].format(radius_sectors=radius_sectors))
               for key, st in STYLE.items() if key in present]
    handles += [Line2D([], [], marker="o", ls=":", color="black", markerfacecolor="none",
                       markersize=10, label="Pareto front (per panel)"),
                Line2D([], [], marker="*", ls="none", markersize=15, markerfacecolor="gold",
                       markeredgecolor="black", label=f"skyshade:horizon defaults (SECTORS {default_sectors})")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8.5, frameon=False,
               bbox_to_anchor=(0.5, 0.065))
    import textwrap
    wrapped = [w for n in notes for w in textwrap.wrap(n, 200, subsequent_indent="  ")]
    fig.text(0.01, 0.005, "\n".join(wrapped), fontsize=7.6, va="bottom", family="monospace")
    fig.suptitle("SkyShade: wall time against error on real DEMs (lower left is better; "
                 "dotted: Pareto front; star: skyshade:horizon defaults)", fontsize=12)
    fig.tight_layout(rect=(0, 0.17, 1, 0.96))
    save_compact(fig, path, 90)
    plt.close(fig)


def save_compact(fig, path, dpi):
    """savefig, then (when Pillow is there: matplotlib depends on it) a 256-colour palette PNG,
    a third of the size of matplotlib's RGBA one."""
    import io
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    try:
        from PIL import Image
    except ImportError:
        with open(path, "wb") as f:
            f.write(buf.getvalue())
        return
    buf.seek(0)
    Image.open(buf).convert("RGB").quantize(colors=256).save(path, optimize=True)
