"""The Python examples of docs/python.md and of the README's "Python"
section, run as written: every ```python block in order, in one namespace,
in a fresh directory that has the tree's problems/ (the examples write
work/... and read it back). docs/python.md uses pandas: skipped, saying so,
where pandas is not installed (CI installs python3-pandas); its scipy and
matplotlib blocks are skipped one by one where those are not installed
(CI: python3-scipy, python3-matplotlib)."""

import contextlib
import io
import os
import re
import shutil
import tempfile
import unittest

SRC = os.environ.get("EEH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

try:
    import pandas  # noqa: F401
except ImportError:
    pandas = None
OPTIONAL = {}
for _m in ("scipy", "matplotlib"):
    try:
        OPTIONAL[_m] = __import__(_m) is not None
    except ImportError:
        OPTIONAL[_m] = False


def needs(code):
    """The optional modules a block imports that are not installed."""
    return [m for m, ok in OPTIONAL.items() if not ok and re.search(r"^\s*(import|from) %s\b" % m, code, re.M)]


def blocks(path):
    with open(path) as f:
        text = f.read()
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def run_blocks(test, name, code):
    """Run the blocks in order in one namespace in a fresh directory with
    problems/; returns what they printed."""
    d = tempfile.mkdtemp(prefix="eeh-py-docs-")
    old = os.getcwd()
    try:
        os.symlink(os.path.join(os.path.abspath(SRC), "problems"), os.path.join(d, "problems"))
        os.chdir(d)
        ns = {}
        out = io.StringIO()
        for i, c in enumerate(code):
            if needs(c):
                print("%s block %d skipped: %s not installed" % (name, i + 1, ", ".join(needs(c))))
                continue
            with contextlib.redirect_stdout(out):
                try:
                    exec(compile(c, "%s block %d" % (name, i + 1), "exec"), ns)
                except Exception as e:
                    test.fail("%s block %d: %r\n%s" % (name, i + 1, e, c))
        return out.getvalue()
    finally:
        os.chdir(old)
        shutil.rmtree(d)


class DocsPython(unittest.TestCase):
    def test_readme_examples_run(self):
        with open(os.path.join(SRC, "README.md")) as f:
            readme = f.read()
        section = readme[readme.index("\n## Python\n"):]
        section = section[: section.index("\n## ", 1)]
        code = re.findall(r"^```python\n(.*?)^```", section, flags=re.S | re.M)
        self.assertEqual(len(code), 1)
        run_blocks(self, "README.md", code)

    @unittest.skipIf(pandas is None, "pandas not installed: docs/python.md examples not run")
    def test_examples_run(self):
        code = blocks(os.path.join(SRC, "docs", "python.md"))
        self.assertGreaterEqual(len(code), 6)
        text = run_blocks(self, "docs/python.md", code)
        # what the examples' comments promise
        self.assertIn("allowed [0, 150] m/s", text)
        self.assertIn("['t [s]', 'x_front [m]', 'z_rail [m]']", text)
        self.assertIn("\nTrue\n", text)  # the journal: pandas reads as many rows as load_journal
        m = re.search(r"scipy: EI (\S+) N m\^2, PAF (\S+); eeh optimize: EI (\S+) N m\^2, PAF (\S+)", text)
        if OPTIONAL["scipy"]:
            # one answer per problem: a scipy loop over Case.simulate() on the
            # model of the study's answer (two-way) finds the optimum eeh
            # optimize reports, within the study's own [check] tolerances
            # (x_tol_rel, f_tol_rel = 1e-3 in problems/fig10b_ei_peak.ini)
            self.assertIsNotNone(m, text)
            ei, paf, ei_opt, paf_opt = map(float, m.groups())
            self.assertLess(abs(ei - ei_opt), 1e-3 * ei_opt)
            self.assertLess(abs(paf - paf_opt), 1e-3 * paf_opt)
        if OPTIONAL["matplotlib"]:
            m = re.search(r"tip/rail rms velocity ratio (\S+)", text)
            self.assertIsNotNone(m, text)
            self.assertGreater(float(m.group(1)), 1.0)  # the lever amplifies the rail's motion


if __name__ == "__main__":
    unittest.main()
