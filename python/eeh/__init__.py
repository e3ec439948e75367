"""eeh from Python: the simulation and the studies of libeeh, and loaders
for the files they write.

    import eeh
    s = eeh.simulate("problems/fig10b_ei_peak.ini", set={"lever.EI": 12600})
    s["summary"]["paf"], s["units"]["paf"]          # the summary.json document
    r = eeh.optimize("problems/fig10b_ei_peak.ini", out="work/fig10b")
    r["optimum"]                                    # the report.json document
    h = eeh.load_history("work/fig10b/history.csv") # columns; pandas.DataFrame(h)

This is ctypes over the shared library libeeh.so (no compiled extension):
the C entry points of eeh/api.h take parameters by registry key (the keys of
``eeh keys``, SI units) and return the JSON documents the command line
writes, so this module mirrors no C struct. Which libeeh is used: see
``eeh._native`` (EEH_LIBRARY, the installed one, build/ of the source tree).
numpy is optional: with it the loaders return numpy arrays, without it lists.
"""

import errno as _errno
import json as _json
import os as _os
import tempfile as _tempfile
import threading as _threading
import warnings as _warnings
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union


from . import _native
from ._native import EehError, InputError
from .tables import Table, load_csv, load_history, load_journal, load_trace

__all__ = [
    "Case",
    "EehError",
    "InputError",
    "OneWayEstimate",
    "Table",
    "calibrate",
    "figures",
    "find_problem",
    "keys",
    "library_path",
    "load_csv",
    "load_history",
    "load_journal",
    "load_trace",
    "optimize",
    "pareto",
    "problems",
    "run",
    "scan",
    "simulate",
    "version",
]

library_path = _native.library_path


class OneWayEstimate(UserWarning):
    """Issued by simulate() on a problem whose model is one-way but whose
    study answers two-way ([eeh] coupling = one_way with [study] confirm =
    two_way, e.g. fig10b_ei_peak): the run is the fast one-way estimate,
    not the model of the study's optimum. The summary document says the
    same in "estimate". set={"eeh.coupling": "two_way"} runs that model."""

_c = _native._c

#: A problem: a file (str or os.PathLike) or a name (``"fig10b_ei_peak"``,
#: found as ``eeh problems`` lists), None = the built-in one.
Problem = Optional[Union[str, "_os.PathLike[str]"]]
#: Parameter overrides {registry key: value}, applied in order.
Settings = Optional[Mapping[str, Union[float, int, str]]]
#: A JSON document of the library (summary.json, report.json, ...).
Document = Dict[str, Any]


class _Lib:
    """libeeh, loaded on first use (so the loaders work without it)."""

    def __getattr__(self, name):
        return getattr(_native.lib(), name)


_lib = _Lib()


def version() -> str:
    """The version of the libeeh loaded, e.g. '0.1.0'."""
    return _lib.eeh_version().decode()


def _value_text(v):
    if isinstance(v, bool):
        raise TypeError("a parameter value is a number or a name, not a bool")
    if isinstance(v, float):
        return repr(v)  # shortest text that round-trips
    return str(v)


class Case:
    """A problem to run: a problem file (None = the built-in default) whose
    model parameters are changed by key, as ``--set KEY=VALUE`` does.

        with eeh.Case("problems/fig10b_ei_peak.ini") as c:
            c.set("lever.EI", 12600)
            c["vehicle.speed"] = 80.0        # m/s
            summary = c.simulate()

    Problem None: simulate() runs the registry's defaults (as
    ``eeh simulate``), the studies the built-in paper problem (as
    ``eeh optimize``).

    Threads: a case runs one thing at a time. While study() or simulate()
    runs in one thread, set(), get(), params() and another run from a second
    thread raise InputError "case is busy"; close() from a second thread
    stops the running study (as Ctrl-C: its best-so-far report) and the case
    is released when it returns. set() of a key given before replaces that
    assignment (memory stays one entry per parameter)."""

    def __init__(self, problem: Problem = None, set: Settings = None) -> None:
        self._h = _c.c_void_p()
        self._lock = _threading.Lock()  # guards self._h against close() racing an interrupt
        if problem is not None:
            problem = find_problem(problem)  # FileNotFoundError if there is no such file
        err = _native._Error()
        st = _lib.eeh_case_create(_c.byref(self._h), _native.encode(problem), _c.byref(err))
        _native.raise_for(st, err)
        try:
            for k, v in (set or {}).items():
                self.set(k, v)
        except Exception:
            self.close()
            raise

    def close(self) -> None:
        """Release the case (during a study in another thread: stop it; the
        library frees the case when it returns)."""
        lock = getattr(self, "_lock", None)
        if lock is None:  # __init__ did not get that far
            return
        with lock:
            if self._h:
                _lib.eeh_case_destroy(self._h)
                self._h = _c.c_void_p()

    def __enter__(self) -> "Case":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def _handle(self):
        if not self._h:
            raise ValueError("eeh.Case is closed")
        return self._h

    def set(self, key: str, value: Union[float, int, str]) -> None:
        """Set a model parameter by key: a number (in the key's SI unit),
        or text (an enum name such as 'cvode', a path, or a number)."""
        err = _native._Error()
        st = _lib.eeh_case_set(self._handle(), _native.encode(key), _native.encode(_value_text(value)), _c.byref(err))
        _native.raise_for(st, err)

    __setitem__ = set

    def get(self, key: str) -> Union[float, str]:
        """A parameter's value: a float for numeric keys, the name for enum
        and path keys."""
        err = _native._Error()
        out = _c.c_void_p()
        st = _lib.eeh_case_get(self._handle(), _native.encode(key), _c.byref(out), _c.byref(err))
        _native.raise_for(st, err)
        text = _native.take_string(out.value)
        v = _c.c_double()
        if _lib.eeh_case_get_number(self._handle(), _native.encode(key), _c.byref(v), _c.byref(err)) == 0:
            try:
                float(text)
                return v.value
            except ValueError:
                pass
        return text

    __getitem__ = get

    def params(self) -> Dict[str, Any]:
        """Every model parameter: {key: value}."""
        err = _native._Error()
        out = _c.c_void_p()
        st = _lib.eeh_case_params_json(self._handle(), _c.byref(out), _c.byref(err))
        _native.raise_for(st, err)
        return _json.loads(_native.take_string(out.value))

    def simulate(self, out: Problem = None) -> Document:
        """Run the simulation (with its companion runs) and return the
        summary document (what summary.json holds: "summary", "units",
        "window", "integrator", "params", ...). With out, DIR/trace.csv and
        DIR/summary.json are written too."""
        err = _native._Error()
        res = _c.c_void_p()
        st = _lib.eeh_case_simulate(self._handle(), _native.encode(out), _c.byref(res), _c.byref(err))
        _native.raise_for(st, err)
        doc = _json.loads(_native.take_string(res.value))
        if doc.get("estimate"):
            _warnings.warn(doc["estimate"], OneWayEstimate, stacklevel=2)
        return doc

    def calibrate(self, out: Problem = None, resume: bool = False) -> Document:
        """The problem's calibration ([target NAME] sections, as ``eeh
        calibrate``); returns calibration.json as a dict."""
        return self.study("calibrate", out, resume)

    def study(self, command: str = "optimize", out: Problem = None, resume: bool = False) -> Document:
        """Run the problem's study ('optimize', 'scan', 'pareto' or
        'calibrate') and return its report document (report.json,
        scan.json, pareto.json, calibration.json). As on the command line,
        only 'optimize' runs on the built-in problem (problem None); the
        others raise InputError without a problem file.
        out: the directory for every report file, the history and the
        journal (None = a temporary directory, removed afterwards);
        resume=True continues the journal found there.

        Ctrl-C (KeyboardInterrupt) stops the study as it stops the command:
        the best-so-far report and the journal are written to out (continue
        with resume=True), then KeyboardInterrupt is raised."""
        h = self._handle()
        box = {}
        done = _threading.Event()

        def run():
            try:
                err = _native._Error()
                res = _c.c_void_p()
                box["st"] = _lib.eeh_case_study(
                    h, _native.encode(command), _native.encode(out), 1 if resume else 0, _c.byref(res), _c.byref(err)
                )
                box["err"], box["res"] = err, res
            finally:
                done.set()

        # The study runs in a worker thread (ctypes releases the GIL) so that
        # the main thread can take Ctrl-C and pass it on (eeh_case_interrupt).
        t = _threading.Thread(target=run, name="eeh-study", daemon=True)
        t.start()
        interrupted = False
        while not done.is_set():  # (an Event: Thread.join interrupted by Ctrl-C is unreliable)
            try:
                done.wait(0.2)
            except KeyboardInterrupt:
                interrupted = True
                with self._lock:
                    if self._h:  # (closed meanwhile: close() stopped it already)
                        _lib.eeh_case_interrupt(h)
        t.join()
        if "st" not in box:
            raise EehError(1, "the study did not run")
        if interrupted and box["st"] == 6:  # EEH_E_INTERRUPTED: stopped before any evaluation, no report
            raise KeyboardInterrupt("eeh %s interrupted before any design was evaluated" % command)
        _native.raise_for(box["st"], box["err"])
        doc = _json.loads(_native.take_string(box["res"].value))
        if interrupted:
            raise KeyboardInterrupt("eeh %s interrupted: best-so-far report%s" % (
                command, " in %s; continue with resume=True" % out if out else " discarded (out=None)"))
        return doc


def simulate(problem: Problem = None, set: Settings = None, out: Problem = None) -> Document:
    """Run a problem (None = the registry defaults, as ``eeh simulate``)
    with the overrides set = {key: value} applied in order, and return the
    summary document as a dict: ``d["summary"][figure]`` (None = not
    applicable), ``d["units"][figure]``, ``d["params"][key]``. With out,
    trace.csv and summary.json are written there (load_trace reads the
    first)."""
    with Case(problem, set) as c:
        return c.simulate(out)


def run(problem: Problem = None, set: Settings = None) -> Tuple[Document, Table]:
    """simulate() and its recorded channels in one call: (summary document,
    trace Table), the trace as load_trace reads trace.csv (written to a
    temporary directory that is removed)."""
    with _tempfile.TemporaryDirectory(prefix="eeh-run-") as d:
        s = simulate(problem, set, out=d)
        return s, load_trace(_os.path.join(d, "trace.csv"))


def optimize(problem: Problem = None, set: Settings = None, out: Problem = None, resume: bool = False) -> Document:
    """Run the problem's optimisation (None = the built-in paper problem,
    as ``eeh optimize``) with set = {key: value} applied to its base
    parameters, and return the report (report.json) as a dict. out: where
    the report, history.csv and the journal go (None = nowhere kept)."""
    with Case(problem, set) as c:
        return c.study("optimize", out, resume)


def scan(problem: Problem, set: Settings = None, out: Problem = None, resume: bool = False) -> Document:
    """The problem's [scan] study; returns scan.json as a dict. problem
    None is refused (InputError), as ``eeh scan`` without PROBLEM is."""
    with Case(problem, set) as c:
        return c.study("scan", out, resume)


def pareto(problem: Problem, set: Settings = None, out: Problem = None, resume: bool = False) -> Document:
    """The problem's [pareto] study; returns pareto.json as a dict (problem
    None refused, as for scan)."""
    with Case(problem, set) as c:
        return c.study("pareto", out, resume)


def calibrate(problem: Problem, set: Settings = None, out: Problem = None, resume: bool = False) -> Document:
    """The problem's calibration ([target NAME] sections; ``eeh
    calibrate``); returns calibration.json as a dict (problem None refused)."""
    with Case(problem, set) as c:
        return c.study("calibrate", out, resume)


def find_problem(name: Union[str, "_os.PathLike[str]"]) -> str:
    """The file a problem name stands for, as every command looks it up:
    the name as a path, ./problems/NAME[.ini], then $EEH_PROBLEM_PATH or
    the installed share/eeh/problems. FileNotFoundError if there is none."""
    ptr = _lib.eeh_find_problem(_native.encode(name))
    if not ptr:
        raise FileNotFoundError(
            _errno.ENOENT, "no problem file %r (looked for as a path, in ./problems and the installed problems: "
            "eeh.problems() lists them)" % _os.fspath(name), _os.fspath(name))
    return _native.take_string(ptr)


def problems() -> List[Dict[str, str]]:
    """The problems found by name (``eeh problems --json``): a list of dicts
    with name, path, about."""
    return _json.loads(_native.take_string(_lib.eeh_problems_json()))


def keys() -> List[Dict[str, Any]]:
    """The parameter registry (as ``eeh keys --json``): a list of dicts with
    key, type, unit, default, allowed, min, max, values, doc."""
    return _json.loads(_native.take_string(_lib.eeh_keys_json()))


def figures() -> List[Dict[str, str]]:
    """The summary figures: a list of dicts with name, unit, doc."""
    return _json.loads(_native.take_string(_lib.eeh_figures_json()))
