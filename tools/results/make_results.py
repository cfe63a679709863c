#!/usr/bin/python3
"""Writes docs/results.md from its template and the campaigns' summaries.

  make_results.py TEMPLATE OUT RESULTS-DIR

A line `@@tables NAME EXPERIMENT [HEADING]@@` becomes the Markdown tables of EXPERIMENT from
RESULTS-DIR/NAME/summary.md (windhover-campaign --out), their headings at level HEADING
(default ###). A line `@@include FILE@@` becomes the text of RESULTS-DIR/FILE (a table a
script in tools/ wrote there). Every image the output links must exist. Deterministic: nothing but the template
and the summaries goes into the page.
"""

import os
import re
import sys


def sections(summary_path):
    """Experiment name -> list of its table sections (each a list of lines)."""
    with open(summary_path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    out = {}
    current = None
    for line in lines:
        m = re.match(r"^### (.+?), (MSE|MAX) of the tracking error", line)
        if m:
            current = []
            out.setdefault(m.group(1), []).append(current)
        if current is not None:
            current.append(line)
    return out


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    template, out_path, results = argv
    cache = {}
    with open(template, encoding="utf-8") as f:
        text = f.read().split("\n")
    out = []
    for n, line in enumerate(text, start=1):
        inc = re.fullmatch(r"@@include (\S+)@@", line)
        if inc:
            path = os.path.join(results, inc.group(1))
            if not os.path.exists(path):
                print(f"{template}:{n}: {path} missing", file=sys.stderr)
                return 2
            with open(path, encoding="utf-8") as f:
                out.extend(f.read().rstrip("\n").split("\n"))
            continue
        m = re.fullmatch(r"@@tables (\S+) (\S+)(?: (#+))?@@", line)
        if not m:
            if line.startswith("@@"):
                print(f"{template}:{n}: unknown directive {line!r}", file=sys.stderr)
                return 2
            out.append(line)
            continue
        name, experiment, level = m.group(1), m.group(2), m.group(3) or "###"
        path = os.path.join(results, name, "summary.md")
        if path not in cache:
            if not os.path.exists(path):
                print(f"{template}:{n}: {path} missing (run the campaign with --out)", file=sys.stderr)
                return 2
            cache[path] = sections(path)
        tables = cache[path].get(experiment)
        if not tables:
            print(f"{template}:{n}: no experiment {experiment!r} in {path}", file=sys.stderr)
            return 2
        for t in tables:
            body = list(t)
            body[0] = level + body[0][3:]
            while body and body[-1] == "":
                body.pop()
            out.extend(body)
            out.append("")
    page = "\n".join(out)
    base = os.path.dirname(out_path)
    for img in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", page):
        if not os.path.exists(os.path.join(base, img)):
            print(f"{out_path}: links {img}, which does not exist", file=sys.stderr)
            return 2
    with open(out_path, "w", encoding="utf-8") as f:
        f.write(page)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
