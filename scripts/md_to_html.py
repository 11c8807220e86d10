"""The Markdown the benchmarks write (help/tradeoff.md) as a plain HTML help page.

    python3 scripts/md_to_html.py help/tradeoff.md > tradeoff.html

Covers what scripts/tradeoff.py and scripts/paper_figures.py emit: headings, paragraphs,
"- " lists, pipe tables, images, links, `code`, **bold**, *italic*, and HTML blocks or comments
passed through. Only the standard library is used (no Markdown package on a bare QGIS).
"""
import html
import re
import sys

_CODE = re.compile(r"`([^`]+)`")
_IMG = re.compile(r"!\[([^\]]*)\]\(([^)\s]+)\)")
_LINK = re.compile(r"\[([^\]]+)\]\(([^)\s]+)\)")
_BOLD = re.compile(r"\*\*([^*]+)\*\*")
_ITALIC = re.compile(r"(?<![*\w])\*([^*\s][^*]*)\*(?![*\w])")


def inline(text, url=lambda u: u):
    """One line of Markdown text as HTML; ``url`` maps each link and image target."""
    codes = []

    def keep(m):
        codes.append(f"<code>{html.escape(m.group(1))}</code>")
        return f"\0{len(codes) - 1}\0"

    text = _CODE.sub(keep, text)
    text = html.escape(text, quote=False)
    text = _IMG.sub(lambda m: f'<img src="{html.escape(url(m.group(2)))}" '
                              f'alt="{html.escape(m.group(1))}">', text)
    text = _LINK.sub(lambda m: f'<a href="{html.escape(url(m.group(2)))}">{m.group(1)}</a>',
                     text)
    text = _BOLD.sub(r"<b>\1</b>", text)
    text = _ITALIC.sub(r"<i>\1</i>", text)
    return re.sub("\0(\\d+)\0", lambda m: codes[int(m.group(1))], text)


def _cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def render(markdown, title=None, url=lambda u: u, raw_html=lambda block: block):
    """A whole HTML document. ``url`` maps link and image targets; ``raw_html`` maps the HTML
    blocks passed through (so that their src/href can be mapped too)."""
    lines = markdown.splitlines()
    out, para, i = [], [], 0

    def flush():
        if para:
            out.append("<p>" + " ".join(inline(p, url) for p in para) + "</p>")
            para.clear()

    while i < len(lines):
        line = lines[i]
        s = line.strip()
        if not s:
            flush()
            i += 1
        elif s.startswith("<"):
            flush()
            block = []
            while i < len(lines) and lines[i].strip():
                block.append(lines[i])
                i += 1
            out.append(raw_html("\n".join(block)))
        elif re.match(r"#{1,6} ", s):
            flush()
            level = len(s) - len(s.lstrip("#"))
            text = s[level:].strip()
            title = title or text
            out.append(f"<h{level}>{inline(text, url)}</h{level}>")
            i += 1
        elif s.startswith("|") and i + 1 < len(lines) and re.match(r"^\|?[\s:|-]+\|?$",
                                                                    lines[i + 1].strip()):
            flush()
            rows = ["<table>", "<tr>" + "".join(f"<th>{inline(c, url)}</th>"
                                                for c in _cells(s)) + "</tr>"]
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append("<tr>" + "".join(f"<td>{inline(c, url)}</td>"
                                             for c in _cells(lines[i])) + "</tr>")
                i += 1
            out.append("\n".join(rows + ["</table>"]))
        elif re.match(r"[-*] ", s):
            flush()
            items = []
            while i < len(lines) and lines[i].strip():
                t = lines[i].strip()
                if re.match(r"[-*] ", t):
                    items.append(t[2:])
                elif items:
                    items[-1] += " " + t  # a wrapped item
                i += 1
            out.append("<ul>\n" + "\n".join(f"<li>{inline(t, url)}</li>" for t in items)
                       + "\n</ul>")
        else:
            para.append(s)
            i += 1
    flush()
    head = (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title or 'SkyShade')}</title>\n"
            "<style>body{font-family:sans-serif;max-width:60em;margin:auto;padding:1em}"
            "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #ccc;"
            "padding:2px 6px}img{max-width:100%}</style>\n</head>\n<body>\n")
    return head + "\n".join(out) + "\n</body>\n</html>\n"


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    with open(argv[0], encoding="utf-8") as f:
        sys.stdout.write(render(f.read()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
