#!/usr/bin/env python3
"""The Python module `bccvol` (python/, docs/DESIGN.md §python) against the CLI it wraps.

Run by ctest as python.module (PYTHONPATH=build/python, BCCVOL_BINARY=build/bccvol):
numpy round trips through every writable format, reconstruct against `bccvol eval --at`
for every kernel and form, the exceptions and their messages against the CLI's, a volume
from numpy against the same volume read from a file, the operations against their
commands, and the README example as written.
"""
import json
import os
import pathlib
import re
import subprocess
import sys
import time

import numpy as np
import pytest

import bccvol

ROOT = pathlib.Path(__file__).resolve().parent.parent
BINARY = os.environ.get("BCCVOL_BINARY", str(ROOT / "build" / "bccvol"))


def cli(*args, check=True):
    """Runs the CLI; returns (rc, stdout, the one stderr line without its 'bccvol: ...' prefix)."""
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"bccvol {' '.join(map(str, args))}: {r.stderr}")
    msg = re.sub(r"^bccvol: (usage error|error): ", "", r.stderr.strip().splitlines()[-1]) if r.stderr.strip() else ""
    return r.returncode, r.stdout, msg


KERNELS = bccvol.kernels()
NAMES = [k["name"] for k in KERNELS]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A CC and a BCC volume of Marschner-Lobb samples, written by the CLI, pad 1."""
    d = tmp_path_factory.mktemp("vol")
    cc, bcc = d / "cc.nrrd", d / "bcc.vdb"
    cli("resample", "--function", "ml", "--lattice", "cc", "--size", "12x11x10", "--pad", "1", "-q", "-o", cc)
    cli("resample", "--function", "ml", "--lattice", "bcc", "--size", "8x9x10", "--pad", "1", "-q", "-o", bcc)
    return {"cc": cc, "bcc": bcc, "dir": d}


@pytest.fixture(scope="module")
def loaded(files):
    """The same two volumes read once (a VDB read starts the guarded reader's child)."""
    return {kind: bccvol.read(str(files[kind])) for kind in ("cc", "bcc")}


def random_volume(kind, pad, rng):
    if kind == "cc":
        return bccvol.from_numpy(rng.standard_normal((5, 6, 7)).astype(np.float32), spacing=(0.5, 0.25, 1.0),
                                 origin=(-1, 0, 2), pad=pad, coefficients="cc-tricubic")
    cosets = [rng.standard_normal((4, 5, 3)).astype(np.float32) for _ in range(2)]
    return bccvol.from_numpy(cosets, spacing=0.125, origin=(0, -1, 0.5), pad=pad, coefficients="bcc-quintic")


def scanner(v, pts):
    """Box coordinates (..., 3) to the volume's scanner space through its world frame."""
    m = np.array(v.frame["affine"])
    return pts @ m[:3, :3].T + m[:3, 3]


def writable():
    for f in bccvol.formats():
        if f["writable"]:
            for kind in f["lattices"]:
                yield f["write_extension"], kind


@pytest.mark.parametrize("ext,kind", list(writable()))
@pytest.mark.parametrize("pad", [0, 1])
def test_numpy_round_trip_every_writable_format(tmp_path, ext, kind, pad):
    rng = np.random.default_rng(7)
    v = random_volume(kind, pad, rng)
    path = tmp_path / f"v{ext}"
    nifti = ext in (".nii", ".nii.gz")
    if nifti:  # NIfTI holds samples only: coefficients are refused, not silently made samples
        with pytest.raises(bccvol.Error, match="NIfTI output expected samples"):
            v.write(str(path))
        assert not path.exists()
        v = bccvol.from_numpy(v.coset(0).copy(), spacing=v.steps, origin=v.box[0], pad=pad)
    v.write(str(path))
    w = bccvol.read(str(path))
    assert (w.kind, w.stored_dims) == (v.kind, v.stored_dims)
    if ext == ".vdb":  # NRRD has no padding: its grid is the stored samples, over the padded box
        assert (w.size, w.pad) == (v.size, v.pad)
        np.testing.assert_allclose(np.array(w.box), np.array(v.box), rtol=1e-12, atol=1e-12)
    for c in range(v.coset_count):
        assert np.array_equal(w.coset(c), v.coset(c))  # float32 in, float32 out: bit for bit
        # at the same places in the scanner's space (a NIfTI box starts at 0, its frame holds the rest)
        np.testing.assert_allclose(scanner(w, w.world_points(c)), scanner(v, v.world_points(c)), rtol=0, atol=1e-9)
    if nifti:  # no key/value metadata in NIfTI
        return
    assert w.meta["bccvol:version"] == bccvol.__version__
    assert w.coefficients == v.coefficients != "samples"  # what the values are travels with them


def test_at_least_the_known_formats_are_written():
    assert {(e, k) for e, k in writable()} >= {(".vdb", "cc"), (".vdb", "bcc"), (".nrrd", "cc")}


def test_cosets_are_views_without_a_copy(files):
    v = bccvol.read(str(files["bcc"]))
    a = v.coset(1)
    assert a.shape == v.stored_dims and a.dtype == np.float32 and a.flags.f_contiguous
    assert a.base is not None and not a.flags.owndata
    before = v.reconstruct([[0.1, 0.2, 0.3]], "bcc-linear")
    a[:] = 2.5  # writes the volume's own memory
    assert np.all(v.coset(1) == 2.5)
    v.coset(0)[:] = 2.5
    assert v.reconstruct([[0.1, 0.2, 0.3]], "bcc-linear")[0] == pytest.approx(2.5, abs=1e-12)
    assert before[0] != pytest.approx(2.5)
    del v  # the array keeps the volume alive
    assert np.all(a == 2.5)


def test_sample_positions_are_the_lattice(files, loaded):
    v = loaded["bcc"]
    pts = v.world_points(1)
    assert pts.shape == v.stored_dims + (3,)
    p = v.pad
    assert tuple(pts[p + 2, p + 1, p + 3]) == pytest.approx(v.sample_world(1, 2, 1, 3))
    lo, hi = v.box
    assert tuple(pts[p, p, p]) == pytest.approx(tuple(np.array(lo) + np.array(v.steps)))  # the secondary coset's first
    assert tuple(v.world_points(0)[p, p, p]) == pytest.approx(lo)


def test_from_numpy_equals_the_same_volume_read_from_a_file(tmp_path):
    rng = np.random.default_rng(3)
    data = (rng.random((9, 8, 7)) * 1000).astype(np.int16)
    raw = tmp_path / "scan.raw"
    data.ravel(order="F").tofile(raw)  # x fastest, as a raw scan is stored
    spacing = (0.9, 0.8, 1.5)
    f = bccvol.read(str(raw), dims="9x8x7", type="int16", spacing="0.9,0.8,1.5")
    n = bccvol.from_numpy(data, spacing=spacing)
    assert (n.kind, n.size, n.pad, n.coefficients) == (f.kind, f.size, f.pad, f.coefficients)
    np.testing.assert_allclose(np.array(n.box), np.array(f.box), rtol=0, atol=1e-12)
    np.testing.assert_allclose(n.steps, f.steps, rtol=1e-12)
    assert np.array_equal(n.coset(0), f.coset(0))
    pts = rng.uniform(-1, 12, (500, 3))
    assert np.array_equal(n.reconstruct(pts, "cc-trilinear"), f.reconstruct(pts, "cc-trilinear"))


def test_from_numpy_bcc_equals_the_file_it_came_from(files, loaded):
    f = loaded["bcc"]
    n = bccvol.from_numpy([f.coset(0).copy(), f.coset(1).copy()], box=f.box, pad=f.pad)
    assert (n.kind, n.size, n.pad, n.box, n.steps) == (f.kind, f.size, f.pad, f.box, f.steps)
    # Spacing and origin say the same as the box.
    m = bccvol.from_numpy([f.coset(0), f.coset(1)], spacing=f.steps, origin=f.box[0], pad=f.pad)
    np.testing.assert_allclose(np.array(m.box), np.array(f.box), rtol=1e-12, atol=1e-12)
    pts = np.random.default_rng(1).uniform(-0.6, 0.6, (300, 3))
    assert np.array_equal(n.reconstruct(pts, "bcc-dc"), f.reconstruct(pts, "bcc-dc"))


def write_points(path, pts):
    path.write_text("".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in pts))


# Every kernel in pp-form; the B-form on one kernel of each lattice shows that form reaches the evaluator.
@pytest.mark.parametrize("name,form", [(n, "pp") for n in NAMES] + [("cc-tricubic", "b"), ("bcc-quintic", "b")])
def test_reconstruct_equals_eval_at(files, loaded, tmp_path, name, form):
    kernel = next(k for k in KERNELS if k["name"] == name)
    path = files[kernel["lattice"]]
    v = loaded[kernel["lattice"]]
    lo, hi = (np.array(c) for c in v.box)
    rng = np.random.default_rng(11)
    # Inside the box, and a margin beyond it (the padding, then clamp to edge).
    pts = lo + (hi - lo) * rng.uniform(-0.15, 1.15, (257, 3))
    at = tmp_path / "points.txt"
    write_points(at, pts)
    rc, out, msg = cli("eval", path, "--kernel", name, "--form", form, "--at", at, "--force", check=False)
    if rc != 0:  # a form the kernel lacks: the same refusal
        with pytest.raises((bccvol.Error, ValueError), match=re.escape(msg)):
            v.reconstruct(pts, name, form, force=True)
        return
    want = np.array([[float(t) for t in line.split()] for line in out.splitlines()])
    got = v.reconstruct(pts, name, form, force=True)
    assert got.shape == (len(pts),) and got.dtype == np.float64
    np.testing.assert_array_equal(want[:, :3], pts)
    np.testing.assert_allclose(got, want[:, 3], rtol=0, atol=1e-6)


def test_coefficient_rule_as_the_cli(files, loaded, tmp_path):
    at = tmp_path / "p.txt"
    write_points(at, [(0.1, 0.2, 0.3)])
    v = loaded["bcc"]
    for k in KERNELS:
        if k["lattice"] != "bcc":
            continue
        rc, _, msg = cli("eval", files["bcc"], "--kernel", k["name"], "--at", at, check=False)
        if k["interpolating"]:
            assert rc == 0
            v.reconstruct([(0.1, 0.2, 0.3)], k["name"])
        else:
            assert rc == 1
            with pytest.raises(bccvol.Error) as e:
                v.reconstruct([(0.1, 0.2, 0.3)], k["name"])
            assert str(e.value) == msg


def test_prefiltered_coefficients_reconstruct_without_force(files, loaded, tmp_path):
    v = loaded["bcc"]
    c = bccvol.prefilter(v, "bcc-quintic")
    assert c.coefficients == "bcc-quintic" and v.coefficients == "samples"
    out = tmp_path / "c.vdb"
    cli("prefilter", files["bcc"], "--kernel", "bcc-quintic", "-q", "-o", out)
    f = bccvol.read(str(out))
    assert np.array_equal(c.coset(0), f.coset(0)) and np.array_equal(c.coset(1), f.coset(1))
    for key in ("bccvol:min_G", "bccvol:condition", "bccvol:noise_gain", "bccvol:epsilon"):
        assert c.meta[key] == f.meta[key]
    # Interpolation: the coefficients reproduce the samples at the sample positions.
    pts = v.world_points(0)[1:-1, 1:-1, 1:-1].reshape(-1, 3)
    np.testing.assert_allclose(c.reconstruct(pts, "bcc-quintic"), v.coset(0)[1:-1, 1:-1, 1:-1].ravel(),
                               atol=2e-4)
    with pytest.raises(bccvol.Error, match="holds coefficients for 'bcc-quintic', expected samples"):
        bccvol.prefilter(c, "bcc-quintic")


def test_prefilter_report_equals_the_cli(files, loaded):
    _, out, _ = cli("prefilter", files["bcc"], "--kernel", "bcc-quintic", "--report", "--json")
    want = json.loads(out)
    got = bccvol.prefilter_report(loaded["bcc"], "bcc-quintic")
    for key, value in want.items():
        assert got[key] == (pytest.approx(value, rel=1e-12) if isinstance(value, float) else value), key


def test_eval_equals_the_cli(files, loaded):
    _, out, _ = cli("eval", files["cc"], "--kernel", "cc-trilinear", "--function", "ml", "--samples", "5000", "--seed", "4", "--json")
    want = json.loads(out)
    got = bccvol.eval(loaded["cc"], "cc-trilinear", function="ml", samples=5000, seed=4)
    for key in ("l1_mean", "l1_std", "l2_mean", "l2_std", "max_error", "samples", "function", "size", "pad"):
        assert got[key] == (pytest.approx(want[key], rel=1e-12) if isinstance(want[key], float) else want[key]), key


def test_the_world_frame_is_the_files(tmp_path):
    """A NIfTI scan's sform comes through as the volume's frame: voxel (i, j, k) of the scan at
    affine @ (box coordinates), box coordinates being index times spacing."""
    nib = pytest.importorskip("nibabel")
    aff = np.array([[0.9, 0, 0, -90.0], [0, 1.1, 0, -125.0], [0, 0, 1.2, -71.0], [0, 0, 0, 1]])
    img = nib.Nifti1Image(np.arange(6 * 7 * 8, dtype=np.int16).reshape(6, 7, 8), aff)
    img.set_sform(aff, code=1)
    img.set_qform(aff, code=1)
    path = tmp_path / "scan.nii.gz"
    nib.save(img, str(path))
    v = bccvol.read(str(path))
    f = v.frame
    assert f["sform_code"] == 1
    m = np.array(f["affine"])
    steps = np.array(v.steps)
    lo = np.array(v.box[0])
    for ijk in ((0, 0, 0), (5, 6, 7), (2, 3, 4)):
        world = m @ np.append(lo + steps * np.array(ijk), 1.0)
        np.testing.assert_allclose(world[:3], (aff @ np.append(ijk, 1.0))[:3], atol=1e-5)
    assert bccvol.from_numpy(np.zeros((4, 4, 4), np.float32)).frame["affine"][0] == (1.0, 0.0, 0.0, 0.0)


def test_eval_needs_a_truth_as_the_cli_does(files, loaded):
    code, _, err = cli("eval", files["cc"], "--kernel", "cc-trilinear", check=False)
    assert code == 2
    with pytest.raises(ValueError) as e:
        bccvol.eval(loaded["cc"], "cc-trilinear")
    assert str(e.value) in err and "given neither" in str(e.value)


def test_eval_against_a_reference_equals_the_cli(files, loaded, tmp_path):
    ref = tmp_path / "ref.nrrd"
    cli("resample", "--function", "ml", "--lattice", "cc", "--size", "21", "-q", "-o", ref)
    _, out, _ = cli("eval", files["bcc"], "--kernel", "bcc-linear", "--reference", ref, "--json")
    want = json.loads(out)
    for reference in (str(ref), bccvol.read(str(ref))):
        got = bccvol.eval(loaded["bcc"], "bcc-linear", reference=reference)
        for key in ("rmse", "psnr", "peak", "points", "eligible_points", "margin", "l2_mean", "max_error"):
            assert got[key] == pytest.approx(want[key], rel=1e-12), key


def test_resample_equals_the_cli(files, loaded, tmp_path):
    out = tmp_path / "r.vdb"
    cli("resample", files["cc"], "--kernel", "cc-tricubic", "--lattice", "bcc", "--size", "6x6x8", "-q", "-o", out)
    f = bccvol.read(str(out))
    r = bccvol.resample(loaded["cc"], lattice="bcc", size="6x6x8", kernel="cc-tricubic")
    assert (r.kind, r.size, r.box) == (f.kind, f.size, f.box)
    assert np.array_equal(r.coset(0), f.coset(0)) and np.array_equal(r.coset(1), f.coset(1))
    assert r.meta["bccvol:source"] == f.meta["bccvol:source"].replace(str(files["cc"]), str(files["cc"]))
    g = bccvol.resample("ml", lattice="cc", size=(12, 11, 10), pad=1)
    assert np.array_equal(g.coset(0), loaded["cc"].coset(0))


def test_plan_equals_the_cli():
    args = dict(target=1e-2, samples=2000, max_samples=8192)
    _, out, _ = cli("plan", "--target-error", args["target"], "--samples", args["samples"], "--max-samples",
                    args["max_samples"], "--no-frame", "--json", "-q")
    want = [json.loads(line) for line in out.splitlines()]
    got = bccvol.plan("ml", **args)
    assert [(r["kernel"], r["method"]) for r in got] == [(r["kernel"], r["method"]) for r in want]
    for w, g in zip(want, got):
        for key in ("reached", "size", "samples", "error", "lattices_tried", "fewest_samples"):
            assert g[key] == (pytest.approx(w[key], rel=1e-12) if isinstance(w[key], float) else w[key]), key
        assert g["trials"][-1][0] <= 8192 * 1.1 and len(g["trials"]) == g["lattices_tried"]


def test_reconstruct_releases_the_gil(loaded):
    """Another Python thread runs while reconstruct works (it would not if the GIL were held)."""
    import threading
    v = loaded["bcc"]
    lo, hi = (np.array(c) for c in v.box)
    pts = lo + (hi - lo) * np.random.default_rng(5).random((400_000, 3))
    span = []

    def work():
        t0 = time.perf_counter()
        v.reconstruct(pts, "bcc-cwcb", force=True)
        span.extend((t0, time.perf_counter()))

    t = threading.Thread(target=work)
    stamps = []
    t.start()
    while t.is_alive():
        stamps.append(time.perf_counter())
    t.join()
    # Held, the GIL would stop this thread for the whole call but the moments before it starts
    # (a switch interval, 5 ms): one gap between its ticks as long as the call.
    inside = [span[0]] + [x for x in stamps if span[0] < x < span[1]] + [span[1]]
    gap = max(b - a for a, b in zip(inside, inside[1:]))
    assert gap < 0.5 * (span[1] - span[0]), (gap, span[1] - span[0])


# ---- exceptions: bccvol.Error for data, ValueError for usage, the CLI's messages ----

def test_unknown_kernel_is_a_value_error_with_the_cli_message(files, loaded, tmp_path):
    at = tmp_path / "p.txt"
    write_points(at, [(0, 0, 0)])
    rc, _, msg = cli("eval", files["cc"], "--kernel", "cc-cubic", "--at", at, check=False)
    assert rc == 2
    with pytest.raises(ValueError) as e:
        loaded["cc"].reconstruct([(0, 0, 0)], "cc-cubic")
    assert str(e.value) == msg and not isinstance(e.value, bccvol.Error)


def test_missing_file_is_an_error_with_the_cli_message(tmp_path):
    missing = tmp_path / "missing.vdb"
    rc, _, msg = cli("info", missing, check=False)
    assert rc == 1
    with pytest.raises(bccvol.Error) as e:
        bccvol.read(str(missing))
    assert str(e.value) == msg


def test_wrong_lattice_is_an_error_with_the_cli_message(files, loaded, tmp_path):
    at = tmp_path / "p.txt"
    write_points(at, [(0, 0, 0)])
    rc, _, msg = cli("eval", files["bcc"], "--kernel", "cc-trilinear", "--at", at, check=False)
    assert rc == 1
    with pytest.raises(bccvol.Error) as e:
        loaded["bcc"].reconstruct([(0, 0, 0)], "cc-trilinear")
    # The CLI's line, less the hint about its --kernel option that it appends.
    assert msg.startswith(str(e.value)) and "--kernel" in msg[len(str(e.value)):]


def test_unwritable_name_is_a_value_error_with_the_cli_message(files, tmp_path):
    bad = tmp_path / "x.nii.gz"  # NIfTI holds CC only
    rc, _, msg = cli("resample", "--function", "ml", "--lattice", "bcc", "--size", "4x4x4", "-o", bad, check=False)
    assert rc == 2
    with pytest.raises(ValueError) as e:
        bccvol.read(str(files["bcc"])).write(str(bad))
    assert str(e.value) == msg
    assert not bad.exists()


def test_nonfinite_numpy_is_refused_unless_allowed():
    a = np.zeros((4, 4, 4), np.float32)
    a[1, 2, 3] = np.nan
    with pytest.raises(bccvol.Error, match=r"1 non-finite sample \(first NaN at coset 0 index \(1,2,3\)\)"):
        bccvol.from_numpy(a, name="a")
    v = bccvol.from_numpy(a, allow_nonfinite=True)
    with pytest.raises(bccvol.Error, match="non-finite"):
        v.reconstruct([(0, 0, 0)], "cc-nearest")
    assert np.isnan(v.reconstruct([(1, 2, 3)], "cc-nearest", allow_nonfinite=True)[0])


def test_bad_shapes_are_value_errors():
    with pytest.raises(ValueError, match=r"expected 3-D arrays indexed \[x, y, z\], given shape \(4, 4\)"):
        bccvol.from_numpy(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="two bcc cosets of one shape"):
        bccvol.from_numpy([np.zeros((4, 4, 2)), np.zeros((4, 4, 3))])
    with pytest.raises(ValueError, match="box and spacing/origin"):
        bccvol.from_numpy(np.zeros((4, 4, 4)), spacing=1, box=((0, 0, 0), (1, 1, 1)))
    v = bccvol.from_numpy(np.zeros((4, 4, 4)))
    with pytest.raises(ValueError, match=r"expected an \(N, 3\) array of world points, given shape \(5, 2\)"):
        v.reconstruct(np.zeros((5, 2)), "cc-nearest")
    with pytest.raises(ValueError, match="unknown form"):
        v.reconstruct(np.zeros((5, 3)), "cc-nearest", "c")


def test_kernels_are_the_registry():
    _, out, _ = cli("kernels", "--json")
    want = [json.loads(line) for line in out.splitlines()]
    assert [k["name"] for k in want] == NAMES
    for w, g in zip(want, KERNELS):
        assert w == g


def test_readme_example_runs_as_written(tmp_path):
    nibabel = pytest.importorskip("nibabel")
    pytest.importorskip("matplotlib")
    readme = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- python-example -->\s*```python\n(.*?)```", readme, re.S)
    assert m, "README.md: no ```python block after <!-- python-example -->"
    # The scan the example loads: a Marschner-Lobb CT-like volume with a spacing and an origin.
    x, y, z = np.meshgrid(*(np.linspace(-1, 1, n) for n in (40, 36, 30)), indexing="ij")
    scan = (1000 * np.exp(-3 * (x * x + y * y + z * z)) + 10 * np.sin(6 * x)).astype(np.int16)
    affine = np.diag([0.8, 0.9, 1.25, 1.0])
    affine[:3, 3] = (-16, -14, -20)
    nibabel.save(nibabel.Nifti1Image(scan, affine), str(tmp_path / "scan.nii.gz"))
    r = subprocess.run([sys.executable, "-c", m.group(1)], cwd=tmp_path, capture_output=True, text=True,
                       env={**os.environ, "MPLBACKEND": "Agg",
                            "PYTHONPATH": os.path.dirname(os.path.abspath(bccvol.__file__))})
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "slice.png").stat().st_size > 1000
    assert re.search(r"RMSE [0-9.e+-]+, PSNR [0-9.]+ dB", r.stdout), r.stdout


def test_a_damaged_fftw_wisdom_is_a_runtime_warning(tmp_path):
    # The wisdom is read once a process, at its first plan: a process of its own.
    (tmp_path / "bccvol").mkdir()
    (tmp_path / "bccvol" / "fftw-wisdom-double").write_text("(not wisdom\n")
    code = ("import json, warnings, bccvol\n"
            "v = bccvol.resample('ml', lattice='cc', size=(8, 8, 8))\n"
            "with warnings.catch_warnings(record=True) as w:\n"
            "    warnings.simplefilter('always')\n"
            "    bccvol.prefilter(v, 'cc-tricubic', boundary='periodic', precision='double')\n"
            "print(json.dumps([[x.category.__name__, str(x.message)] for x in w]))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env={**os.environ, "XDG_CACHE_HOME": str(tmp_path),
                            "PYTHONPATH": os.path.dirname(os.path.abspath(bccvol.__file__))})
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    assert len(got) == 1 and got[0][0] == "RuntimeWarning", got
    assert "fftw-wisdom-double': expected FFTW double-precision wisdom" in got[0][1]
    # The library printed nothing itself.
    assert r.stderr == ""
