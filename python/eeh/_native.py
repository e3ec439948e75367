"""ctypes binding of libeeh's stable API (include/eeh/api.h).

Only the functions of eeh/api.h are used: opaque handles, keys and text,
with results as JSON documents, so nothing here mirrors a C struct except
the fixed eeh_error record (an int status and a 512-byte message).

The library is looked for, in order:
  1. the file named by the environment variable EEH_LIBRARY (an explicit
     choice wins);
  2. the library this package was installed with (``_libpath.py``,
     written by ``cmake --install`` and carried by the Debian package);
  3. a build tree: $EEH_BUILD_DIR, else build/ next to python/ (the
     source tree this package lies in);
  4. an installed libeeh: the one pkg-config knows (``pkg-config
     --variable=libdir eeh``: /usr, /usr/local, or any prefix on
     PKG_CONFIG_PATH), then the loader's cache (``ldconfig -p``, through
     ctypes.util.find_library), then ``libeeh.so.0`` on the library path.
So ``pip install ./python`` (in a virtual environment too) finds a libeeh
installed by ``cmake --install`` or by the Debian package with no
environment variable set; without one, the ImportError says what to
install.
"""

import ctypes
import ctypes.util
import os
import shutil
import subprocess

ERROR_LEN = 512  # EEH_ERROR_LEN of eeh/status.h

_STATUS_NAMES = {
    0: "ok",
    1: "input",
    2: "io",
    3: "diverged",
    4: "solver",
    5: "nomem",
    6: "interrupted",
}


class EehError(Exception):
    """A libeeh failure: ``status`` (eeh_status: 1 bad input, 2 I/O,
    3 diverged, 4 solver, 5 out of memory) and the library's one-line
    message."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status
        self.status_name = _STATUS_NAMES.get(status, str(status))
        self.message = message


class InputError(EehError, ValueError):
    """Bad input (EEH_E_INPUT): unknown key, malformed or out-of-range value."""


class _Error(ctypes.Structure):
    _fields_ = [("status", ctypes.c_int), ("msg", ctypes.c_char * ERROR_LEN)]


def _candidates():
    env = os.environ.get("EEH_LIBRARY")
    if env:
        yield env
        return
    try:
        from . import _libpath  # written by cmake --install

        yield _libpath.LIBRARY
    except ImportError:
        pass
    here = os.path.dirname(os.path.abspath(__file__))
    builds = []
    if os.environ.get("EEH_BUILD_DIR"):
        builds.append(os.environ["EEH_BUILD_DIR"])
    builds.append(os.path.join(here, "..", "..", "build"))
    for b in builds:
        for name in ("libeeh.so", "libeeh.so.0", "libeeh.dylib"):
            p = os.path.join(b, name)
            if os.path.exists(p):
                yield os.path.normpath(p)
    libdir = _pkg_config_libdir()
    if libdir:
        yield os.path.normpath(os.path.join(libdir, "libeeh.so.0"))
    found = ctypes.util.find_library("eeh")
    if found:
        yield found
    yield "libeeh.so.0"


def _pkg_config_libdir():
    """libdir of eeh.pc (pkg-config), or None."""
    exe = shutil.which("pkg-config")
    if not exe:
        return None
    try:
        r = subprocess.run([exe, "--variable=libdir", "eeh"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                           timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    libdir = r.stdout.decode("utf-8", "replace").strip()
    return libdir if r.returncode == 0 and libdir else None


INSTALL_HINT = (
    "install libeeh: the Debian package (in the build tree: cpack -G DEB && sudo dpkg -i eeh_*.deb), "
    "or sudo cmake --install build (with --prefix DIR: export PKG_CONFIG_PATH=DIR/lib/pkgconfig), "
    "or set EEH_LIBRARY to the path of libeeh.so.0"
)


def _load():
    tried = []
    for path in _candidates():
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
    raise ImportError("eeh: cannot load libeeh; " + INSTALL_HINT + ". Tried: " + "; ".join(tried))


_c = ctypes
_p = _c.c_void_p
_s = _c.c_char_p
_err = _c.POINTER(_Error)
_out = _c.POINTER(_c.c_void_p)  # char ** (freed with eeh_free)

_SIGNATURES = {
    "eeh_version": (_s, []),
    "eeh_free": (None, [_p]),
    "eeh_case_create": (_c.c_int, [_c.POINTER(_p), _s, _err]),
    "eeh_case_destroy": (None, [_p]),
    "eeh_case_set": (_c.c_int, [_p, _s, _s, _err]),
    "eeh_case_set_number": (_c.c_int, [_p, _s, _c.c_double, _err]),
    "eeh_case_get_number": (_c.c_int, [_p, _s, _c.POINTER(_c.c_double), _err]),
    "eeh_case_get": (_c.c_int, [_p, _s, _out, _err]),
    "eeh_case_params_json": (_c.c_int, [_p, _out, _err]),
    "eeh_case_simulate": (_c.c_int, [_p, _s, _out, _err]),
    "eeh_case_study": (_c.c_int, [_p, _s, _s, _c.c_int, _out, _err]),
    "eeh_case_interrupt": (None, [_p]),
    "eeh_find_problem": (_p, [_s]),
    "eeh_problems_json": (_p, []),
    "eeh_keys_json": (_p, []),
    "eeh_figures_json": (_p, []),
}

_loaded = None  # (CDLL, path), on first use: `import eeh` works without the library


def lib():
    """The loaded libeeh (loaded on first call; ImportError if not found)."""
    global _loaded
    if _loaded is None:
        cdll, path = _load()
        for name, (res, args) in _SIGNATURES.items():
            try:
                f = getattr(cdll, name)
            except AttributeError:
                raise ImportError("eeh: %s has no %s: a libeeh older than this module; %s" % (path, name, INSTALL_HINT))
            f.restype = res
            f.argtypes = args
        _loaded = (cdll, path)
    return _loaded[0]


def library_path():
    """The file libeeh was loaded from (loads it if needed)."""
    lib()
    return _loaded[1]


def encode(s):
    """str / os.PathLike -> bytes for a char * argument (None stays None).
    An embedded NUL is refused (InputError): C would read only the text
    before it, so set("vehicle.speed\\0x", 1) would set vehicle.speed."""
    if s is None:
        return None
    b = os.fsencode(s) if isinstance(s, os.PathLike) else str(s).encode("utf-8")
    if b"\0" in b:
        raise InputError(1, "%r: contains a NUL character (C strings end there); allowed text without NUL" % (s,))
    return b


def raise_for(status, err):
    if status != 0:
        msg = err.msg.decode("utf-8", "replace")
        cls = InputError if status == 1 else EehError
        raise cls(status, msg)


def take_string(ptr):
    """The text of a char * returned by the API, released with eeh_free."""
    if not ptr:
        raise EehError(5, "out of memory")
    try:
        return _c.string_at(ptr).decode("utf-8")
    finally:
        lib().eeh_free(ptr)
