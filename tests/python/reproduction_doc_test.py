#!/usr/bin/env python3
"""scripts/reproduction_doc.py: blocks filled from run folders between their markers, and --keep taking a
block from the old page only where its run is missing."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "reproduction_doc.py")

TEMPLATE = """# Page

Intro text.

{{expectations a}}

{{table a | Success}}

{{metrics b | success_rate}}

The end.
"""


def write_run(root, name, success, passed=True):
    os.makedirs(f"{root}/{name}/report", exist_ok=True)
    with open(f"{root}/{name}/report/report.md", "w", encoding="utf-8") as f:
        f.write(f"# Report\n\n## Success\n\nCaption.\n\n| x | y |\n| --- | ---: |\n| s | {success} |\n\n"
                "![plot](figures/s.svg)\n\n## Other\n\nnot this\n")
    results = {"suite": name, "passed": passed,
               "expectations": [{"summary": f"PASS success >= 0.5 ({success})"}],
               "metrics": [{"method": "m", "object": "all", "metric": "success_rate",
                            "value": success, "ci": [success - 0.1, success + 0.05]}]}
    with open(f"{root}/{name}/results.json", "w", encoding="utf-8") as f:
        json.dump(results, f)


def run(template, runs, *extra):
    return subprocess.run([sys.executable, SCRIPT, template, runs, *extra], capture_output=True,
                          text=True)


class ReproductionDoc(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        self.template = f"{self.root}/page.md.in"
        with open(self.template, "w", encoding="utf-8") as f:
            f.write(TEMPLATE)
        self.runs = f"{self.root}/runs"
        write_run(self.runs, "a", 0.75)
        write_run(self.runs, "b", 0.5)

    def tearDown(self):
        self.dir.cleanup()

    def fill(self, *extra):
        out = run(self.template, self.runs, *extra)
        self.assertEqual(out.returncode, 0, out.stderr)
        return out

    def test_blocks_stand_between_their_markers_and_the_rest_is_copied(self):
        page = self.fill().stdout
        self.assertIn("Intro text.\n\n<!-- {{expectations a}} -->\n    PASS success >= 0.5 (0.75)\n"
                      "    a: PASSED\n<!-- end -->\n", page)
        self.assertIn("<!-- {{table a | Success}} -->\nCaption.\n\n| x | y |\n| --- | ---: |\n| s | 0.75 |"
                      "\n<!-- end -->\n", page)  # the figure link left out, the next section not taken
        self.assertIn("| m | 0.5 [0.4, 0.55] |\n<!-- end -->\n\nThe end.\n", page)

    def test_keep_takes_only_the_missing_runs_blocks_from_the_old_page(self):
        old = f"{self.root}/old.md"
        with open(old, "w", encoding="utf-8") as f:
            f.write(self.fill().stdout)
        # Run a measured again with another value; run b gone: its block is the old page's.
        write_run(self.runs, "a", 0.25)
        os.rename(f"{self.runs}/b", f"{self.root}/b_elsewhere")
        out = self.fill("--keep", old)
        self.assertIn("| s | 0.25 |", out.stdout)
        self.assertNotIn("| s | 0.75 |", out.stdout)
        self.assertIn("| m | 0.5 [0.4, 0.55] |", out.stdout)
        self.assertEqual(out.stderr.strip(), f"kept from {old}: {{{{metrics b | success_rate}}}}")
        # Regenerating from the regenerated page with nothing re-run gives it back unchanged.
        again = f"{self.root}/again.md"
        with open(again, "w", encoding="utf-8") as f:
            f.write(out.stdout)
        os.rename(f"{self.runs}/a", f"{self.root}/a_elsewhere")
        self.assertEqual(self.fill("--keep", again).stdout, out.stdout)

    def test_keep_takes_a_block_whose_file_is_missing_from_a_run_that_is_there(self):
        # Run b re-run in part: its folder is there, its results.json not (an analysis not re-made).
        old = f"{self.root}/old.md"
        with open(old, "w", encoding="utf-8") as f:
            f.write(self.fill().stdout)
        os.remove(f"{self.runs}/b/results.json")
        out = self.fill("--keep", old)
        self.assertIn("| m | 0.5 [0.4, 0.55] |", out.stdout)
        self.assertEqual(out.stderr.strip(), f"kept from {old}: {{{{metrics b | success_rate}}}}")
        out = run(self.template, self.runs)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn("b/results.json", out.stderr)

    def test_a_missing_run_without_an_old_block_is_an_error_naming_the_directive(self):
        os.rename(f"{self.runs}/b", f"{self.root}/b_elsewhere")
        out = run(self.template, self.runs)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn("{{metrics b | success_rate}}: no ", out.stderr)
        old = f"{self.root}/old.md"
        with open(old, "w", encoding="utf-8") as f:
            f.write("<!-- {{expectations a}} -->\n    PASS\n<!-- end -->\n")
        out = run(self.template, self.runs, "--keep", old)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn("has no such block", out.stderr)

    def test_an_unterminated_block_in_the_old_page_is_an_error_with_its_line(self):
        old = f"{self.root}/old.md"
        with open(old, "w", encoding="utf-8") as f:
            f.write("text\n<!-- {{metrics b | success_rate}} -->\n| m |\n<!-- {{table a | Success}} -->\n")
        out = run(self.template, self.runs, "--keep", old)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn(f"{old}:4: block '{{{{metrics b | success_rate}}}}' has no '<!-- end -->'", out.stderr)


if __name__ == "__main__":
    unittest.main()
