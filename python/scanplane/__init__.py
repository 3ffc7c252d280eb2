"""scanplane -- holograms for horizontal-parallax-only displays, from Python.

A thin layer over libscanplane.so (ctypes, over the flat interface of
include/scanplane/flat.h) that speaks NumPy arrays; the numbers are the
library's own, computed by the same code as the `scanplane` program.
Conventions and units are the README's: millimetres, radians, the hologram
in z = 0, scene points at z < 0, row 0 = the top scanplane.

    import scanplane
    pts = [[0, 0.2, -8.0, 0.0, 1.0]]          # scanplane, x_mm, z_mm, phase, amplitude
    f = scanplane.fringe(pts, display={"scanplanes": 1, "samples": 8192})
    im = scanplane.view(f, eye=(0.0, 300.0), focus=-8.0, pupil=3.0)

Functions: fringe, read_points, occlude, view, read_fringe, display.
Errors from the library raise ScanplaneError with the library's message;
wrong Python arguments (shapes, types) raise ValueError or TypeError.
See docs/python.md.
"""
import ctypes
import json

import numpy as np

from ._lib import Handle, ScanplaneError, as_ptr, arg, lib

__all__ = ["fringe", "read_points", "occlude", "view", "read_fringe", "display",
           "Points", "Fringe", "View", "ScanplaneError", "__version__"]

__version__ = lib.sp_version().decode()


class Points(np.ndarray):
    """Point rows, float64 (n, 5): (scanplane, x_mm, z_mm, phase_rad,
    amplitude), as read_points and occlude return them, with the visibility
    the arrays alone do not carry:

      nregions  int32 (n,): -1 visible over the whole line, 0 nowhere,
                k > 0 the next k rows of `regions`
      regions   float64 (m, 2): (start_mm, end_mm) on the hologram line, the
                visible regions of the points in row order
      a_end     float64 (n,): the amplitude at the high-x end of a point
                whose amplitude is linear across its range, NaN if constant
      display   dict: the display it was made for (occlude), or None

    fringe() uses all of them.  A slice or any other array derived from a
    Points array is a plain point array again (visible over the whole line,
    constant amplitude): the regions belong to the whole set."""

    def __array_finalize__(self, obj):
        self.nregions = None
        self.regions = None
        self.a_end = None
        self.display = None


class Fringe(np.ndarray):
    """A fringe frame, float32 (scanplanes, samples), row 0 = the top
    scanplane; `display` is the dict of display keys that made it (view()
    uses it when no display is given)."""

    def __array_finalize__(self, obj):
        self.display = getattr(obj, "display", None)


class View(np.ndarray):
    """A view image, float32 (scanplanes, columns), retinal intensity
    (linear, relative units).  Column c is centred at
    x_min_mm + (c + 0.5) (x_max_mm - x_min_mm) / columns on the focus plane;
    eye_x_mm, eye_z_mm, focus_mm, pupil_mm are the values used."""

    def __array_finalize__(self, obj):
        for k in ("x_min_mm", "x_max_mm", "eye_x_mm", "eye_z_mm", "focus_mm", "pupil_mm"):
            setattr(self, k, getattr(obj, k, None))

    def x_mm(self):
        """The focus-plane x (mm) of each column."""
        n = self.shape[-1]
        return self.x_min_mm + (np.arange(n) + 0.5) * (self.x_max_mm - self.x_min_mm) / n


# ---------------------------------------------------------------------------
# Helpers
# ---------------------------------------------------------------------------

def _value_text(key, v):
    if isinstance(v, bool):
        raise TypeError("display key %r: a boolean is not a display value" % key)
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, str):
        return v
    raise TypeError("display key %r: expected a number or a string, got %s" %
                    (key, type(v).__name__))


def _apply_display(h, display, base=None):
    """Set the handle's display: `base` (a dict, e.g. from a fringe or an
    occlusion) then `display` (a dict of keys, or a display file path),
    the preset of each first, then validate."""
    for d in (base, display):
        if d is None:
            continue
        if isinstance(d, str):
            h.call("sp_flat_display_load", arg(d))
            continue
        if not isinstance(d, dict):
            raise TypeError("display: expected a dict of display keys or a file path, got %s"
                            % type(d).__name__)
        items = sorted(d.items(), key=lambda kv: kv[0] != "preset")
        for k, v in items:
            if not isinstance(k, str):
                raise TypeError("display: keys are strings, got %r" % (k,))
            h.call("sp_flat_display_set", arg(k), arg(_value_text(k, v)))
    rows, cols = ctypes.c_int(), ctypes.c_int()
    h.call("sp_flat_display_shape", ctypes.byref(rows), ctypes.byref(cols))
    return rows.value, cols.value


def _display_dict(h):
    text = lib.sp_flat_display_json(h.h)
    if text is None:
        raise ScanplaneError(h.error() or "display: out of memory", "SP_ERR_NOMEM")
    return json.loads(text.decode())


def _options(h, threads, backend="fast"):
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)):
        raise TypeError("threads: expected an integer (0: all cores)")
    h.call("sp_flat_option", b"threads", arg(str(int(threads))))
    h.call("sp_flat_option", b"backend", arg(backend))


def _points_out(h):
    n, m = ctypes.c_long(), ctypes.c_long()
    h.call("sp_flat_points_count", ctypes.byref(n), ctypes.byref(m))
    rows = np.zeros((n.value, 5), dtype=np.float64)
    nreg = np.zeros(n.value, dtype=np.int32)
    regions = np.zeros((m.value, 2), dtype=np.float64)
    a_end = np.zeros(n.value, dtype=np.float64)
    h.call("sp_flat_points_get", as_ptr(rows, ctypes.c_double), as_ptr(nreg, ctypes.c_int),
           as_ptr(regions, ctypes.c_double), as_ptr(a_end, ctypes.c_double))
    p = rows.view(Points)
    p.nregions, p.regions, p.a_end = nreg, regions, a_end
    return p


def _points_in(h, points):
    if isinstance(points, Points) and points.nregions is not None:
        rows = np.ascontiguousarray(points, dtype=np.float64)
        nreg = np.ascontiguousarray(points.nregions, dtype=np.int32)
        regions = np.ascontiguousarray(points.regions, dtype=np.float64).reshape(-1, 2)
        a_end = None if points.a_end is None else np.ascontiguousarray(points.a_end,
                                                                       dtype=np.float64)
        if nreg.shape != (rows.shape[0],) or (a_end is not None and
                                              a_end.shape != (rows.shape[0],)):
            raise ValueError("points: nregions and a_end need one entry per row")
    else:
        rows = np.asarray(points, dtype=np.float64)
        if rows.size == 0:
            rows = rows.reshape(0, 5)
        nreg, regions, a_end = None, None, None
    if rows.ndim != 2 or rows.shape[1] != 5:
        raise ValueError("points: expected rows (scanplane, x_mm, z_mm, phase, amplitude), "
                         "an array of shape (n, 5), got shape %s" % (rows.shape,))
    rows = np.ascontiguousarray(rows)
    null_d = ctypes.POINTER(ctypes.c_double)()
    h.call("sp_flat_points_set", as_ptr(rows, ctypes.c_double), rows.shape[0],
           as_ptr(nreg, ctypes.c_int) if nreg is not None else ctypes.POINTER(ctypes.c_int)(),
           as_ptr(regions, ctypes.c_double) if regions is not None and regions.size else null_d,
           0 if regions is None else regions.shape[0],
           as_ptr(a_end, ctypes.c_double) if a_end is not None else null_d)


def _fringe_out(h, rows, cols):
    out = np.empty((rows, cols), dtype=np.float32).view(Fringe)
    out.display = _display_dict(h)
    return out


# ---------------------------------------------------------------------------
# The functions
# ---------------------------------------------------------------------------

def display(display=None):
    """The complete display (a dict of every display key) that `display`
    (a dict of keys, a display file path, or None for the default) gives,
    validated."""
    with Handle() as h:
        _apply_display(h, display)
        return _display_dict(h)


def fringe(points, display=None, threads=0, backend="fast"):
    """The fringe pattern of `points` on the display, float32 array
    (scanplanes, samples), row 0 = the top scanplane (a Fringe: .display
    holds the display keys used).

    points   rows (scanplane, x_mm, z_mm, phase_rad, amplitude), visible over
             the whole line: any (n, 5) array-like; a Points array from
             read_points or occlude also brings its visible regions, linear
             amplitudes and (occlude) its display
    display  dict of display keys (README "Display configuration"; "preset"
             is applied first), or a display file path; None: the default
             display, or the Points array's own
    threads  worker threads, 0 = all cores
    backend  "fast" or "reference"
    """
    with Handle() as h:
        base = points.display if isinstance(points, Points) else None
        rows, cols = _apply_display(h, display, base)
        _options(h, threads, backend)
        _points_in(h, points)
        out = _fringe_out(h, rows, cols)
        h.call("sp_flat_fringe", as_ptr(out, ctypes.c_float), out.size)
        return out


def read_points(path):
    """The points of a point file (README "Point files", docs/io.md) as a
    Points array (n, 5) float64: rows (scanplane, x_mm, z_mm, phase_rad,
    amplitude) in file order, with .nregions, .regions and .a_end."""
    with Handle() as h:
        h.call("sp_flat_points_read", arg(path))
        return _points_out(h)


def occlude(scene_path=None, display=None, frame=0, backface_cull=False, seed=1,
            random_phase=True, amplitude=1.0, range_only=False, threads=0):
    """OccFilt on one frame of a scene file (None: the built-in tumbling
    cubes), as `scanplane occlude`: the visible points as a Points array
    (n, 5) with their visible regions (.nregions, .regions) and the display
    used (.display: the scene's, with `display` keys over it).  Options as
    the CLI's: backface_cull, seed (of the random phases), random_phase
    (False: every phase 0), amplitude, range_only."""
    with Handle() as h:
        nframes = ctypes.c_int()
        h.call("sp_flat_scene_load", arg(scene_path or ""), ctypes.byref(nframes))
        _apply_display(h, display)
        _options(h, threads)
        for k, v in (("backface_cull", int(bool(backface_cull))), ("seed", int(seed)),
                     ("random_phase", int(bool(random_phase))),
                     ("amplitude", repr(float(amplitude))),
                     ("range_only", int(bool(range_only)))):
            h.call("sp_flat_occlude_option", arg(k), arg(str(v)))
        h.call("sp_flat_occlude", int(frame))
        p = _points_out(h)
        p.display = _display_dict(h)
        return p


def read_fringe(path):
    """A fringe file written by `scanplane fringe` or `render` (.npy, .png or
    .raw with its sidecar .json) as a Fringe (float32, scanplanes x
    samples) with the display it records."""
    with Handle() as h:
        rows, cols = ctypes.c_int(), ctypes.c_int()
        h.call("sp_flat_fringe_read", arg(path), ctypes.byref(rows), ctypes.byref(cols))
        out = _fringe_out(h, rows.value, cols.value)
        h.call("sp_flat_fringe_get", as_ptr(out, ctypes.c_float), out.size)
        return out


def view(fringe, eye=None, focus=0.0, pupil=3.0, display=None, columns=0, span=None,
         virtual_only=None, threads=0):
    """What an eye sees when `fringe` is lit by its reference wave
    (docs/view.md), as `scanplane view`: a View, float32 (scanplanes,
    columns), linear intensity.

    fringe        a Fringe (its .display is used), any (scanplanes, samples)
                  array (with `display`), or a fringe file path
    eye           pupil centre: x_mm, or (x_mm, z_mm) with z_mm > 0; default
                  (0, the display's viewer_distance_mm)
    focus         z_mm of the plane the eye focuses on (0: the hologram;
                  scene points lie at z < 0)
    pupil         pupil diameter, mm
    display       dict of display keys over the fringe's own (or the
                  default) display, or a display file path
    columns       image columns, 0: automatic
    span          (x0_mm, x1_mm): focus-plane span of the columns; None:
                  the hologram as seen from the pupil
    virtual_only  True/False, as --virtual-only; None: the library's default
    threads       worker threads, 0 = all cores
    """
    with Handle() as h:
        if isinstance(fringe, str):
            fringe = read_fringe(fringe)
        base = fringe.display if isinstance(fringe, Fringe) else None
        frame = np.ascontiguousarray(fringe, dtype=np.float32)
        if frame.ndim != 2:
            raise ValueError("fringe: expected a 2-D array (scanplanes, samples), got shape %s"
                             % (frame.shape,))
        _apply_display(h, display, base)
        _options(h, threads)
        opts = {"focus_mm": focus, "pupil_mm": pupil, "columns": int(columns)}
        if eye is not None:
            e = np.atleast_1d(np.asarray(eye, dtype=np.float64))
            if e.shape not in ((1,), (2,)):
                raise ValueError("eye: expected x_mm or (x_mm, z_mm)")
            opts["eye_x_mm"] = e[0]
            if e.shape == (2,):
                if not e[1] > 0:
                    raise ValueError("eye: z_mm must be > 0 (in front of the hologram), got %g"
                                     % e[1])
                opts["eye_z_mm"] = e[1]
        if span is not None:
            x0, x1 = (float(v) for v in span)
            if not x1 > x0:
                raise ValueError("span: expected (x0_mm, x1_mm) with x1 > x0")
            opts["x_min_mm"], opts["x_max_mm"] = x0, x1
        if virtual_only is not None:
            opts["virtual_only"] = int(bool(virtual_only))
        for k, v in opts.items():
            text = str(v) if isinstance(v, int) else repr(float(v))
            h.call("sp_flat_view_option", arg(k), arg(text))
        r, c = ctypes.c_int(), ctypes.c_int()
        h.call("sp_flat_view", as_ptr(frame, ctypes.c_float), frame.shape[0], frame.shape[1],
               ctypes.byref(r), ctypes.byref(c))
        out = np.empty((r.value, c.value), dtype=np.float32).view(View)
        xmin, xmax = ctypes.c_double(), ctypes.c_double()
        used = (ctypes.c_double * 4)()
        h.call("sp_flat_view_get", as_ptr(out, ctypes.c_float), out.size, ctypes.byref(xmin),
               ctypes.byref(xmax), used)
        out.x_min_mm, out.x_max_mm = xmin.value, xmax.value
        out.eye_x_mm, out.eye_z_mm, out.focus_mm, out.pupil_mm = list(used)
        return out
