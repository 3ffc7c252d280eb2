"""test_scanplane.py -- the Python package against independent computations
and against the `scanplane` program.

Run by scripts/test-install.sh against the installed tree (PYTHONPATH =
the installed package, SCANPLANE_LIBRARY unset, the installed program on
PATH) and by CTest's python/pytest against the build tree.  Uses Debian's
python3-numpy and python3-pytest only.

Independent references: the README's closed form of a point's fringe,
summed directly in numpy with its Nyquist interval computed from the
formula (not the library's); |O + R|^2 expanded by hand; superposition;
a point reconstructing at its own position; the CLI's own outputs.
"""
import json
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

import scanplane

LAMBDA_MM = 632.8e-6
PITCH = 0.001


def small_display(**over):
    """Every key the tests depend on, set explicitly (other work changes the
    defaults)."""
    d = {"scanplanes": 2, "samples": 4096, "pitch_mm": PITCH, "wavelength_nm": 632.8,
         "reference_angle_deg": 3.0, "nyquist": "seed", "intensity": "bipolar",
         "falloff": "inverse_r", "reference_amplitude": 1.0, "viewer_distance_mm": 600.0,
         "scanplane_spacing_mm": 0.4}
    d.update(over)
    return d


def sample_x(n):
    return (np.arange(n) - 0.5 * (n - 1)) * PITCH


def nyquist_range(x0, z0, theta_deg, n, single_sideband=False):
    """README: s in [sin t - l/2p, sin t + l/2p] (seed) or [sin t, ...]
    (single sideband), x = x0 + |z0| s / sqrt(1 - s^2), clipped to the line."""
    st = math.sin(math.radians(theta_deg))
    half = LAMBDA_MM / (2 * PITCH)
    s0, s1 = (st if single_sideband else st - half), st + half
    edge = 0.5 * n * PITCH

    def x_at(s):
        return x0 + abs(z0) * s / math.sqrt(1 - s * s)

    return max(x_at(s0), -edge), min(x_at(s1), edge)


def direct_field(points, theta_deg, n, falloff=lambda r: 1 / r, regions=None):
    """U(x) = sum a g(r) exp(i (k r + phi - k x sin t)) over each point's
    contribution range (and regions), one scanplane."""
    x = sample_x(n)
    k = 2 * math.pi / LAMBDA_MM
    st = math.sin(math.radians(theta_deg))
    u = np.zeros(n, dtype=np.complex128)
    for idx, (x0, z0, phi, a) in enumerate(points):
        lo, hi = nyquist_range(x0, z0, theta_deg, n)
        mask = (x >= lo) & (x <= hi)
        if regions is not None and regions[idx] is not None:
            vis = np.zeros(n, dtype=bool)
            for (r0, r1) in regions[idx]:
                vis |= (x >= r0) & (x <= r1)
            mask &= vis
        r = np.hypot(x - x0, z0)
        u += np.where(mask, a * falloff(r) * np.exp(1j * (k * r + phi - k * x * st)), 0)
    return u


def cli():
    exe = os.environ.get("SP_CLI") or shutil.which("scanplane")
    if not exe:
        pytest.skip("the scanplane program is not on PATH")
    return exe


def run_cli(*args, cwd=None):
    p = subprocess.run([cli(), *args], capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, p.stderr
    return p


# --------------------------------------------------------------------------

def test_version_matches_program():
    out = run_cli("--version").stdout
    assert out.split()[1] == scanplane.__version__


def test_one_point_fringe_is_the_direct_sum():
    pts = np.array([[1, 0.25, -5.0, 0.7, 0.9]])
    f = scanplane.fringe(pts, display=small_display(), backend="reference")
    assert isinstance(f, np.ndarray) and f.dtype == np.float32
    assert f.shape == (2, 4096)
    want = 2 * direct_field([(0.25, -5.0, 0.7, 0.9)], 3.0, 4096).real
    x = sample_x(4096)
    lo, hi = nyquist_range(0.25, -5.0, 3.0, 4096)
    inner = (np.abs(x - lo) > 1e-9) & (np.abs(x - hi) > 1e-9)
    assert np.count_nonzero(want) > 1000 and np.count_nonzero(want) < 4096
    np.testing.assert_allclose(f[1][inner], want[inner], atol=1e-6 * np.abs(want).max())
    assert not f[0].any()  # the other scanplane is empty
    # the fast backend agrees to its documented accuracy
    fast = scanplane.fringe(pts, display=small_display())
    assert np.abs(fast - f).max() < 1e-4 * np.abs(f).max()


def test_full_intensity_and_superposition():
    pts = [(0.1, -7.0, 0.0, 1.0), (-0.4, -12.0, 2.1, 0.6), (0.9, -20.0, 4.0, 1.3)]
    rows = np.array([[0, *p] for p in pts])
    d = small_display(scanplanes=1, intensity="full", reference_amplitude=0.7,
                      falloff="inverse_sqrt_r")
    f = scanplane.fringe(rows, display=d, backend="reference")[0]
    u = direct_field(pts, 3.0, 4096, falloff=lambda r: 1 / np.sqrt(r))
    want = np.abs(u) ** 2 + 0.7 ** 2 + 2 * 0.7 * u.real
    x = sample_x(4096)
    edges = [e for p in pts for e in nyquist_range(p[0], p[1], 3.0, 4096)]
    inner = np.all([np.abs(x - e) > 1e-9 for e in edges], axis=0)
    np.testing.assert_allclose(f[inner], want[inner], rtol=0, atol=2e-6 * want.max())
    # bipolar fringes add: fringe(a + b) = fringe(a) + fringe(b)
    db = small_display(scanplanes=1)
    whole = scanplane.fringe(rows, display=db, backend="reference")
    parts = sum(scanplane.fringe(rows[i:i + 1], display=db, backend="reference")
                for i in range(3))
    np.testing.assert_allclose(whole, parts, atol=1e-6)


def test_threads_zero_means_all_cores_and_changes_nothing():
    rng = np.random.default_rng(5)
    rows = np.column_stack([rng.integers(0, 4, 40), rng.uniform(-1, 1, 40),
                            rng.uniform(-30, -5, 40), rng.uniform(0, 6, 40),
                            rng.uniform(0.5, 1, 40)])
    d = small_display(scanplanes=4)
    a = scanplane.fringe(rows, display=d, threads=0)
    b = scanplane.fringe(rows, display=d, threads=1)
    np.testing.assert_array_equal(a, b)


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return str(path)


POINTS = ("# ordinal x z phase amplitude [nregions start end ...]\n"
          "0 -1.0 -20.0 0.0 1.0 1 -1.2 0.4\n"
          "1  0.5 -35.0 1.2 0.8\n"
          "scanplane 1\n"
          "0  0.3 -10.0 0.3 1.0 2 -0.9 -0.2 0.1 1.5\n"
          "1  0.0 -14.0 0.0 1.0 1 -1.0 1.0 linear 0.25\n")


def test_read_points_rows_and_visibility(tmp_path):
    p = scanplane.read_points(write(tmp_path / "p.hiro", POINTS))
    assert isinstance(p, np.ndarray) and p.shape == (4, 5) and p.dtype == np.float64
    np.testing.assert_array_equal(p, [[0, -1.0, -20.0, 0.0, 1.0], [0, 0.5, -35.0, 1.2, 0.8],
                                      [1, 0.3, -10.0, 0.3, 1.0], [1, 0.0, -14.0, 0.0, 1.0]])
    np.testing.assert_array_equal(p.nregions, [1, -1, 2, 1])
    np.testing.assert_array_equal(p.regions, [[-1.2, 0.4], [-0.9, -0.2], [0.1, 1.5],
                                              [-1.0, 1.0]])
    assert np.isnan(p.a_end[:3]).all() and p.a_end[3] == 0.25
    # a slice is a plain point array again
    assert p[:2].nregions is None


def test_fringe_of_a_point_file_matches_the_program(tmp_path):
    path = write(tmp_path / "p.hiro", POINTS)
    d = small_display()
    ours = scanplane.fringe(scanplane.read_points(path), display=d)
    args = [a for k, v in d.items() for a in ("--set", "%s=%s" % (k, v))]
    run_cli("fringe", path, "-o", str(tmp_path / "f.npy"), "-q", *args)
    theirs = np.load(tmp_path / "f.npy")
    np.testing.assert_array_equal(ours, theirs)
    # and the regions matter: without them the fringe differs
    plain = scanplane.fringe(np.asarray(scanplane.read_points(path)), display=d)
    assert np.abs(plain - ours).max() > 0.01
    # direct sum of scanplane 0 (regions, constant amplitudes)
    want = 2 * direct_field([(-1.0, -20.0, 0.0, 1.0), (0.5, -35.0, 1.2, 0.8)], 3.0, 4096,
                            regions=[[(-1.2, 0.4)], None]).real
    x = sample_x(4096)
    inner = (np.abs(x + 1.2) > 1e-9) & (np.abs(x - 0.4) > 1e-9)
    assert np.abs(ours[0][inner] - want[inner]).max() < 1e-4 * np.abs(want).max()


def test_occlude_matches_the_program(tmp_path):
    d = {"scanplanes": 16, "samples": 4096}
    pts = scanplane.occlude(None, display=d, frame=2, seed=3)
    assert pts.shape[1] == 5 and pts.shape[0] > 10
    assert (pts.nregions >= 1).all()
    assert pts.display["samples"] == 4096 and pts.display["scanplanes"] == 16
    run_cli("occlude", "-o", str(tmp_path / "o.hiro"), "--frame", "2", "--seed", "3", "-q",
            "--set", "scanplanes=16", "--set", "samples=4096")
    cli_pts = scanplane.read_points(str(tmp_path / "o.hiro"))
    np.testing.assert_allclose(pts, cli_pts, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(pts.nregions, cli_pts.nregions)
    np.testing.assert_allclose(pts.regions, cli_pts.regions, rtol=0, atol=1e-9)
    # its fringe uses the scene's display and the visible regions
    f = scanplane.fringe(pts)
    assert f.shape == (16, 4096)
    g = scanplane.fringe(cli_pts, display=pts.display)
    np.testing.assert_allclose(f, g, atol=1e-5 * np.abs(f).max())


def test_occlude_scene_file(tmp_path):
    scene = write(tmp_path / "s.yaml",
                  "display:\n  scanplanes: 8\n  samples: 2048\n"
                  "objects:\n  - model: {shape: box, size: [3, 2, 1.5]}\n"
                  "    transform:\n      - translate: [0, 0, -15]\n")
    pts = scanplane.occlude(scene, random_phase=False)
    assert pts.display["scanplanes"] == 8
    assert len(pts) > 0 and (pts[:, 3] == 0).all()
    assert (pts[:, 2] < -13).all() and (pts[:, 2] > -17).all()


def test_view_reconstructs_a_point_where_it_was_put():
    x0, z0 = 0.3, -15.0
    d = small_display(scanplanes=1, samples=8192, reference_angle_deg=0.0,
                      nyquist="single_sideband")
    f = scanplane.fringe([[0, x0, z0, 0.0, 1.0]], display=d)
    eye_x = 150.0 * math.tan(math.asin(LAMBDA_MM / (4 * PITCH)))
    v = scanplane.view(f, eye=(eye_x, 150.0), focus=z0, pupil=2.0, virtual_only=True)
    assert isinstance(v, np.ndarray) and v.dtype == np.float32 and v.shape[0] == 1
    assert v.eye_z_mm == 150.0 and v.focus_mm == z0 and v.pupil_mm == 2.0
    xs = v.x_mm()
    peak = xs[np.argmax(v[0])]
    resolution = LAMBDA_MM * (150.0 - z0) / 2.0
    assert abs(peak - x0) < resolution
    # defocused, the image of the point spreads: its peak drops
    blurred = scanplane.view(f, eye=(eye_x, 150.0), focus=0.0, pupil=2.0, virtual_only=True,
                             span=(xs[0], xs[-1]), columns=v.shape[1])
    assert blurred.max() < 0.5 * v.max()


def test_view_matches_the_program(tmp_path):
    d = small_display(scanplanes=2, samples=4096)
    f = scanplane.fringe([[0, 0.2, -10.0, 0.0, 1.0], [1, -0.3, -12.0, 1.0, 1.0]], display=d)
    np.save(tmp_path / "f.npy", f)
    # the sidecar the program needs: written by `scanplane fringe` itself
    path = write(tmp_path / "p.hiro", "0 0.2 -10.0 0.0 1.0\nscanplane 1\n0 -0.3 -12.0 1.0 1.0\n")
    args = [a for k, v in d.items() for a in ("--set", "%s=%s" % (k, v))]
    run_cli("fringe", path, "-o", str(tmp_path / "g.npy"), "-q", *args)
    run_cli("view", str(tmp_path / "g.npy"), "-o", str(tmp_path / "v.npy"), "--eye", "1,200",
            "--focus", "-10", "--pupil", "2.5", "-q")
    theirs = np.load(tmp_path / "v.npy")
    ours = scanplane.view(str(tmp_path / "g.npy"), eye=(1.0, 200.0), focus=-10.0, pupil=2.5)
    np.testing.assert_allclose(ours, theirs, rtol=1e-5, atol=1e-6 * theirs.max())
    side = json.load(open(tmp_path / "v.json"))
    assert abs(side["x_min_mm"] - ours.x_min_mm) < 1e-9


def test_read_fringe_round_trip(tmp_path):
    path = write(tmp_path / "p.hiro", "0 0.2 -10.0 0.0 1.0\n")
    d = small_display(scanplanes=1, samples=2048)
    args = [a for k, v in d.items() for a in ("--set", "%s=%s" % (k, v))]
    run_cli("fringe", path, "-o", str(tmp_path / "g.npy"), "-o", str(tmp_path / "g.png"), "-q",
            *args)
    f = scanplane.read_fringe(str(tmp_path / "g.npy"))
    np.testing.assert_array_equal(f, np.load(tmp_path / "g.npy"))
    assert f.display["samples"] == 2048 and f.display["reference_angle_deg"] == 3.0
    png = scanplane.read_fringe(str(tmp_path / "g.png"))  # 8-bit: within a level
    assert np.abs(png - f).max() <= (f.max() - f.min()) / 255 * 0.51 + 1e-6


def test_display_defaults_and_overrides():
    d = scanplane.display({"preset": "mark2", "samples": 1024})
    assert d["samples"] == 1024 and d["scanplanes"] == 144


def test_errors_carry_the_library_message(tmp_path):
    with pytest.raises(scanplane.ScanplaneError, match="did you mean 'samples'"):
        scanplane.fringe([[0, 0, -5, 0, 1]], display={"sampels": 1024})
    with pytest.raises(scanplane.ScanplaneError) as e:
        scanplane.read_points(str(tmp_path / "missing.hiro"))
    assert "missing.hiro" in str(e.value) and e.value.status == "SP_ERR_IO"
    bad = write(tmp_path / "bad.hiro", "0 1.0 -5.0 0.0\n")
    with pytest.raises(scanplane.ScanplaneError, match="bad.hiro:1"):
        scanplane.read_points(bad)
    with pytest.raises(scanplane.ScanplaneError, match="scanplane 0.5"):
        scanplane.fringe([[0.5, 0, -5, 0, 1]], display=small_display())
    with pytest.raises(scanplane.ScanplaneError):
        scanplane.fringe([[0, 0, 2.0, 0, 1]], display=small_display())  # z >= 0
    with pytest.raises(scanplane.ScanplaneError, match="scanplane 7"):
        scanplane.fringe([[7, 0, -5, 0, 1]], display=small_display())
    with pytest.raises(scanplane.ScanplaneError, match="frame 99"):
        scanplane.occlude(None, frame=99)
    with pytest.raises(ValueError, match="shape"):
        scanplane.fringe(np.zeros((3, 4)), display=small_display())
    with pytest.raises(scanplane.ScanplaneError, match="2 scanplanes x 4096"):
        scanplane.view(np.zeros((3, 10), dtype=np.float32), display=small_display())
    with pytest.raises(ValueError, match="z_mm must be > 0"):
        scanplane.view(np.zeros((2, 4096), dtype=np.float32), display=small_display(),
                       eye=(0, -3))
    with pytest.raises(TypeError):
        scanplane.fringe([[0, 0, -5, 0, 1]], display={"samples": [1, 2]})


def test_empty_point_set_gives_a_zero_fringe():
    f = scanplane.fringe(np.zeros((0, 5)), display=small_display())
    assert f.shape == (2, 4096) and not f.any()
