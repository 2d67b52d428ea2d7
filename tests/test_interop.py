#!/usr/bin/env python3
"""Interop as tests: what bccvol writes is read by the tools users already have, and what
Teem writes is read by bccvol (one check per ctest test, interop.NAME).

  vdb_print  vdb_print -m (libopenvdb-tools) on VDB files bccvol wrote: grid names, voxel
             boxes and counts, transforms, and every bccvol:* key with its value
  unu        teem-unu head / save / minmax (teem-apps) on an NRRD bccvol wrote: sizes, space
             directions and origin as Teem parses them, the key/value lines, min and max
  unu_bcc    the same on a BCC NRRD (uint8, gzip): the cosets as the fourth axis, coset 1 sliced
             out by unu slice, and Teem's own re-save read back by bccvol sample for sample
  exrheader  exrheader (openexr) on EXR images bccvol render wrote: channel names, types, size
  teem_nrrd  NRRDs Teem wrote (unu make, save -e gzip, flip, resample) read by bccvol with the
             sizes, spacing, box and samples Teem gives them

Exits 77 (ctest: skipped) only when the tool is missing (make deps installs it) or, for exrheader,
when no GL context can be made, as the GL tests do. The volumes are made here; nothing is
downloaded."""
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

SKIP = 77


class Failure(Exception):
    pass


def check(ok, what):
    if not ok:
        raise Failure(what)


def require(tool, package):
    if shutil.which(tool) is None:
        print(f"test_interop: skipped: {tool} is missing (Debian package {package}; make deps installs it)",
              file=sys.stderr)
        sys.exit(SKIP)


def run(*cmd, cwd=None):
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, cwd=cwd)
    if p.returncode != 0:
        raise Failure(f"{' '.join(map(str, cmd))} exited {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


class Bccvol:
    def __init__(self, build):
        self.exe = os.path.join(build, "bccvol")
        check(os.access(self.exe, os.X_OK), f"expected the bccvol binary at {self.exe}")

    def __call__(self, *args):
        return run(self.exe, *args)

    def info(self, path):
        return json.loads(self("info", "--json", path))


def spec_of(info):
    """Stored dims per coset, coset spacing and the world position of coset c's index 0."""
    nx, ny, nz = (int(s) for s in info["size"].split("x"))
    pad, bcc = info["pad"], info["lattice"] == "bcc"
    step = [info["step_x"], info["step_y"], info["step_z"]]
    dims = [nx, ny, nz // 2] if bcc else [nx, ny, nz]
    lo = [float(x) for x in info["box"].split()[:3]]
    return {
        "bcc": bcc, "pad": pad, "dims": dims, "stored": [d + 2 * pad for d in dims],
        "spacing": [(2 if bcc else 1) * h for h in step],
        "origin": [[lo[a] + c * step[a] for a in range(3)] for c in ((0, 1) if bcc else (0,))],
    }


# ---- vdb_print ------------------------------------------------------------------------------

GRID = re.compile(r"^(\S+)\s+float\s+\((-?\d+),(-?\d+),(-?\d+)\)->\((-?\d+),(-?\d+),(-?\d+)\)\s+(\d+)x(\d+)x(\d+)\s+(\d+)Vox")


def parse_vdb_print(text):
    meta, grids, cur = {}, [], None
    for line in text.splitlines():
        m = re.match(r"^(bccvol:[\w.]+): (.*)$", line)
        if m and cur is None:
            meta[m.group(1)] = m.group(2)
            continue
        g = GRID.match(line)
        if g:
            v = [int(x) for x in g.groups()[1:]]
            cur = {"name": g.group(1), "lo": v[0:3], "hi": v[3:6], "dims": v[6:9], "voxels": v[9], "rows": []}
            grids.append(cur)
            continue
        if cur is None:
            continue
        if "voxel dimensions:" in line:
            cur["voxel_size"] = [float(x) for x in line.split("[")[1].rstrip("] ").split(",")]
        elif re.match(r"^\s+\[.*\]\s*$", line):
            cur["rows"].append([float(x) for x in line.strip().strip("[]").split(",")])
        elif "file_voxel_count:" in line:
            cur["file_voxel_count"] = int(line.split(":")[1])
    return meta, grids


def check_vdb(bccvol, tmp):
    require("vdb_print", "libopenvdb-tools")
    files = {
        "cc.vdb": ("resample", "--function", "ml", "--lattice", "cc", "--size", "7x6x5", "--pad", "1"),
        "bcc.vdb": ("resample", "--function", "ml", "--lattice", "bcc", "--size", "6x5x8", "--pad", "2",
                    "--box", "-1 -2 -0.5 1 3 0.25"),
    }
    for name, args in files.items():
        bccvol(*args, "-o", os.path.join(tmp, name), "--quiet")
    # A prefiltered file carries the prefilter's keys too (epsilon, lambda, boundary, G).
    bccvol("prefilter", os.path.join(tmp, "bcc.vdb"), "--kernel", "bcc-tricubic", "-o", os.path.join(tmp, "pre.vdb"),
           "--quiet")
    for name in ("cc.vdb", "bcc.vdb", "pre.vdb"):
        path = os.path.join(tmp, name)
        info = bccvol.info(path)
        s = spec_of(info)
        meta, grids = parse_vdb_print(run("vdb_print", "-m", path))
        # The lattice keys are the spec; every other bccvol:* key is what info reports.
        want = {k: str(v) for k, v in info.items() if k.startswith("bccvol:")}
        want.update({"bccvol:lattice": info["lattice"], "bccvol:size": info["size"], "bccvol:pad": str(info["pad"])})
        check(set(meta) == set(want) | {"bccvol:box"},
              f"{name}: vdb_print shows keys {sorted(meta)}, bccvol info {sorted(want)} and bccvol:box")
        for k, v in want.items():
            check(meta[k] == v, f"{name}: vdb_print {k} = {meta[k]!r}, bccvol info {v!r}")
        box = [float(x) for x in meta["bccvol:box"].split()]
        check(box == [float(x) for x in info["box"].split()], f"{name}: bccvol:box {box} != info box {info['box']}")
        check(len(meta) >= (10 if name == "pre.vdb" else 8), f"{name}: only {len(meta)} bccvol keys: {sorted(meta)}")
        names = [g["name"] for g in grids]
        check(names == (["primary", "secondary"] if s["bcc"] else ["cc"]), f"{name}: grids {names}")
        for c, g in enumerate(grids):
            p, n = s["pad"], s["stored"]
            check(g["lo"] == [-p] * 3 and g["hi"] == [d - 1 + p for d in s["dims"]],
                  f"{name} {g['name']}: voxel box {g['lo']}->{g['hi']}, expected pad {p} around {s['dims']}")
            check(g["dims"] == n, f"{name} {g['name']}: dims {g['dims']} != {n}")
            count = n[0] * n[1] * n[2]
            check(g["voxels"] == count and g.get("file_voxel_count") == count,
                  f"{name} {g['name']}: {g['voxels']} voxels ({g.get('file_voxel_count')}), expected {count}")
            # vdb_print rounds to 3 significant digits.
            check(all(close(a, b, 5e-3) for a, b in zip(g["voxel_size"], s["spacing"])),
                  f"{name} {g['name']}: voxel size {g['voxel_size']}, expected {s['spacing']}")
            check(len(g["rows"]) == 4 and all(close(a, b, 5e-3) for a, b in zip(g["rows"][3][:3], s["origin"][c])),
                  f"{name} {g['name']}: index 0 at {g['rows'][3:]}, expected {s['origin'][c]}")


# ---- teem-unu on bccvol's NRRD ------------------------------------------------------------------

def parse_nrrd_header(text):
    fields, kv = {}, {}
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        if ":=" in line and (": " not in line or line.index(":=") < line.index(": ")):
            k, v = line.split(":=", 1)
            kv[k] = v
        elif ": " in line:
            k, v = line.split(": ", 1)
            fields[k] = v
    return fields, kv


def vectors(text):
    return [[float(x) for x in v.split(",")] for v in re.findall(r"\(([^)]*)\)", text)]


def check_nrrd(bccvol, tmp):
    require("teem-unu", "teem-apps")
    path, again = os.path.join(tmp, "cc.nrrd"), os.path.join(tmp, "resaved.nrrd")
    bccvol("resample", "--function", "ml", "--lattice", "cc", "--size", "9x7x5", "--pad", "2",
           "--box", "-1 -2 -0.5 1 3 0.25", "-o", path, "--quiet")
    info = bccvol.info(path)  # read back, the padding is ordinary samples: pad 0, size 13x11x9
    step = [info["step_x"], info["step_y"], info["step_z"]]
    lo = [float(x) for x in info["box"].split()[:3]]
    sizes = [int(x) for x in info["size"].split("x")]
    check(sizes == [13, 11, 9], f"bccvol info of its own NRRD: size {sizes}, expected 9x7x5 padded by 2")
    # The lattice asked for: 9x7x5 end to end over the box, so the padded grid starts 2 steps out.
    want_step = [2 / 8, 5 / 6, 0.75 / 4]
    want_lo = [-1 - 2 * want_step[0], -2 - 2 * want_step[1], -0.5 - 2 * want_step[2]]
    check(all(close(step[a], want_step[a], 1e-12) and close(lo[a], want_lo[a], 1e-12) for a in range(3)),
          f"bccvol info of its own NRRD: step {step} from {lo}, expected {want_step} from {want_lo}")
    # unu head prints the header; unu save rewrites it from what Teem parsed.
    run("teem-unu", "save", "-i", path, "-f", "nrrd", "-e", "raw", "-o", again)
    for name, p in (("unu head", path), ("unu save", again)):
        fields, kv = parse_nrrd_header(run("teem-unu", "head", p))
        check([int(x) for x in fields["sizes"].split()] == sizes, f"{name}: sizes {fields['sizes']}, expected {sizes}")
        d = vectors(fields["space directions"])
        check(len(d) == 3 and all(close(d[a][b], step[a] if a == b else 0, 1e-12) for a in range(3) for b in range(3)),
              f"{name}: space directions {fields['space directions']}, expected diagonal {step}")
        o = vectors(fields["space origin"])[0]
        check(all(close(o[a], lo[a], 1e-12) for a in range(3)), f"{name}: space origin {o}, expected {lo}")
        # Reading sets bccvol:source to the NRRD itself; the file keeps the one it was made from,
        # each bccvol:NAME entry as the key bccvol_NAME.
        want = {"bccvol_" + k[7:]: v for k, v in info.items() if k.startswith("bccvol:")}
        want["bccvol_source"] = "function:ml"
        check(set(kv) == set(want), f"{name}: key/values {sorted(kv)}, expected {sorted(want)}")
        for k, v in want.items():
            check(kv[k] == v, f"{name}: {k}:= {kv[k]!r}, expected {v!r}")
    # pynrrd 1.x names a header line by what comes before its first ':' and refuses a name
    # twice ("Duplicate header field"): every line of bccvol's header must have its own.
    with open(path, "rb") as f:
        head = f.read().split(b"\n\n", 1)[0].decode("ascii").splitlines()[1:]
    names = [re.split(r":=?", line, maxsplit=1)[0].strip() for line in head if not line.startswith("#")]
    check(len(names) == len(set(names)) and "bccvol_coefficients" in names,
          f"header names as pynrrd splits them: {names}, expected each once, bccvol_coefficients among them")
    mm = dict(line.split(": ", 1) for line in run("teem-unu", "minmax", path).splitlines() if ": " in line)
    check(float(mm["min"]) == info["min"] and float(mm["max"]) == info["max"] and info["min"] < info["max"],
          f"unu minmax {mm}, bccvol info min {info['min']!r} max {info['max']!r}")


def check_nrrd_bcc(bccvol, tmp):
    require("teem-unu", "teem-apps")
    t = lambda name: os.path.join(tmp, name)
    bccvol("resample", "--function", "ml", "--lattice", "bcc", "--size", "8x6x10", "--pad", "1",
           "--output-type", "uint8", "--compress", "-o", t("b.nrrd"), "--quiet")
    info = bccvol.info(t("b.nrrd"))
    check(info["lattice"] == "bcc" and info["size"] == "8x6x10" and info["pad"] == 1,
          f"bccvol info of its own BCC NRRD: {info['lattice']} {info['size']} pad {info['pad']}")
    fields, kv = parse_nrrd_header(run("teem-unu", "head", t("b.nrrd")))
    check(fields["dimension"] == "4" and fields["sizes"].split() == ["10", "8", "7", "2"],
          f"unu head: dimension {fields['dimension']} sizes {fields['sizes']}, expected 4 and 10 8 7 2")
    check(kv.get("bccvol_lattice") == "bcc" and fields["space directions"].split()[-1] == "none",
          f"unu head: bccvol_lattice {kv.get('bccvol_lattice')!r}, directions {fields['space directions']}")
    step = [info["step_x"], info["step_y"], info["step_z"]]  # the doubled grid's: a coset's is twice
    d = vectors(fields["space directions"])
    check(all(close(d[a][b], 2 * step[a] if a == b else 0, 1e-12) for a in range(3) for b in range(3)),
          f"unu head: space directions {d}, expected coset steps {[2 * s for s in step]}")
    mm = dict(line.split(": ", 1) for line in run("teem-unu", "minmax", t("b.nrrd")).splitlines() if ": " in line)
    check(float(mm["min"]) == info["min"] and float(mm["max"]) == info["max"] and info["min"] < info["max"],
          f"unu minmax {mm}, bccvol info min {info['min']!r} max {info['max']!r}")
    # Teem decodes the whole gzip stream: its raw re-save holds coset 0 then coset 1, and slicing
    # the fourth axis at 1 gives coset 1's bytes.
    run("teem-unu", "save", "-i", t("b.nrrd"), "-f", "nrrd", "-e", "raw", "-o", t("raw.nrrd"))
    run("teem-unu", "slice", "-a", "3", "-p", "1", "-i", t("b.nrrd"), "-o", t("c1.nrrd"))
    data = lambda p: open(p, "rb").read().split(b"\n\n", 1)[1]
    whole, c1 = data(t("raw.nrrd")), data(t("c1.nrrd"))
    check(len(whole) == 2 * 10 * 8 * 7 and whole[len(whole) // 2:] == c1,
          f"unu slice -a 3 -p 1: {len(c1)} bytes, expected the second half of the {len(whole)} unu save wrote")
    # bccvol reads the file Teem wrote (its own header, the key/values kept) as the same volume.
    again = bccvol.info(t("raw.nrrd"))
    check(all(again[k] == info[k] for k in ("lattice", "size", "pad", "box", "min", "max", "min_with_pad", "max_with_pad")),
          f"bccvol info of Teem's re-save: {again}, expected {info}")


# ---- exrheader --------------------------------------------------------------------------------

def parse_exrheader(text):
    channels = re.findall(r"^\s+(\S+), (\S+ \S+), sampling 1 1$", text, re.M)
    window = re.search(r"^dataWindow \(type box2i\): \((\d+) (\d+)\) - \((\d+) (\d+)\)", text, re.M)
    return {n: t for n, t in channels}, [int(x) for x in window.groups()] if window else None


def check_exr(bccvol, tmp):
    require("exrheader", "openexr")
    p = subprocess.run([bccvol.exe, "info", "--gl"], capture_output=True, text=True)
    if p.returncode != 0:
        print(f"test_interop: skipped on --gl auto: no OpenGL context ({p.stderr.strip()})", file=sys.stderr)
        sys.exit(SKIP)
    bccvol("resample", "--function", "ml", "--lattice", "bcc", "--size", "8x8x16", "-o", os.path.join(tmp, "v.vdb"),
           "--quiet")
    tf = os.path.join(tmp, "tf.txt")
    with open(tf, "w") as f:
        f.write("0 0 0 0 0\n0.5 1 0.5 0 0.2\n1 1 1 1 0.8\n")
    base = [os.path.join(tmp, "v.vdb"), "--kernel", "bcc-linear", "--quiet"]
    rgba = ["R", "G", "B", "A"]
    iso = rgba + ["depth", "normal.x", "normal.y", "normal.z"]
    cases = [
        ("iso.exr", ["--size", "40x30"], iso, [39, 29]),
        ("angle.exr", ["--size", "33x21", "--function", "ml"], iso + ["angle"], [32, 20]),
        ("tf.exr", ["--size", "24x36", "--tf", tf], rgba, [23, 35]),
    ]
    for name, extra, want, corner in cases:
        out = os.path.join(tmp, name)
        bccvol("render", *base, *extra, "-o", out)
        channels, window = parse_exrheader(run("exrheader", out))
        check(sorted(channels) == sorted(want), f"{name}: channels {sorted(channels)}, expected {sorted(want)}")
        check(set(channels.values()) == {"32-bit floating-point"}, f"{name}: channel types {channels}")
        check(window == [0, 0] + corner, f"{name}: dataWindow {window}, expected (0 0) - {corner}")


# ---- Teem's NRRDs read by bccvol ------------------------------------------------------------------

def check_teem(bccvol, tmp):
    require("teem-unu", "teem-apps")
    raw = os.path.join(tmp, "d.raw")
    values = [(i * 37) % 101 - 50 for i in range(5 * 4 * 3)]
    with open(raw, "wb") as f:
        f.write(struct.pack(f"<{len(values)}h", *values))
    t = lambda n: os.path.join(tmp, n)
    make = ["teem-unu", "make", "-i", raw, "-t", "short", "-s", "5", "4", "3", "-e", "raw", "-en", "little"]
    run(*make, "-sp", "0.5", "2", "1.5", "-o", t("spacings.nrrd"))
    run(*make, "-spc", "3D-right-handed", "-orig", "(1,2,3)", "-dirs", "(0.5,0,0) (0,-2,0) (0,0,1.5)",
        "-o", t("dirs.nrrd"))
    run("teem-unu", "save", "-i", t("spacings.nrrd"), "-f", "nrrd", "-e", "gzip", "-o", t("gzip.nrrd"))
    # From the folder itself: unu make -h writes an absolute data file as ".//tmp/...", which
    # Teem cannot read back either.
    run("teem-unu", "make", "-h", "-i", "d.raw", "-t", "short", "-s", "5", "4", "3", "-e", "raw", "-en", "little",
        "-sp", "0.5", "2", "1.5", "-o", "detached.nhdr", cwd=tmp)
    expect = {
        "spacings.nrrd": ([0, 0, 0], [2, 6, 3]),
        "gzip.nrrd": ([0, 0, 0], [2, 6, 3]),
        "detached.nhdr": ([0, 0, 0], [2, 6, 3]),
        # y runs from 2 downwards in a named space: the reversal is the world frame's (the box
        # from 0, the samples in the file's order), and bccvol writes the same directions back.
        "dirs.nrrd": ([0, 0, 0], [2, 6, 3]),
    }
    for name, (lo, hi) in expect.items():
        info = bccvol.info(t(name))
        check(info["size"] == "5x4x3", f"{name}: bccvol size {info['size']}")
        check([info["step_x"], info["step_y"], info["step_z"]] == [0.5, 2, 1.5], f"{name}: bccvol step {info}")
        check([float(x) for x in info["box"].split()] == lo + hi, f"{name}: bccvol box {info['box']}, expected {lo + hi}")
        mm = dict(line.split(": ", 1) for line in run("teem-unu", "minmax", t(name)).splitlines() if ": " in line)
        check(float(mm["min"]) == info["min"] == -50 and float(mm["max"]) == info["max"] == 50,
              f"{name}: unu minmax {mm}, bccvol {info['min']} {info['max']}")
        # Every sample where Teem has it: bccvol's copy on the same grid (cc-nearest reproduces
        # the samples), compared by Teem after flipping Teem's axis the way bccvol does.
        back = t("back-" + name.replace(".nhdr", ".nrrd"))
        bccvol("resample", t(name), "--kernel", "cc-nearest", "--lattice", "cc", "--size", "5x4x3", "-o", back, "--quiet")
        ref = t(name)
        if name == "dirs.nrrd":
            f_in = parse_nrrd_header(run("teem-unu", "head", ref))[0]
            f_out = parse_nrrd_header(run("teem-unu", "head", back))[0]
            for field in ("space", "space directions", "space origin"):
                check(f_out.get(field, "").replace(" ", "") == f_in.get(field, "").replace(" ", ""),
                      f"{name}: bccvol wrote {field} '{f_out.get(field)}', Teem's file has '{f_in.get(field)}'")
        diff = t("diff.nrrd")
        run("teem-unu", "2op", "-", ref, back, "-t", "float", "-o", diff)
        mm = dict(line.split(": ", 1) for line in run("teem-unu", "minmax", diff).splitlines() if ": " in line)
        check(float(mm["min"]) == 0 and float(mm["max"]) == 0, f"{name}: Teem's samples minus bccvol's: {mm}")
    # unu resample of bccvol's own output: Teem's new grid (cell-centred) is the one bccvol reads.
    bccvol("resample", "--function", "ml", "--lattice", "cc", "--size", "9x7x5", "-o", t("ml.nrrd"), "--quiet")
    run("teem-unu", "resample", "-i", t("ml.nrrd"), "-s", "x2", "x2", "x2", "-k", "tent", "-o", t("up.nrrd"))
    fields, _ = parse_nrrd_header(run("teem-unu", "head", t("up.nrrd")))
    info = bccvol.info(t("up.nrrd"))
    sizes = [int(x) for x in fields["sizes"].split()]
    d, o = vectors(fields["space directions"]), vectors(fields["space origin"])[0]
    check(info["size"] == "x".join(map(str, sizes)) and sizes == [18, 14, 10], f"unu resample sizes {sizes}, bccvol {info['size']}")
    check(all(close(x, d[a][a], 1e-12) for a, x in enumerate([info["step_x"], info["step_y"], info["step_z"]])),
          f"unu resample directions {d}, bccvol steps {info}")
    lo = [float(x) for x in info["box"].split()[:3]]
    check(all(close(lo[a], o[a], 1e-12) for a in range(3)), f"unu resample origin {o}, bccvol box {info['box']}")


CHECKS = {"vdb_print": check_vdb, "unu": check_nrrd, "unu_bcc": check_nrrd_bcc, "exrheader": check_exr, "teem_nrrd": check_teem}


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in CHECKS:
        print(f"usage: test_interop.py BUILD {'|'.join(CHECKS)}", file=sys.stderr)
        return 2
    bccvol = Bccvol(sys.argv[1])
    with tempfile.TemporaryDirectory(prefix="bccvol-interop-") as tmp:
        try:
            CHECKS[sys.argv[2]](bccvol, tmp)
        except Failure as e:
            print(f"test_interop {sys.argv[2]}: {e}", file=sys.stderr)
            return 1
    print(f"test_interop {sys.argv[2]}: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
