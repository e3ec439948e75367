"""Tests of the Python module python/eeh (ctypes over libeeh.so), run by
ctest as `python3 -m unittest` with PYTHONPATH=python and EEH_LIBRARY = the
built libeeh.so; EEH_BIN is the built command, EEH_SOURCE_DIR the tree.

References: the shifted Rastrigin function of run.kind = analytic
(src/sim/evaluate.c: f = dx^2 + dy^2 + 10 (2 - cos 2 pi dx - cos 2 pi dy),
dx = x - 0.3, dy = y + 0.7) in closed form, and the command line itself:
the module must return exactly what `eeh simulate --json -` prints for the
same problem and overrides. numpy / pandas parts are skipped when absent."""

import errno
import json
import math
import warnings
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest
import _thread

import eeh

SRC = os.environ.get("EEH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("EEH_BIN", os.path.join(SRC, "build", "eeh"))
TINY = os.path.join(SRC, "tests", "problems", "tiny.ini")
RASTRIGIN = os.path.join(SRC, "problems", "analytic-rastrigin.ini")

try:
    import numpy
except ImportError:
    numpy = None
try:
    import pandas
except ImportError:
    pandas = None


def rastrigin(x, y):
    dx, dy = x - 0.3, y + 0.7
    return dx * dx + dy * dy + 10.0 * (2.0 - math.cos(2 * math.pi * dx) - math.cos(2 * math.pi * dy))


def cli_json(*args):
    out = subprocess.run([BIN, *args], check=True, stdout=subprocess.PIPE).stdout
    return json.loads(out)


def without_wall_time(summary):
    return {k: v for k, v in summary.items() if k != "wall_time"}


class Library(unittest.TestCase):
    def test_version_is_the_commands(self):
        out = subprocess.run([BIN, "--version"], check=True, stdout=subprocess.PIPE, text=True).stdout
        self.assertEqual(out.splitlines()[0], "eeh " + eeh.version())  # then the backends line
        self.assertTrue(os.path.exists(eeh.library_path()))

    def test_keys_and_figures_are_the_registry(self):
        self.assertEqual(eeh.keys(), cli_json("keys", "--json"))
        self.assertEqual(eeh.figures(), cli_json("figures", "--json"))
        names = [f["name"] for f in eeh.figures()]
        self.assertIn("paf", names)
        self.assertIn("force_increase", names)
        summary = eeh.simulate(set={"run.kind": "analytic"})["summary"]
        self.assertEqual(sorted(names), sorted(summary))


class Simulate(unittest.TestCase):
    def test_analytic_closed_form(self):
        for x, y in [(1.3, -0.7), (0.3, -0.7), (-1.25, 2.5)]:
            d = eeh.simulate(set={"run.kind": "analytic", "analytic.x": x, "analytic.y": y})
            # closed form, to rounding (|f| <= 1e2 here)
            self.assertAlmostEqual(d["summary"]["analytic_f"], rastrigin(x, y), delta=1e-12)
            self.assertEqual(d["params"]["analytic.x"], x)  # set as text with repr: exact

    def test_same_as_the_command_line(self):
        sets = {"vehicle.speed": 50.0, "solver.integrator": "cvode"}
        mine = eeh.simulate(TINY, set=sets)
        cli = cli_json("simulate", TINY, "--set", "vehicle.speed=50.0", "--set", "solver.integrator=cvode",
                       "--json", "-", "--out", tempfile.mkdtemp(prefix="eeh-py-cli-"))
        self.assertEqual(without_wall_time(mine["summary"]), without_wall_time(cli["summary"]))
        self.assertEqual(mine["params"], cli["params"])
        self.assertEqual(mine["units"], cli["units"])
        self.assertEqual(mine["params"]["vehicle.speed"], 50.0)
        self.assertEqual(mine["integrator"], "cvode")

    def test_trace_written_and_loaded(self):
        d = tempfile.mkdtemp(prefix="eeh-py-sim-")
        try:
            s = eeh.simulate(TINY, out=d)
            with open(os.path.join(d, "summary.json")) as f:
                self.assertEqual(json.load(f)["params"], s["params"])
            tr = eeh.load_trace(os.path.join(d, "trace.csv"))
            with open(os.path.join(d, "trace.csv")) as f:
                rows = sum(1 for _ in f) - 1
            self.assertEqual(len(tr), rows)
            self.assertGreater(rows, 10)
            self.assertEqual(tr.units["t"], "s")
            self.assertEqual(tr.units["F_w1"], "N")
            self.assertEqual(tr["t"][0], 0.0)
            # the static wheel load is where the trace starts (moving static equilibrium)
            self.assertAlmostEqual(tr["F_w1"][0], s["summary"]["static_wheel_load"], delta=1.0)
            if numpy is not None:
                self.assertIsInstance(tr["t"], numpy.ndarray)
                self.assertTrue(numpy.all(numpy.diff(tr["t"]) > 0))
            if pandas is not None:
                df = tr.to_pandas()
                self.assertEqual(len(df), rows)
                self.assertEqual(df.attrs["units"]["F_w1"], "N")
        finally:
            shutil.rmtree(d)

    def test_run_gives_summary_and_trace(self):
        s, tr = eeh.run(TINY, set={"vehicle.speed": 40.0})
        d = tempfile.mkdtemp(prefix="eeh-py-run-")
        try:
            s2 = eeh.simulate(TINY, set={"vehicle.speed": 40.0}, out=d)
            tr2 = eeh.load_trace(os.path.join(d, "trace.csv"))
        finally:
            shutil.rmtree(d)
        self.assertEqual(without_wall_time(s["summary"]), without_wall_time(s2["summary"]))
        self.assertEqual(tr.columns, tr2.columns)
        self.assertEqual(tr.units, tr2.units)
        for c in tr:
            self.assertEqual(list(tr[c]), list(tr2[c]))

    def test_bad_input(self):
        with self.assertRaises(eeh.InputError) as e:
            eeh.simulate(set={"vehicle.no_such_key": 1})
        self.assertEqual(e.exception.status, 1)
        self.assertIn("no_such_key", str(e.exception))
        with self.assertRaises(eeh.InputError) as e:
            eeh.simulate(set={"vehicle.speed": -1})
        self.assertIn("vehicle.speed", str(e.exception))
        with self.assertRaises(eeh.InputError):
            eeh.simulate(set={"solver.integrator": "euler"})
        # a missing file is the OSError Python programs expect, not an EehError
        missing = os.path.join(SRC, "no", "such", "problem.ini")
        for call in (lambda: eeh.simulate(missing), lambda: eeh.Case(missing), lambda: eeh.optimize("no_such_name")):
            with self.assertRaises(FileNotFoundError) as e:
                call()
            self.assertIsInstance(e.exception, OSError)
            self.assertNotIsInstance(e.exception, eeh.EehError)
            self.assertEqual(e.exception.errno, errno.ENOENT)
        self.assertEqual(e.exception.filename, "no_such_name")
        with self.assertRaises(eeh.InputError):
            eeh.simulate(os.path.join(SRC, "tests", "problems", "bad_key.ini"))


class CaseApi(unittest.TestCase):
    def test_get_set_round_trip(self):
        with eeh.Case() as c:
            v = 12345.678901234567
            c["lever.EI"] = v
            self.assertEqual(c["lever.EI"], v)
            c.set("solver.integrator", "cvode")
            self.assertEqual(c["solver.integrator"], "cvode")
            c.set("irregularity.seed", 7)
            self.assertEqual(c["irregularity.seed"], 7.0)
            p = c.params()
            self.assertEqual(p["lever.EI"], v)
            self.assertEqual(len(p), len(eeh.keys()))
            with self.assertRaises(eeh.InputError):
                c.set("study.algorithm", "GN_DIRECT_L")  # a study setting, not a model key
            self.assertEqual(c["lever.EI"], v)  # a refused set changes nothing

    def test_nul_and_alias(self):
        # issue 20 item 19: an embedded NUL is refused (C read "vehicle.speed"
        # and set it); an alias reads in its own unit from get as from the
        # number (180 km/h = 50 m/s; get gave "50")
        with eeh.Case() as c:
            before = c.get("vehicle.speed")
            with self.assertRaises(eeh.InputError) as cm:
                c.set("vehicle.speed\0x", 1)
            self.assertIn("NUL", str(cm.exception))
            self.assertEqual(c.get("vehicle.speed"), before)  # unchanged (it was set to 1 m/s)
            with self.assertRaises(eeh.InputError):
                c.set("vehicle.speed", "1\0 0")
            c.set("vehicle.speed_kmh", 252)
            self.assertAlmostEqual(c.get("vehicle.speed"), 70.0, places=12)
            self.assertAlmostEqual(c.get("vehicle.speed_kmh"), 252.0, places=9)

    def test_closed_case(self):
        c = eeh.Case()
        c.close()
        with self.assertRaises(ValueError):
            c.simulate()


class Optimize(unittest.TestCase):
    def test_rastrigin_optimum_and_its_tables(self):
        d = tempfile.mkdtemp(prefix="eeh-py-opt-")
        try:
            r = eeh.optimize(RASTRIGIN, out=d)
            x = r["optimum"]["x"]
            # global minimum of the shifted Rastrigin: (0.3, -0.7), f = 0;
            # tolerances of the problem's [check] section (x 1e-5, f 1e-8)
            self.assertAlmostEqual(x["analytic.x"], 0.3, delta=1e-5)
            self.assertAlmostEqual(x["analytic.y"], -0.7, delta=1e-5)
            self.assertLess(abs(r["optimum"]["objective"]["value"]), 1e-8)
            with open(os.path.join(d, "report.json")) as f:
                self.assertEqual(json.load(f), r)

            h = eeh.load_history(os.path.join(d, "history.csv"))
            self.assertEqual(h.units.get("analytic.x"), "1")
            best = list(h["best_so_far"])
            self.assertTrue(all(b2 <= b1 for b1, b2 in zip(best, best[1:])))  # minimised: never rises
            self.assertAlmostEqual(min(h["analytic_f"]), r["optimum"]["objective"]["value"], delta=1e-15)

            j = eeh.load_journal(os.path.join(d, "journal-optimize.tsv"))
            self.assertEqual(j.meta["command"], "optimize")
            self.assertEqual(j.meta["problem"], "analytic-rastrigin")
            self.assertEqual(j.meta["variables"], ["analytic.x", "analytic.y"])
            self.assertEqual(set(j["status"]), {"ok"})
            self.assertEqual(j.units["paf"], "1")
            # every simulation is journaled; each row's figure is the closed form at its design
            for xi, yi, fi in list(zip(j["analytic.x"], j["analytic.y"], j["analytic_f"]))[:50]:
                self.assertAlmostEqual(fi, rastrigin(xi, yi), delta=1e-9)
            self.assertAlmostEqual(min(j["analytic_f"]), r["optimum"]["objective"]["value"], delta=1e-15)
            if pandas is not None:
                df = pandas.DataFrame(j)
                self.assertEqual(len(df), len(j))
                self.assertEqual(df["analytic_f"].idxmin(), int(numpy.argmin(j["analytic_f"])))
        finally:
            shutil.rmtree(d)

    def test_overrides_reach_the_study_and_nothing_is_left_behind(self):
        tmp = tempfile.mkdtemp(prefix="eeh-py-tmp-")
        old = os.environ.get("TMPDIR")
        os.environ["TMPDIR"] = tmp
        try:
            # analytic.x is a design variable; the override of a model key
            # outside the variables reaches the base parameters
            r = eeh.optimize(RASTRIGIN, set={"vehicle.speed": 40.0})
            self.assertEqual(r["optimum"]["x"].keys(), {"analytic.x", "analytic.y"})
            self.assertEqual(os.listdir(tmp), [])  # out=None: the temporary directory is gone
            # the overrides enter the problem hash (a journal or `eeh check`
            # of the plain file does not pass for the changed problem) ...
            plain = eeh.optimize(RASTRIGIN)
            self.assertNotEqual(r["problem"]["hash"], plain["problem"]["hash"])
            # ... and without overrides the report is the command's
            out = tempfile.mkdtemp(prefix="eeh-py-cli-", dir=tmp)
            subprocess.run([BIN, "optimize", RASTRIGIN, "--out", out, "--quiet"], check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(out, "report.json")) as f:
                cli = json.load(f)
            self.assertEqual(plain["problem"]["hash"], cli["problem"]["hash"])
            self.assertEqual(plain["optimum"], cli["optimum"])
            with self.assertRaises(eeh.InputError):
                eeh.optimize(RASTRIGIN, set={"vehicle.speed": "fast"})
        finally:
            if old is None:
                del os.environ["TMPDIR"]
            else:
                os.environ["TMPDIR"] = old
            shutil.rmtree(tmp)

    def test_ctrl_c_stops_a_study_cleanly(self):
        d = tempfile.mkdtemp(prefix="eeh-py-int-")
        try:
            # a scan of 400 track runs (several s each on 2 cores... at least 40 s in all)
            p = os.path.join(d, "slow.ini")
            with open(p, "w") as f:
                f.write("[eeh]\nmount = none\n[irregularity]\nkind = none\n[solver]\nduration = 0.2\n"
                        "[variable vehicle.speed]\nlower = 20\nupper = 80\n[objective]\nmaximize = force_max\n"
                        "[scan]\npoints = 400\n[study]\nthreads = 1\n")
            out = os.path.join(d, "out")
            timer = threading.Timer(1.5, _thread.interrupt_main)  # Ctrl-C after 1.5 s
            t0 = time.monotonic()
            timer.start()
            with self.assertRaises(KeyboardInterrupt) as e:
                eeh.scan(p, out=out)
            elapsed = time.monotonic() - t0
            self.assertIn("resume=True", str(e.exception))
            self.assertLess(elapsed, 30.0)  # stopped at the next evaluation, not after 400
            with open(os.path.join(out, "scan.json")) as f:
                self.assertTrue(json.load(f)["interrupted"])
            j = eeh.load_journal(os.path.join(out, "journal-scan.tsv"))
            self.assertGreater(len(j), 0)
            self.assertLess(len(j), 400)
        finally:
            shutil.rmtree(d)

    def test_case_used_from_two_threads(self):
        # issue 20, item 13: set() and close() from another thread while a
        # study runs (before: use-after-free in api.c / engine.c, then
        # "corrupted size vs. prev_size" from glibc)
        d = tempfile.mkdtemp(prefix="eeh-py-busy-")
        try:
            p = os.path.join(d, "slow.ini")
            with open(p, "w") as f:
                f.write("[eeh]\nmount = none\n[irregularity]\nkind = none\n[solver]\nduration = 0.2\n"
                        "[variable vehicle.speed]\nlower = 20\nupper = 80\n[objective]\nmaximize = force_max\n"
                        "[scan]\npoints = 400\n[study]\nthreads = 1\n")
            c = eeh.Case(p)
            box = {}
            t = threading.Thread(target=lambda: box.update(doc=c.study("scan")))
            t0 = time.monotonic()
            t.start()
            time.sleep(0.5)  # running: 400 runs take at least 40 s
            with self.assertRaises(eeh.InputError) as e:
                c.set("vehicle.speed", 30)
            self.assertIn("case is busy", str(e.exception))
            c.close()  # stops the study; the library frees the case when it returns
            t.join(60)
            self.assertFalse(t.is_alive())
            self.assertLess(time.monotonic() - t0, 30.0)
            self.assertTrue(box["doc"]["interrupted"])
            with self.assertRaises(ValueError):
                c.set("vehicle.speed", 30)  # closed
        finally:
            shutil.rmtree(d)

    def test_study_report_keeps_the_sets(self):
        # issue 20, items 11 and 13: the report of a study with set= has
        # problem.set (so `eeh check` passes), one entry per parameter
        d = tempfile.mkdtemp(prefix="eeh-py-sets-")
        try:
            with eeh.Case(RASTRIGIN) as c:
                for i in range(1000):
                    c.set("vehicle.speed", 20 + i / 10)
                c.set("harvester.Cl", 50)
                r = c.study("optimize", out=d)
            self.assertEqual(r["problem"]["set"], ["vehicle.speed=119.9", "harvester.Cl=50"])
            subprocess.run([BIN, "check", os.path.join(d, "report.json")], check=True, stdout=subprocess.DEVNULL)
        finally:
            shutil.rmtree(d)

    def test_study_without_its_sections(self):
        with self.assertRaises(eeh.EehError):
            eeh.scan(TINY)


# A calibration with a closed-form answer: analytic_q = (analytic.x -
# analytic.s)^2 = 0.25 at s = 1 and at s = 0 holds only for x = 0.5.
CAL_PROBLEM = """[run]
kind = analytic
[variable analytic.x]
lower = -3
upper = 3
[target at_s1]
set = analytic.s=1
figure = analytic_q
value = 0.25
[target at_s0]
set = analytic.s=0
figure = analytic_q
value = 0.25
[study]
algorithm = GN_DIRECT_L
maxeval = 40
local_maxeval = 40
"""


class EveryStudyKind(unittest.TestCase):
    def test_calibrate_closed_form_and_same_as_the_command_line(self):
        d = tempfile.mkdtemp(prefix="eeh-py-cal-")
        try:
            p = os.path.join(d, "cal.ini")
            with open(p, "w") as f:
                f.write(CAL_PROBLEM)
            r = eeh.calibrate(p)
            self.assertEqual(r["command"], "calibrate")
            # closed form x = 0.5; NLopt's xtol and the polish: 1e-6
            self.assertAlmostEqual(r["parameters"]["analytic.x"], 0.5, delta=1e-6)
            with eeh.Case(p) as c:
                r2 = c.calibrate(out=os.path.join(d, "py"))
            subprocess.run([BIN, "calibrate", p, "--out", os.path.join(d, "cli"), "--quiet"], check=True)
            with open(os.path.join(d, "cli", "calibration.json")) as f:
                cli = json.load(f)
            self.assertEqual(r2["parameters"], cli["parameters"])  # the same fit, bit for bit
            self.assertEqual(r["parameters"], cli["parameters"])
            self.assertEqual([t["fitted"] for t in r2["targets"]], [t["fitted"] for t in cli["targets"]])
        finally:
            shutil.rmtree(d)

    def test_no_problem_is_refused_as_on_the_command_line(self):
        # `eeh scan|pareto|calibrate` without PROBLEM exit 2 (bad input); so
        # do the module's: InputError, not a run of some default grid
        for cmd, call in (("scan", eeh.scan), ("pareto", eeh.pareto), ("calibrate", eeh.calibrate)):
            rc = subprocess.run([BIN, cmd], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
            self.assertEqual(rc, 2, cmd)
            with self.assertRaises(eeh.InputError) as e:
                call(None)
            self.assertIn("needs a problem file", str(e.exception))
        with self.assertRaises(eeh.InputError):
            eeh.Case().study("tolerance")


class ByName(unittest.TestCase):
    def test_find_problem_and_list_as_the_command(self):
        old, root = os.getcwd(), os.path.abspath(SRC)
        d = tempfile.mkdtemp(prefix="eeh-py-name-")
        try:
            os.chdir(root)
            self.assertEqual(eeh.find_problem("fig10b_ei_peak"), "problems/fig10b_ei_peak.ini")
            self.assertEqual(eeh.find_problem("paper/fig10b_ei_peak"), "problems/paper/fig10b_ei_peak.ini")
            os.chdir(d)  # no ./problems: EEH_PROBLEM_PATH stands for the installed directory
            env = dict(os.environ, EEH_PROBLEM_PATH=os.path.join(root, "problems"))
            old_env = os.environ.get("EEH_PROBLEM_PATH")
            os.environ["EEH_PROBLEM_PATH"] = env["EEH_PROBLEM_PATH"]
            try:
                self.assertEqual(eeh.find_problem("fig11_resonance"),
                                 os.path.join(env["EEH_PROBLEM_PATH"], "fig11_resonance.ini"))
                listed = eeh.problems()
                cli = json.loads(subprocess.run([BIN, "problems", "--json"], check=True, stdout=subprocess.PIPE,
                                                env=env).stdout)
                self.assertEqual(listed, cli)
                self.assertIn("fig10b_ei_peak", [p["name"] for p in listed])
                with eeh.Case("analytic-rastrigin") as c:  # a Case opens a name too
                    self.assertEqual(c["run.kind"], "analytic")
            finally:
                if old_env is None:
                    del os.environ["EEH_PROBLEM_PATH"]
                else:
                    os.environ["EEH_PROBLEM_PATH"] = old_env
        finally:
            os.chdir(old)
            shutil.rmtree(d)


class OneAnswer(unittest.TestCase):
    def test_simulate_says_it_is_the_one_way_estimate(self):
        fig10b = os.path.join(SRC, "problems", "fig10b_ei_peak.ini")
        short = {"solver.duration": 0.3}
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            s = eeh.simulate(fig10b, set=short)
        self.assertIn("one-way estimate", s["estimate"])
        self.assertEqual([x.category for x in w], [eeh.OneWayEstimate])
        # the command line says the same, on stderr and in summary.json
        r = subprocess.run([BIN, "simulate", fig10b, "--set", "solver.duration=0.3", "--json", "-"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, check=True, text=True)
        self.assertEqual(json.loads(r.stdout)["estimate"], s["estimate"])
        self.assertEqual(r.stderr, "eeh: note: " + s["estimate"] + "\n")
        # the model of the answer: no note
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            s2 = eeh.simulate(fig10b, set=dict(short, **{"eeh.coupling": "two_way"}))
        self.assertNotIn("estimate", s2)
        self.assertEqual(w, [])


class Loaders(unittest.TestCase):
    def test_csv_without_numpy_semantics(self):
        d = tempfile.mkdtemp(prefix="eeh-py-csv-")
        try:
            p = os.path.join(d, "x.csv")
            with open(p, "w") as f:
                f.write("a [m],b,c\n1,x,\n2.5,y,nan\n")
            t = eeh.load_csv(p)
            self.assertEqual(t.columns, ["a", "b", "c"])
            self.assertEqual(t.units, {"a": "m"})
            self.assertEqual(list(t["a"]), [1.0, 2.5])
            self.assertEqual(t["b"], ["x", "y"])
            self.assertTrue(all(math.isnan(v) for v in t["c"]))
        finally:
            shutil.rmtree(d)


if __name__ == "__main__":
    unittest.main()
