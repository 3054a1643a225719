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
table). No number is typed by hand: the tables are the ones `glassbench report` wrote. Everything else in
the template is copied as it is.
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
                out.append(rest)
            return "\n".join(out).strip()
    sys.exit(f"{report_md}: no heading '{heading}'")


def expectations(results_json):
    data = json.load(open(results_json, encoding="utf-8"))
    lines = [f"    {e['summary']}" for e in data["expectations"]]
    lines.append(f"    {data['suite']}: {'PASSED' if data['passed'] else 'FAILED'}")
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
        if v:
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
