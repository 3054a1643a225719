#!/usr/bin/env python3
"""Fills a reproduction page template with tables from `glassbench run` folders.

Usage: scripts/reproduction_doc.py TEMPLATE.md.in RUNS_DIR > PAGE.md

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
"""
import json
import re
import sys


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


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    template, runs = sys.argv[1], sys.argv[2]
    for line in open(template, encoding="utf-8").read().split("\n"):
        m = re.fullmatch(r"\{\{table (\S+) \| (.+)\}\}", line.strip())
        e = re.fullmatch(r"\{\{expectations (\S+)\}\}", line.strip())
        v = re.fullmatch(r"\{\{verbatim (\S+)\}\}", line.strip())
        inc = re.fullmatch(r"\{\{include (\S+)(?: \| (.+))?\}\}", line.strip())
        mt = re.fullmatch(r"\{\{metrics (\S+) \| (.+)\}\}", line.strip())
        mo = re.fullmatch(r"\{\{metric-by-object (\S+) \| (\S+)\}\}", line.strip())
        if mt:
            print(metrics_table(f"{runs}/{mt.group(1)}/results.json", mt.group(2).split()))
        elif mo:
            print(metric_by_object(f"{runs}/{mo.group(1)}/results.json", mo.group(2)))
        elif v:
            text = open(f"{runs}/{v.group(1)}", encoding="utf-8").read().rstrip("\n")
            print("\n".join("    " + t for t in text.split("\n")))
        elif inc:
            path = f"{runs}/{inc.group(1)}" + (f"/{inc.group(2).strip()}" if inc.group(2) else "")
            print(open(path, encoding="utf-8").read().strip())
        elif m:
            print(section(f"{runs}/{m.group(1)}/report/report.md", m.group(2).strip()))
        elif e:
            print(expectations(f"{runs}/{e.group(1)}/results.json"))
        else:
            print(line)


if __name__ == "__main__":
    main()
