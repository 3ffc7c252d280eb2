"""_lib.py -- loading libscanplane.so and the ctypes prototypes of its flat
interface (include/scanplane/flat.h).  Internal to the package.

Where the library is looked for, in order:
  1. the environment variable SCANPLANE_LIBRARY (a path to the .so);
  2. the path recorded at install time (_paths.py, written by
     `cmake --install`: relative to this package, then absolute);
  3. the loader's search path (ctypes.util.find_library, libscanplane.so.0).
"""
import ctypes
import ctypes.util
import os

_here = os.path.dirname(os.path.abspath(__file__))


def _candidates():
    env = os.environ.get("SCANPLANE_LIBRARY")
    if env:
        yield env
        return
    try:
        from . import _paths
        yield os.path.normpath(os.path.join(_here, _paths.LIBRARY_RELATIVE))
        yield _paths.LIBRARY_ABSOLUTE
    except ImportError:
        pass
    found = ctypes.util.find_library("scanplane")
    if found:
        yield found
    yield "libscanplane.so.0"


def _load():
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(path + " (missing)")
            continue
        try:
            return ctypes.CDLL(path)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
    raise ImportError("scanplane: cannot load libscanplane.so; tried: " + "; ".join(tried) +
                      ". Set SCANPLANE_LIBRARY to its path (docs/python.md).")


lib = _load()

_c_int_p = ctypes.POINTER(ctypes.c_int)
_c_long_p = ctypes.POINTER(ctypes.c_long)
_c_double_p = ctypes.POINTER(ctypes.c_double)
_c_float_p = ctypes.POINTER(ctypes.c_float)
_str = ctypes.c_char_p
_h = ctypes.c_void_p

_PROTOTYPES = {
    # name: (restype, argtypes)
    "sp_version": (ctypes.c_char_p, []),
    "sp_strerror": (ctypes.c_char_p, [ctypes.c_int]),
    "sp_flat_new": (_h, []),
    "sp_flat_free": (None, [_h]),
    "sp_flat_error": (ctypes.c_char_p, [_h]),
    "sp_flat_display_reset": (ctypes.c_int, [_h]),
    "sp_flat_display_set": (ctypes.c_int, [_h, _str, _str]),
    "sp_flat_display_load": (ctypes.c_int, [_h, _str]),
    "sp_flat_display_shape": (ctypes.c_int, [_h, _c_int_p, _c_int_p]),
    "sp_flat_display_json": (ctypes.c_char_p, [_h]),
    "sp_flat_option": (ctypes.c_int, [_h, _str, _str]),
    "sp_flat_occlude_option": (ctypes.c_int, [_h, _str, _str]),
    "sp_flat_view_option": (ctypes.c_int, [_h, _str, _str]),
    "sp_flat_options_reset": (None, [_h]),
    "sp_flat_points_read": (ctypes.c_int, [_h, _str]),
    "sp_flat_scene_load": (ctypes.c_int, [_h, _str, _c_int_p]),
    "sp_flat_occlude": (ctypes.c_int, [_h, ctypes.c_int]),
    "sp_flat_points_count": (ctypes.c_int, [_h, _c_long_p, _c_long_p]),
    "sp_flat_points_get": (ctypes.c_int, [_h, _c_double_p, _c_int_p, _c_double_p,
                                          _c_double_p]),
    "sp_flat_points_set": (ctypes.c_int, [_h, _c_double_p, ctypes.c_long, _c_int_p,
                                          _c_double_p, ctypes.c_long, _c_double_p]),
    "sp_flat_fringe": (ctypes.c_int, [_h, _c_float_p, ctypes.c_long]),
    "sp_flat_fringe_read": (ctypes.c_int, [_h, _str, _c_int_p, _c_int_p]),
    "sp_flat_fringe_get": (ctypes.c_int, [_h, _c_float_p, ctypes.c_long]),
    "sp_flat_view": (ctypes.c_int, [_h, _c_float_p, ctypes.c_int, ctypes.c_int, _c_int_p,
                                    _c_int_p]),
    "sp_flat_view_get": (ctypes.c_int, [_h, _c_float_p, ctypes.c_long, _c_double_p,
                                        _c_double_p, _c_double_p]),
}
for _name, (_res, _args) in _PROTOTYPES.items():
    _f = getattr(lib, _name)
    _f.restype = _res
    _f.argtypes = _args

# sp_status values (include/scanplane.h).
STATUS_NAMES = ["SP_OK", "SP_ERR_NOMEM", "SP_ERR_IO", "SP_ERR_PARSE", "SP_ERR_INVALID",
                "SP_ERR_RANGE", "SP_ERR_UNSUPPORTED", "SP_ERR_INTERNAL"]


class ScanplaneError(Exception):
    """A failure reported by libscanplane.  str(e) is the library's message
    (file:line and reason for input errors); e.status is the sp_status name
    ("SP_ERR_PARSE", ...)."""

    def __init__(self, message, status="SP_ERR_INVALID"):
        super().__init__(message)
        self.status = status


def _text(s):
    return s.encode() if isinstance(s, str) else s


class Handle:
    """An sp_flat handle; every failing call raises ScanplaneError."""

    def __init__(self):
        self.h = lib.sp_flat_new()
        if not self.h:
            raise MemoryError("scanplane: out of memory")

    def close(self):
        if self.h:
            lib.sp_flat_free(self.h)
            self.h = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()

    def call(self, name, *args):
        rc = getattr(lib, name)(self.h, *args)
        if rc:
            msg = lib.sp_flat_error(self.h).decode(errors="replace")
            status = STATUS_NAMES[rc] if 0 <= rc < len(STATUS_NAMES) else str(rc)
            raise ScanplaneError(msg or lib.sp_strerror(rc).decode(), status)

    def error(self):
        return lib.sp_flat_error(self.h).decode(errors="replace")


def as_ptr(array, ctype):
    return array.ctypes.data_as(ctypes.POINTER(ctype))


def arg(s):
    return _text(s)
