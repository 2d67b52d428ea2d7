#!/usr/bin/python3
"""The world frame round trip as a user makes it (issue 20): a scan goes to BCC at 0.7 and
comes back with `resample --like SCAN`, and lands where it was.

  nifti_sform   NIfTI with a RAS sform (oblique, codes 2/1) -> BCC -> --like -> .nii.gz
  nifti_qform   NIfTI with a qform only (sform_code 0)       -> BCC -> --like -> .nii.gz
  nrrd_ras      NRRD, space right-anterior-superior, oblique  -> BCC -> --like --compress -> .nrrd
  nrrd_lps      NRRD, space left-posterior-superior, x and y reversed -> BCC -> --like -> .nrrd

Read back by nibabel (Debian's python3-nibabel) and teem-unu (teem-apps) and by bccvol: the
affine equals the input's to 1e-5 mm, the codes and sample type are the input's, and the values
are the input's up to the 0.7 reconstruction's error. Exits 77 (skipped) only when nibabel or
teem-unu is missing (make deps installs them). The volumes are made here; nothing is downloaded."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
try:
    import numpy as np
    import nibabel as nib
except ImportError:
    print("test_world_frame: skipped: python3-nibabel is missing (make deps installs it)", file=sys.stderr)
    sys.exit(SKIP)


class Failure(Exception):
    pass


def check(ok, what):
    if not ok:
        raise Failure(what)


def run(*cmd):
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if p.returncode != 0:
        raise Failure(f"{' '.join(map(str, cmd))} exited {p.returncode}: {p.stderr.strip()}")
    return p.stdout, p.stderr


N = (20, 22, 18)


def phantom():
    """A smooth blob in 0..250 (uint8), asymmetric so that a flip or a shift shows."""
    i, j, k = np.meshgrid(*[np.arange(n, dtype=float) for n in N], indexing="ij")
    r2 = ((i - 8.5) / 6) ** 2 + ((j - 11.0) / 7) ** 2 + ((k - 9.5) / 5) ** 2
    return np.clip(np.round(250 * np.exp(-r2) + 2.0 * i), 0, 255).astype(np.uint8)


def oblique_affine():
    c, s = np.cos(0.3), np.sin(0.3)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    a = np.eye(4)
    a[:3, :3] = rot @ np.diag([-0.9, 1.1, 1.3])  # a flipped x, as radiological files have
    a[:3, 3] = [40.0, -125.5, -71.25]
    return a


def flipped_affine():
    """Axis-aligned with reversed x and y, as an LPS export of a RAS scan has it."""
    a = np.diag([-0.95, -0.95, 1.5, 1.0])
    a[:3, 3] = [122.0, 120.5, -80.25]
    return a


def interior(a, m=3):
    return a[m:-m, m:-m, m:-m].astype(float)


def round_trip(bccvol, tmp, src, out, extra=()):
    bcc = os.path.join(tmp, "bcc.vdb")
    run(bccvol, "resample", src, "--lattice", "bcc", "--samples-ratio", "0.7", "--pad", "4", "-q", "-o", bcc)
    run(bccvol, "resample", bcc, "--like", src, *extra, "-q", "-o", out)
    return bcc


def check_values(data, back, what):
    check(back.shape == data.shape, f"{what}: shape {back.shape}, expected {data.shape}")
    err = np.sqrt(np.mean((interior(back) - interior(data)) ** 2))
    # The 0.7 BCC reconstruction of this blob errs by ~1 grey level; a frame error (a flip, a
    # shift by one voxel) errs by tens.
    check(err < 4.0, f"{what}: interior RMSE {err:.3f} against the input, expected < 4 (a misplaced frame?)")


def nifti_case(bccvol, tmp, qform_only):
    data = phantom()
    img = nib.Nifti1Image(data, oblique_affine())
    if qform_only:
        img.set_qform(oblique_affine(), code=1)
        img.set_sform(None, code=0)
    else:
        img.set_qform(oblique_affine(), code=1)
        img.set_sform(oblique_affine(), code=2)
    src = os.path.join(tmp, "scan.nii.gz")
    nib.save(img, src)
    out = os.path.join(tmp, "back.nii.gz")
    bcc = round_trip(bccvol, tmp, src, out)
    info = json.loads(run(bccvol, "info", "--json", bcc)[0])
    check(info["frame_oblique"] is True, f"bccvol info {bcc}: expected an oblique frame, got {info['frame']}")
    want_s, want_q = (0, 1) if qform_only else (2, 1)
    check((info["nifti_sform_code"], info["nifti_qform_code"]) == (want_s, want_q),
          f"BCC file: codes {info['nifti_sform_code']}/{info['nifti_qform_code']}, expected {want_s}/{want_q}")
    back = nib.load(out)
    src_img = nib.load(src)
    d = np.abs(back.affine - src_img.affine).max()
    check(d <= 1e-5, f"{out}: affine differs from the input's by {d:.3g} mm, expected <= 1e-5:\n{back.affine}\n"
                     f"{src_img.affine}")
    h = back.header
    check((int(h["sform_code"]), int(h["qform_code"])) == (want_s, want_q),
          f"{out}: sform/qform codes {int(h['sform_code'])}/{int(h['qform_code'])}, expected {want_s}/{want_q}")
    check(back.get_data_dtype() == np.uint8, f"{out}: dtype {back.get_data_dtype()}, expected the scan's uint8")
    check_values(data, np.asarray(back.dataobj), out)


def nrrd_text(space, directions, origin, data):
    d = " ".join("(%r,%r,%r)" % tuple(v) for v in directions)
    head = (f"NRRD0004\ntype: uchar\ndimension: 3\nspace: {space}\nsizes: {N[0]} {N[1]} {N[2]}\n"
            f"space directions: {d}\nspace origin: ({origin[0]!r},{origin[1]!r},{origin[2]!r})\n"
            "kinds: domain domain domain\nencoding: raw\n\n")
    return head.encode() + data.transpose(2, 1, 0).tobytes()  # x fastest


def unu_fields(path):
    out = run("teem-unu", "head", path)[0]
    f = {}
    for line in out.splitlines():
        if ": " in line and not line.startswith("#") and ":=" not in line:
            k, v = line.split(": ", 1)
            f[k] = v.strip()
    return f


def vectors(text):
    return np.array([[float(x) for x in v.strip("()").split(",")] for v in text.split()])


def nrrd_case(bccvol, tmp, space):
    if shutil.which("teem-unu") is None:
        print("test_world_frame: skipped: teem-unu is missing (teem-apps; make deps installs it)", file=sys.stderr)
        sys.exit(SKIP)
    data = phantom()
    a = oblique_affine() if space.startswith("right") else flipped_affine()
    directions = [a[:3, c] for c in range(3)]
    src = os.path.join(tmp, "scan.nrrd")
    with open(src, "wb") as f:
        f.write(nrrd_text(space, directions, a[:3, 3], data))
    out = os.path.join(tmp, "back.nrrd")
    compress = space.startswith("right")
    round_trip(bccvol, tmp, src, out, ["--compress"] if compress else [])
    f_in, f_out = unu_fields(src), unu_fields(out)
    check(f_out.get("space") == space, f"teem-unu head {out}: space '{f_out.get('space')}', expected '{space}'")
    check(f_out.get("type") in ("unsigned char", "uchar"), f"{out}: type {f_out.get('type')}, expected the scan's uchar")
    if compress:
        check(f_out.get("encoding") == "gzip", f"{out}: encoding {f_out.get('encoding')}, expected gzip (--compress)")
    dd = np.abs(vectors(f_out["space directions"]) - vectors(f_in["space directions"])).max()
    do = np.abs(vectors(f_out["space origin"]) - vectors(f_in["space origin"])).max()
    check(dd <= 1e-5 and do <= 1e-5, f"{out}: space directions/origin differ from the input's by {dd:.3g}/{do:.3g}")
    # Teem reads the data (gzip included): a raw copy holds the samples.
    raw = os.path.join(tmp, "back.raw")
    run("teem-unu", "save", "-i", out, "-f", "nrrd", "-e", "raw", "-o", raw)
    with open(raw, "rb") as f:
        body = f.read()
    back = np.frombuffer(body[len(body) - data.size:], dtype=np.uint8).reshape(N[2], N[1], N[0]).transpose(2, 1, 0)
    check_values(data, back, out)
    # And bccvol reads it back into the same frame.
    info = json.loads(run(bccvol, "info", "--json", out)[0])
    check(info["frame_space"] == space, f"bccvol info {out}: frame_space {info['frame_space']}, expected {space}")


CASES = {
    "nifti_sform": lambda b, t: nifti_case(b, t, False),
    "nifti_qform": lambda b, t: nifti_case(b, t, True),
    "nrrd_ras": lambda b, t: nrrd_case(b, t, "right-anterior-superior"),
    "nrrd_lps": lambda b, t: nrrd_case(b, t, "left-posterior-superior"),
}


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in CASES:
        print(f"usage: test_world_frame.py BUILD_DIR {'|'.join(CASES)}", file=sys.stderr)
        return 2
    bccvol = os.path.join(sys.argv[1], "bccvol")
    with tempfile.TemporaryDirectory() as tmp:
        try:
            CASES[sys.argv[2]](bccvol, tmp)
        except Failure as e:
            print(f"test_world_frame {sys.argv[2]}: FAIL: {e}", file=sys.stderr)
            return 1
    print(f"test_world_frame {sys.argv[2]}: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
