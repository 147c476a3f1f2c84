"""The Markdown the tool writes (report.md of run, paper and campaign), as HTML.

Only what those reports use: headings, paragraphs, `-` lists, pipe tables,
fenced code, `code`, **bold** and [links](url). Images named in the text
(![alt](file.png)) are embedded by the caller's `image` function.
"""
import html
import re

_INLINE = re.compile(r"`([^`]+)`|\*\*(.+?)\*\*|!\[([^\]]*)\]\(([^)]+)\)|\[([^\]]+)\]\(([^)]+)\)")


def inline(text, image=None):
    out, at = [], 0
    for m in _INLINE.finditer(text):
        out.append(html.escape(text[at:m.start()]))
        code, bold, alt, src, label, href = m.groups()
        if code is not None:
            out.append(f"<code>{html.escape(code)}</code>")
        elif bold is not None:
            out.append(f"<strong>{inline(bold, image)}</strong>")
        elif src is not None:
            url = image(src) if image else None
            out.append(f'<img alt="{html.escape(alt)}" src="{url}">' if url else html.escape(m.group(0)))
        else:
            out.append(f'<a href="{html.escape(href)}">{inline(label, image)}</a>')
        at = m.end()
    out.append(html.escape(text[at:]))
    return "".join(out)


def _cells(line):
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|"):
        line = line[:-1]
    return [c.strip() for c in line.split("|")]


def _table(lines, image):
    head, body = _cells(lines[0]), [_cells(x) for x in lines[2:]]
    th = "".join(f"<th>{inline(c, image)}</th>" for c in head)
    rows = "".join("<tr>" + "".join(f"<td>{inline(c, image)}</td>" for c in r) + "</tr>\n" for r in body)
    return f"<table>\n<thead><tr>{th}</tr></thead>\n<tbody>\n{rows}</tbody></table>"


def to_html(markdown, image=None):
    lines = markdown.splitlines()
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        if not line.strip():
            i += 1
        elif line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append("<pre>" + html.escape("\n".join(lines[i + 1:j])) + "</pre>")
            i = j + 1
        elif re.match(r"#{1,6} ", line):
            level = len(line) - len(line.lstrip("#"))
            out.append(f"<h{level}>{inline(line[level:].strip(), image)}</h{level}>")
            i += 1
        elif line.lstrip().startswith("|") and i + 1 < len(lines) and re.match(r"\s*\|?\s*:?-+", lines[i + 1]):
            j = i
            while j < len(lines) and lines[j].lstrip().startswith("|"):
                j += 1
            out.append(_table(lines[i:j], image))
            i = j
        elif re.match(r"\s*[-*] ", line):
            items = []
            while i < len(lines) and lines[i].strip():
                if re.match(r"\s*[-*] ", lines[i]):
                    items.append(lines[i].strip()[2:])
                else:  # a continuation of the item above
                    items[-1] += " " + lines[i].strip()
                i += 1
            out.append("<ul>" + "".join(f"<li>{inline(x, image)}</li>" for x in items) + "</ul>")
        else:
            j = i
            while j < len(lines) and lines[j].strip() and not re.match(r"#{1,6} |\s*[-*] |\s*\||```", lines[j]):
                j += 1
            j = max(j, i + 1)
            out.append("<p>" + inline(" ".join(x.strip() for x in lines[i:j]), image) + "</p>")
            i = j
    return "\n".join(out)
