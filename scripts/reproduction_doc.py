#!/usr/bin/env python3
"""Fills a reproduction page template with tables from `glassbench run` folders.

Usage: scripts/reproduction_doc.py TEMPLATE.md.in RUNS_DIR [--keep OLD_PAGE.md] > PAGE.md

Every template line of the form
    {{table RUN | HEADING}}
is replaced by the section of RUNS_DIR/RUN/report/report.md under the heading HEADING (its caption,
table and notes, up to the next heading), and every line
    {{expectations RUN}}
by the PASS/FAIL lines of RUNS_DIR/RUN/results.json, and every line
    {{verbatim PATH}}
by the text file RUNS_DIR/PATH as an indented block (a benchmark's output, as it printed it), every line
    {{include PATH}}  or  {{include RUN | FILE}}
by the text of RUNS_DIR/PATH or RUNS_DIR/RUN/FILE (what a script wrote from a run: a calibration, a
table), every line
    {{metrics RUN | METRIC [METRIC ...]}}
by a table of RUNS_DIR/RUN/results.json's metrics over all instances (object "all"), one row per
method, one column per metric (value and 95 % interval as results.json has them), and every line
    {{metric-by-object RUN | METRIC}}
by a table of one metric, one row per method, one column per object. No number is typed by hand: the tables are the ones `glassbench report` wrote (their figure links, which point into the run
folder, left out). Everything else in the template is copied as it is.

Each filled block stands between the comment lines `<!-- {{DIRECTIVE}} -->` and `<!-- end -->` (invisible
in rendered Markdown): they say where each number came from, and they let a page be regenerated from some
of its runs. With `--keep OLD_PAGE.md`, a directive whose run folder or file is missing from RUNS_DIR keeps
the block the old page has under the same directive (each one kept is named on stderr; a run folder
that is there without the file a directive reads counts as missing for it); one missing from
both is an error. So re-running one run and regenerating the page leaves the other runs' tables as they
were measured.
"""
import json
import os
import re
import sys

END_MARK = "<!-- end -->"


def section(report_md, heading):
    lines = open(report_md, encoding="utf-8").read().split("\n")
    for i, line in enumerate(lines):
        if re.match(r"^#+ ", line) and line.split(" ", 1)[1].strip() == heading:
            out = []
            for rest in lines[i + 1:]:
                if re.match(r"^#+ ", rest):
                    break
                # The report's figures live in its run folder, not beside the page: left out (the
                # table under "Data of ..." holds the same numbers).
                if rest.startswith("![") and "](figures/" in rest:
                    continue
                out.append(rest)
            return "\n".join(out).strip()
    sys.exit(f"{report_md}: no heading '{heading}'")


def expectations(results_json):
    data = json.load(open(results_json, encoding="utf-8"))
    lines = [f"    {e['summary']}" for e in data["expectations"]]
    lines.append(f"    {data['suite']}: {'PASSED' if data['passed'] else 'FAILED'}")
    return "\n".join(lines)


def fmt(m):
    text = f"{m['value']:.4g}"
    if m.get("ci"):
        text += f" [{m['ci'][0]:.3g}, {m['ci'][1]:.3g}]"
    return text


def metric_rows(results_json):
    data = json.load(open(results_json, encoding="utf-8"))
    methods = list(dict.fromkeys(m["method"] for m in data["metrics"]))
    return methods, {(m["method"], m["object"], m["metric"]): m for m in data["metrics"]}


def metrics_table(results_json, names):
    methods, by = metric_rows(results_json)
    for name in names:
        if not any(k[2] == name for k in by):
            sys.exit(f"{results_json}: no metric '{name}'")
    lines = ["| method | " + " | ".join(names) + " |", "| --- |" + " ---: |" * len(names)]
    for method in methods:
        cells = [fmt(by[(method, "all", n)]) if (method, "all", n) in by else "" for n in names]
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def metric_by_object(results_json, name):
    methods, by = metric_rows(results_json)
    objects = list(dict.fromkeys(k[1] for k in by if k[2] == name and k[1] != "all"))
    if not objects:
        sys.exit(f"{results_json}: no metric '{name}' by object")
    lines = [f"| method ({name}) | " + " | ".join(objects) + " |",
             "| --- |" + " ---: |" * len(objects)]
    for method in methods:
        cells = [fmt(by[(method, o, name)]) if (method, o, name) in by else "" for o in objects]
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


DIRECTIVE = re.compile(r"\{\{(table|expectations|verbatim|include|metrics|metric-by-object) (\S+)(?: \| (.+))?\}\}")


def source_of(kind, name, arg, runs):
    """The file a directive reads from RUNS_DIR."""
    run = f"{runs}/{name}"
    if kind in ("metrics", "metric-by-object", "expectations"):
        return f"{run}/results.json"
    if kind == "include" and arg:
        return f"{run}/{arg.strip()}"
    if kind == "table":
        return f"{run}/report/report.md"
    return run


def expand(kind, name, arg, runs):
    """The block of one directive, from RUNS_DIR."""
    path = source_of(kind, name, arg, runs)
    if kind == "metrics":
        return metrics_table(path, arg.split())
    if kind == "metric-by-object":
        return metric_by_object(path, arg.strip())
    if kind == "verbatim":
        text = open(path, encoding="utf-8").read().rstrip("\n")
        return "\n".join("    " + t for t in text.split("\n"))
    if kind == "include":
        return open(path, encoding="utf-8").read().strip()
    if kind == "table":
        return section(path, arg.strip())
    return expectations(path)


def kept_blocks(page):
    """The blocks of a page this script wrote: {directive: text}."""
    blocks, current, lines = {}, None, []
    for number, line in enumerate(open(page, encoding="utf-8").read().split("\n"), 1):
        start = re.fullmatch(r"<!-- (\{\{.+\}\}) -->", line)
        if current is None and start:
            current, lines = start.group(1), []
        elif current is not None and line == END_MARK:
            blocks[current] = "\n".join(lines)
            current = None
        elif current is not None:
            if start:
                sys.exit(f"{page}:{number}: block '{current}' has no '{END_MARK}' before the next one")
            lines.append(line)
    if current is not None:
        sys.exit(f"{page}: block '{current}' has no '{END_MARK}'")
    return blocks


def main():
    args = sys.argv[1:]
    keep = None
    if len(args) == 4 and args[2] == "--keep":
        keep = args[3]
        args = args[:2]
    if len(args) != 2:
        sys.exit(__doc__)
    template, runs = args
    old = kept_blocks(keep) if keep else {}
    for line in open(template, encoding="utf-8").read().split("\n"):
        d = DIRECTIVE.fullmatch(line.strip())
        if not d:
            print(line)
            continue
        kind, name, arg = d.groups()
        directive = line.strip()
        if os.path.exists(source_of(kind, name, arg, runs)):
            block = expand(kind, name, arg, runs)
        elif directive in old:
            block = old[directive]
            print(f"kept from {keep}: {directive}", file=sys.stderr)
        else:
            sys.exit(f"{template}: {directive}: no {source_of(kind, name, arg, runs)}"
                     + (f", and {keep} has no such block" if keep else " (--keep OLD_PAGE keeps an old page's)"))
        print(f"<!-- {directive} -->")
        print(block)
        print(END_MARK)


if __name__ == "__main__":
    main()
