#!/usr/bin/python3
"""Writes docs/results.md from its template and the campaigns' summaries.

  make_results.py TEMPLATE OUT RESULTS-DIR

A line `@@tables NAME EXPERIMENT [HEADING]@@` becomes the Markdown tables of EXPERIMENT from
RESULTS-DIR/NAME/summary.md (windhover-campaign --out), their headings at level HEADING
(default ###).

A line `@@verdict NAME@@` becomes the table that sets the neural estimators against each
classic baseline (dob, rls) over the disturbed experiments of RESULTS-DIR/NAME/summary.json, a
line `@@stability NAME@@` the per-estimator stability check over all of NAME's flights.

Every image the output links must exist. Deterministic: nothing but the template and the
summaries goes into the page.
"""

import json
import math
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


BASELINES = ("dob", "rls")
DISTURBED = ("payload-step", "payload-sine", "wind-step", "wind-sine")


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def compare(a, b, key):
    """-1 if row a (neuro) is lower than row b by more than the noise, 1 if higher, else 0.
    Noise: twice the combined standard deviation over the seeds, and at least 1 % of the larger
    mean (flights without wind are deterministic: their spread is 0)."""
    ma, mb = a["mean"][key], b["mean"][key]
    tol = max(2.0 * math.hypot(a["sd"][key], b["sd"][key]), 0.01 * max(abs(ma), abs(mb)))
    if ma < mb - tol:
        return -1
    if ma > mb + tol:
        return 1
    return 0


def verdict_lines(summary):
    rows = {}
    for e in summary["experiments"]:
        for r in e["rows"]:
            rows[(e["name"], r["trajectory"], r["estimator"])] = r
    out = ["| experiment | neuro against | MSE_T: neuro better / equal / worse | neuro / baseline MSE_T "
           "(min .. max) | MSE_z: better / equal / worse | MAX_T: better / equal / worse |",
           "|---|---|---:|---:|---:|---:|"]
    for exp in DISTURBED:
        trajs = [t for (e, t, est) in rows if e == exp and est == "neuro"]
        if not trajs:
            raise KeyError(f"no neuro rows of {exp}")
        for base in BASELINES:
            counts = {k: [0, 0, 0] for k in ("mse_t", "mse_z", "max_t")}
            ratios = []
            for t in trajs:
                n, b = rows[(exp, t, "neuro")], rows[(exp, t, base)]
                for k in counts:
                    counts[k][compare(n, b, k) + 1] += 1
                ratios.append(n["mean"]["mse_t"] / b["mean"]["mse_t"])
            cell = lambda k: " / ".join(str(c) for c in counts[k])
            out.append(f"| {exp} | {base} | {cell('mse_t')} | {min(ratios):.2f} .. {max(ratios):.2f} | "
                       f"{cell('mse_z')} | {cell('max_t')} |")
    return out


def stability_lines(summary):
    acc = {}
    for e in summary["experiments"]:
        for r in e["rows"]:
            a = acc.setdefault(r["estimator"], {"flights": 0, "nonfinite": 0, "resets": 0, "max_t": 0.0,
                                               "experiments": set()})
            a["flights"] += r["runs"]
            a["nonfinite"] += r["non_finite_commands"]
            a["resets"] += r["estimator_resets"]
            a["max_t"] = max(a["max_t"], r["max"]["max_t"])
            a["experiments"].add(e["name"])
    out = ["| estimator | flights | non-finite rotor commands | estimator resets | largest MAX_T [m] |",
           "|---|---:|---:|---:|---:|"]
    for est, a in acc.items():
        out.append(f"| {est} | {a['flights']} | {a['nonfinite']} | {a['resets']} | {a['max_t']:.4f} |")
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
        d = re.fullmatch(r"@@(verdict|stability) (\S+)@@", line)
        if d:
            try:
                summary = load_json(os.path.join(results, d.group(2), "summary.json"))
                out.extend(verdict_lines(summary) if d.group(1) == "verdict" else stability_lines(summary))
            except (OSError, KeyError, ValueError) as err:
                print(f"{template}:{n}: {line}: {err}", file=sys.stderr)
                return 2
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
