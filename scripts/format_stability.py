#!/usr/bin/env python3
"""Format results/stability.{md,csv} from the runs of scripts/stability.sh (stability.jsonl).

Every number printed is read from a run or computed here from runs; every verdict is
computed from those numbers, never written in advance. Prints the Markdown to stdout too.
"""
import argparse
import os
import sys

import lib

OSCILLATES = 1e-3   # primary minus secondary mean, well above float32 rounding
CONSTANT = 1e-9     # spread of all values
REF_PAD = 16        # the boundary reference
SPREAD = (0.10, 0.01)
TINY = 1e-5         # max |f_double - f_float| on a function of range [0, 1]


def spacing(lattice, step):
    """World distance between neighbouring samples of one coset, from the lattice's step as
    bccvol info gives it (BCC: of the doubled grid; a coset's spacing is two of its steps)."""
    return step if lattice == "cc" else 2 * step


class Out:
    def __init__(self):
        self.md, self.csv = [], []

    def line(self, *s):
        self.md.extend(s)

    def table(self, head, rows):
        self.md += lib.md_table(head, rows) + [""]

    def value(self, section, kernel, metric, value, **key):
        self.csv.append([section, kernel, key.get("pad", ""), key.get("sigma", ""), key.get("epsilon", ""),
                         key.get("lambda", ""), key.get("coefficients", ""), metric, "%.9g" % value])


def trait_text(expect):
    """'bcc-a, bcc-b reproduce the oscillation; bcc-c a constant', from the registry's traits."""
    said = {"oscillates": "reproduce the oscillation", "constant": "a constant"}
    parts = []
    for trait in ("oscillates", "constant"):
        ks = [k for k, t in expect.items() if t == trait]
        if ks:
            parts.append("%s %s" % (", ".join(ks), said[trait]))
    return "; ".join(parts)


def alternating(runs, o, expect):
    """expect: kernel -> "oscillates" or "constant", the registry's alternating trait."""
    pts = next(r for r in runs if r["section"] == "alternating-points")
    classes = pts["classes"]
    groups = [c for i, c in enumerate(classes) if c not in classes[:i]]
    rows, ok = [], 0
    alt = [r for r in runs if r["section"] == "alternating"]
    for r in alt:
        vals = r["values"]
        mean = {g: sum(v for v, c in zip(vals, classes) if c == g) / classes.count(g) for g in groups}
        amp = mean["primary"] - mean["secondary"]
        if max(vals) - min(vals) < CONSTANT:
            seen = "constant %.6f" % vals[0]
        elif amp > OSCILLATES:
            seen = "oscillates"
        else:
            seen = "neither"
        want = expect[r["kernel"]]
        good = seen.startswith(want)
        ok += good
        label = r["coefficients"]
        if "report" in r:
            label += " (epsilon %g)" % r["report"]["epsilon"]
        rows.append([r["kernel"], label] + [" ".join("%.6f" % v for v, c in zip(vals, classes) if c == g) for g in groups]
                    + ["%.3g" % amp, seen, "yes" if good else "**no**"])
        o.value("alternating", r["kernel"], "amplitude", amp, coefficients=r["coefficients"])
    o.line("## 1. The alternating example (paper §2)", "",
           "BCC %s, primary coset 1, secondary 0 (`bccvol resample --pattern coset-alternating`); the "
           "reconstruction at %s points (`bccvol eval --at`). Amplitude: mean at the primary points minus "
           "mean at the secondary points. Each kernel should do what its registry trait `alternating` "
           "says, prefiltered or not: %s." % (pts["size"], ", ".join(
               "%d %s" % (classes.count(g), g) for g in groups), trait_text(expect)), "")
    o.table(["kernel", "coefficients"] + ["at %s points" % g for g in groups] + ["amplitude", "seen", "as expected"], rows)
    verdict = ("**Verdict: %s** - %s (%d of %d reconstructions as expected)."
               % ("holds" if ok == len(alt) else "does NOT hold", trait_text(expect), ok, len(alt)))
    o.line(verdict, "")
    return ok == len(alt), verdict


def key_of(r):
    return r["report"]["epsilon"] if r["sweep"] == "epsilon" else r["report"]["lambda"]


def sweeps(runs, o):
    sw = [r for r in runs if r["section"] == "sweep"]
    sigmas = sorted({r["sigma"] for r in sw})
    first = sw[0]["eval"]
    o.line("## 2. Noise: epsilon and lambda (paper §4.2 and §6)", "",
           "Marschner-Lobb on CC %s and BCC %s, pad 4, plus Gaussian white noise of standard deviation sigma "
           "(`bccvol resample --noise SIGMA`); L2 = mu_2 against the clean function over %d points. "
           "Noise gain: `bccvol prefilter --report`, ||c|| / ||f|| for white noise f. Bold: the best "
           "setting at that noise. The 'samples' row reconstructs from the noisy samples without "
           "prefilter: where a prefiltered L2 is above it, prefiltering has stopped paying." % (
               next(r["eval"]["size"] for r in sw if r["eval"]["lattice"] == "cc"),
               next(r["eval"]["size"] for r in sw if r["eval"]["lattice"] == "bcc"), first["samples"]), "")
    monotone, turns = [], []
    for name, label in (("epsilon", "epsilon (lambda 0)"), ("lambda", "lambda (default epsilon)")):
        kernels = [k for k in dict.fromkeys(r["eval"]["kernel"] for r in sw if r["sweep"] == name)]
        for k in kernels:
            rs = [r for r in sw if r["sweep"] == name and r["eval"]["kernel"] == k]
            xs = sorted({key_of(r) for r in rs})
            samples = {r["sigma"]: r["eval"]["l2_mean"] for r in sw if r["sweep"] == "samples" and r["eval"]["kernel"] == k}
            l2 = {(key_of(r), r["sigma"]): r["eval"]["l2_mean"] for r in rs}
            gain = {key_of(r): r["report"]["noise_gain"] for r in rs}
            best = {s: min(xs, key=lambda x: l2[(x, s)]) for s in sigmas}
            rows = []
            for x in xs:
                rows.append(["%g" % x, "%.4g" % gain[x]] + [("**%.4e**" if best[s] == x else "%.4e") % l2[(x, s)] for s in sigmas])
                for s in sigmas:
                    o.value("sweep-" + name, k, "l2_mean", l2[(x, s)], sigma=s, **{name: x})
                o.value("sweep-" + name, k, "noise_gain", gain[x], **{name: x})
            rows.append(["samples", ""] + ["%.4e" % samples[s] for s in sigmas])
            for s in sigmas:
                o.value("sweep-samples", k, "l2_mean", samples[s], sigma=s, coefficients="samples")
            o.line("### %s, %s" % (k, label), "")
            o.table([name, "noise gain"] + ["L2, sigma %g" % s for s in sigmas], rows)
            g = [gain[x] for x in xs]
            monotone.append((name, k, all(a > b for a, b in zip(g, g[1:]))))
            for s in sigmas:
                turns.append((name, k, s, best[s], l2[(best[s], s)], l2[(xs[0], s)] if name == "lambda" else None,
                              samples[s], gain[best[s]]))
    # The turn points, and where prefiltering stops paying.
    o.line("### Turn points", "",
           "Best setting per kernel and noise level; 'vs lambda 0': its L2 over the unregularized one; "
           "'vs samples': the best prefiltered L2 over the unprefiltered one (above 1: prefiltering does "
           "not pay at this noise).", "")
    o.table(["sweep", "kernel", "sigma", "best", "L2 there", "vs lambda 0", "vs samples", "noise gain there"],
            [[n, k, "%g" % s, "%g" % b, "%.4e" % e, "%.3f" % (e / z) if z else "", "%.3f" % (e / smp), "%.4g" % gn]
             for n, k, s, b, e, z, smp, gn in turns])
    # What of the coefficients' noise reaches the reconstruction: sqrt(mu_2(sigma) - mu_2(0)) / sigma
    # at the default setting (same points, independent noise), against the coefficient gain.
    if 0 in sigmas and len(sigmas) > 1:
        rows = []
        for r0 in [r for r in sw if r["sweep"] == "lambda" and r["sigma"] == 0 and r["report"]["lambda"] == 0]:
            k = r0["eval"]["kernel"]
            cells = []
            for s in sigmas[1:]:
                rs = next(r for r in sw if r["sweep"] == "lambda" and r["sigma"] == s and r["eval"]["kernel"] == k
                          and r["report"]["lambda"] == 0)
                cells.append("%.3f" % (max(0.0, rs["eval"]["l2_mean"] - r0["eval"]["l2_mean"]) ** 0.5 / s))
            rows.append([k, "%g" % r0["report"]["epsilon"], "%.4g" % r0["report"]["noise_gain"]] + cells)
        o.line("### Noise in the coefficients and in the reconstruction", "",
               "Coefficient gain (--report) against the noise that reaches f_r, sqrt(mu_2(sigma) - mu_2(0)) / sigma "
               "(lambda 0, default epsilon): the BCC B-splines' large coefficient gain sits mostly at the "
               "coset-alternating frequency, which their reconstruction annihilates.", "")
        o.table(["kernel", "epsilon", "coefficient noise gain"] + ["f_r noise / sigma at %g" % s for s in sigmas[1:]], rows)
    ok = all(m for _, _, m in monotone)
    verdict = ("**Verdict: %s** - a larger lambda (and a larger epsilon) lowers the noise gain monotonically "
               "(%d of %d sweeps)." % ("holds" if ok else "does NOT hold", sum(m for _, _, m in monotone), len(monotone)))
    o.line(verdict, "")
    o.line("Best setting per noise level:", "")
    for s in sigmas:
        o.line("- sigma %g: %s" % (s, "; ".join(
            "%s %s" % (n, ", ".join("%s %g" % (t[1], t[3]) for t in turns if t[0] == n and t[2] == s))
            for n in dict.fromkeys(t[0] for t in turns))))
    o.line("")
    return ok, verdict


def spread(profile, ref, threshold):
    """The outer edge of the farthest bin from the faces where the L2 error differs from the
    reference's by more than threshold (relative); 0 when none does."""
    far = 0.0
    for b, r in zip(profile, ref):
        if b["points"] and r["l2_mean"] > 0 and abs(b["l2_mean"] / r["l2_mean"] - 1) > threshold:
            far = b["distance_hi"]
    return far


def boundary(runs, o):
    # The FFT prefilter's rows; quasi-interpolation's (with a "method") are section 5's.
    br = [r for r in runs if r["section"] == "boundary" and "method" not in r]
    pads = sorted({r["pad"] for r in br if r["pad"] != REF_PAD})
    kernels = list(dict.fromkeys(r["eval"]["kernel"] for r in br))
    get = {(r["eval"]["kernel"], r["pad"]): r for r in br}
    rows, spreads = [], {}
    for k in kernels:
        ref = get[(k, REF_PAD)]
        h = spacing(ref["eval"]["lattice"], ref["lattice_step"])
        for pad in pads:
            r = get[(k, pad)]
            rep, prof = r["report"], r["eval"]["profile"]
            face = prof[0]["l2_mean"] / ref["eval"]["profile"][0]["l2_mean"]
            sp = [spread(prof, ref["eval"]["profile"], t) for t in SPREAD]
            spreads[(k, pad)] = sp
            rows.append([k, pad, "%.4g" % rep["min_G"], "%.4g" % rep["min_G_eff"], "%.4g" % rep["condition"],
                         "%.4e" % r["eval"]["l2_mean"], "%.4e" % ref["eval"]["l2_mean"], "%.4g" % face]
                        + ["%.3f (%.1f h)" % (s, s / h) for s in sp])
            for name, v in (("min_G", rep["min_G"]), ("min_G_eff", rep["min_G_eff"]), ("l2_mean", r["eval"]["l2_mean"]),
                            ("face_bin_l2_ratio", face)) + tuple(("spread_%g" % t, s) for t, s in zip(SPREAD, sp)):
                o.value("boundary", k, name, v, pad=pad, epsilon=rep["epsilon"])
    nbins = len(br[0]["eval"]["profile"])
    o.line("## 3. The boundary: periodic wrap-around (paper §4.2)", "",
           "The paper's prefilter assumes periodic data (`bccvol prefilter --boundary periodic`, as this study "
           "runs it; bccvol's default, clamp, extends the faces first). Each prefiltered kernel at its default "
           "epsilon, `bccvol eval "
           "--profile %d` (L2 in bins of distance from the nearest face of [-1,1]^3), at pad %s and at pad %d, "
           "the reference: the same points, the prefilter's wrap-around landing in a pad wide enough for it "
           "to have died out. Spread >t: the far edge of the last bin whose L2 differs from the reference's by "
           "more than t (world units; h = the coset's sample spacing). min|G| and condition from "
           "`bccvol prefilter --report`; min|G_eff| = min|G + epsilon G(0)| is what the prefilter divides by."
           % (nbins, " and ".join(str(p) for p in pads), REF_PAD), "")
    o.table(["kernel", "pad", "min abs G", "min abs G_eff", "condition", "L2", "L2 pad %d" % REF_PAD,
             "face-bin L2 / ref"] + ["spread >%g%%" % (100 * t) for t in SPREAD], rows)
    # The profiles themselves (ratio to the reference), nearest bins first.
    show = min(nbins, 16)
    prow = []
    for i in range(show):
        b = get[(kernels[0], REF_PAD)]["eval"]["profile"][i]
        prow.append(["%.3f-%.3f" % (b["distance_lo"], b["distance_hi"])] + [
            "%.4g" % (get[(k, p)]["eval"]["profile"][i]["l2_mean"] / get[(k, REF_PAD)]["eval"]["profile"][i]["l2_mean"])
            if get[(k, REF_PAD)]["eval"]["profile"][i]["l2_mean"] > 0 else "" for k in kernels for p in pads])
    o.line("L2 at pad p over L2 at pad %d, per distance bin (the %d bins nearest the faces):" % (REF_PAD, show), "")
    o.table(["distance"] + ["%s pad %d" % (k, p) for k in kernels for p in pads], prow)
    # Does the error spread further where min|G_eff| is small? Every pair of kernels whose
    # min|G_eff| differ by more than 2x, at each pad, per threshold.
    parts, ok = [], True
    for ti, t in enumerate(SPREAD):
        pairs, bad = 0, []
        for pad in pads:
            for a in kernels:
                for b in kernels:
                    ga, gb = get[(a, pad)]["report"]["min_G_eff"], get[(b, pad)]["report"]["min_G_eff"]
                    if ga * 2 < gb:
                        pairs += 1
                        if spreads[(a, pad)][ti] < spreads[(b, pad)][ti]:
                            bad.append("%s (min|G_eff| %.3g) %.3f < %s (%.3g) %.3f at pad %d"
                                       % (a, ga, spreads[(a, pad)][ti], b, gb, spreads[(b, pad)][ti], pad))
        ok &= not bad
        parts.append("spread >%g%%: %d of %d pairs agree%s" % (100 * t, pairs - len(bad), pairs,
                                                             "" if not bad else " (not: " + "; ".join(bad) + ")"))
    verdict = ("**Verdict: %s** - the boundary error spreads at least as far where min|G_eff| is smaller, over "
               "the kernel pairs whose min|G_eff| are more than 2x apart: %s."
               % ("holds" if ok else "does NOT hold everywhere", "; ".join(parts)))
    o.line(verdict, "")
    for pad in pads:
        if pad:
            left = [k for k in kernels if spreads[(k, pad)][-1] > 0]
            o.line("At pad %d the profile still differs from the reference's by more than %g%% for: %s." % (
                pad, 100 * SPREAD[-1], ", ".join("%s (min|G_eff| %.3g, out to %.3f)" % (
                    k, get[(k, pad)]["report"]["min_G_eff"], spreads[(k, pad)][-1]) for k in left) or "no kernel"), "")
    return ok, verdict


def float32(runs, o):
    fr = [r for r in runs if r["section"] == "float32"]
    rows = []
    tiny = True
    for r in fr:
        rel = r["l2_difference"] / r["l2_double"]
        tiny &= r["max_diff"] > 0 and r["max_diff"] < TINY and r["l2_difference"] != 0 and abs(rel) < 1e-4
        rows.append([r["kernel"], "%s %s" % (r["lattice"], r["size"]), "%g" % r["epsilon"], "%.9e" % r["l2_double"],
                     "%.9e" % r["l2_float"], "%+.3e" % r["l2_difference"], "%+.2e" % rel, "%.3e" % r["max_diff"],
                     "%.4g" % r["max_coefficient"], "%.3e" % r["max_rounding"]])
        for m in ("l2_double", "l2_float", "l2_difference", "max_diff", "max_coefficient", "max_rounding"):
            o.value("float32", r["kernel"], m, r[m], pad=r["pad"], epsilon=r["epsilon"])
    o.line("## 4. Float32 coefficients", "",
           "The prefilter computes in double; the .vdb and the GPU texture hold float32. `bccvol-float32-loss "
           "--pad %d --samples %d`: the same double coefficients c reconstructed as fl(c) and exactly "
           "(fl(c) plus the reconstructed rounding residual c - fl(c)), on the same points." % (fr[0]["pad"], fr[0]["samples"]), "")
    o.table(["kernel", "lattice", "epsilon", "L2 double", "L2 float32", "float - double", "relative",
             "max abs(f_double - f_float)", "max abs c", "max abs(c - fl(c))"], rows)
    verdict = ("**Verdict: %s** - the float32 difference is nonzero and tiny (0 < max |f_double - f_float| < %g, "
               "relative L2 change < 1e-4, for every kernel)." % ("holds" if tiny else "does NOT hold", TINY))
    o.line(verdict, "")
    return tiny, verdict


QUASI_GAIN = 0.03  # measured white-noise gain within 3% of sqrt(sum of squared taps)


def quasi(runs, o):
    """Section 5: every kernel with a quasi filter, its quasi rows beside its FFT rows."""
    bench = [r for r in runs if r["section"] == "quasi"]
    kernels = list(dict.fromkeys(r["kernel"] for r in bench))
    o.line("## 5. Quasi-interpolation against the exact prefilter", "",
           "`bccvol prefilter --method quasi`: one pass of a short filter over the samples (approximation "
           "order 4 instead of interpolation; no FFT, no division, local), for every kernel whose registry row "
           "names a quasi filter, with each of its filters, beside the FFT prefilter at the kernel's default "
           "epsilon. Error, noise and boundary rows come from the runs of sections 2 and 3 (the same lattices, "
           "points and noise), noise gain, time and memory from `bccvol-bench-quasi`.", "")
    if not kernels:
        verdict = "**Verdict: holds** - no kernel has a quasi filter (nothing to compare)."
        o.line(verdict, "")
        return True, verdict
    method = lambda r: r.get("method", "fft")  # noqa: E731
    ok_gain, ok_local, notes = True, True, []
    for k in kernels:
        methods = [r["method"] for r in bench if r["kernel"] == k and r["case"] == "noise"]
        # (a) error, Table 4's layout
        br = {(method(r), r["pad"]): r for r in runs if r["section"] == "boundary" and r["eval"]["kernel"] == k}
        smp = {r["pad"]: r for r in runs if r["section"] == "quasi-samples" and r["eval"]["kernel"] == k}
        rows = []
        for pad in sorted(smp):
            for label, e in [("samples", smp[pad]["eval"])] + [(m, br[(m, pad)]["eval"]) for m in methods]:
                rows.append([label, str(pad), "%.6f" % e["l1_mean"], "%.6f" % e["l1_std"], "%.6f" % e["l2_mean"],
                             "%.6f" % e["l2_std"], "%.6f" % e["max_error"]])
                for name in ("l1_mean", "l1_std", "l2_mean", "l2_std", "max_error"):
                    o.value("quasi-error", k, name, e[name], pad=pad, coefficients=label)
        e0 = next(iter(smp.values()))["eval"]
        o.line("### %s: error (Table 4's layout), ML on %s %s, %d points" % (k, e0["lattice"].upper(), e0["size"],
                                                                            e0["samples"]), "")
        o.table(["coefficients", "pad", "mu_1", "sqrt(sigma_1)", "mu_2", "sqrt(sigma_2)", "max"], rows)
        # (b) noise: the coefficients' gain, analytic and measured, and what reaches f_r
        sw = [r for r in runs if r["section"] == "sweep" and r["eval"]["kernel"] == k]
        l2 = {}
        for r in sw:
            if r["sweep"] == "quasi":
                l2[(r["report"]["method"], r["sigma"])] = r["eval"]["l2_mean"]
            elif r["sweep"] == "lambda" and r["report"]["lambda"] == 0:
                l2[("fft", r["sigma"])] = r["eval"]["l2_mean"]
            elif r["sweep"] == "samples":
                l2[("samples", r["sigma"])] = r["eval"]["l2_mean"]
        sigmas = sorted({s for _, s in l2})
        rows = []
        for m in ["samples"] + methods:
            nb = next((r for r in bench if r["kernel"] == k and r["case"] == "noise" and r["method"] == m), None)
            cells = ["%.4g" % nb["analytic"], "%.4g" % nb["measured"], "%.4g" % nb["measured_interior"]] if nb else ["1", "", ""]
            if nb:
                rel = nb["measured_interior"] / nb["analytic"] - 1
                cells.append("%+.2f%%" % (100 * rel))
                if m != "fft":
                    ok_gain &= abs(rel) < QUASI_GAIN
                for name in ("analytic", "measured", "measured_interior"):
                    o.value("quasi-noise", k, "noise_gain_" + name, nb[name], coefficients=m)
            else:
                cells.append("")
            cells += ["%.4e" % l2[(m, s)] if (m, s) in l2 else "" for s in sigmas]
            cells += ["%.3f" % (max(0.0, l2[(m, s)] - l2[(m, 0)]) ** 0.5 / s) if (m, s) in l2 and (m, 0) in l2 else ""
                      for s in sigmas if s > 0]
            rows.append([m] + cells)
        nsize = next(r["size"] for r in bench if r["kernel"] == k and r["case"] == "noise")
        o.line("### %s: noise" % k, "",
               "Coefficient noise gain ||c||/||f|| for white noise: analytic (quasi: sqrt of the sum of the squared "
               "taps; fft: `prefilter --report`, the RMS of the inverse filter's gain over the spectrum) and "
               "measured on Gaussian noise on BCC %s (all stored samples, and those not next to the clamped "
               "edge). L2 and the noise reaching the reconstruction, sqrt(mu_2(sigma) - mu_2(0)) / sigma, from "
               "section 2's runs (fft: lambda 0, the default epsilon)." % nsize, "")
        o.table(["coefficients", "gain (analytic)", "gain (measured)", "measured, interior", "interior vs analytic"]
                + ["L2, sigma %g" % s for s in sigmas] + ["f_r noise / sigma at %g" % s for s in sigmas if s > 0], rows)
        # (c) the boundary, each method against its own pad-16 reference
        rows = []
        for m in methods:
            ref = br[(m, REF_PAD)]
            h = spacing(ref["eval"]["lattice"], ref["lattice_step"])
            for pad in sorted(p for (mm, p) in br if mm == m and p != REF_PAD):
                r = br[(m, pad)]
                prof, rprof = r["eval"]["profile"], ref["eval"]["profile"]
                face = prof[0]["l2_mean"] / rprof[0]["l2_mean"]
                sp = [spread(prof, rprof, t) for t in SPREAD]
                same = all(a["l2_mean"] == b["l2_mean"] for a, b in zip(prof, rprof))
                if m != "fft" and pad >= 4:
                    ok_local &= same
                rows.append([m, pad, "%.4e" % r["eval"]["l2_mean"], "%.4e" % ref["eval"]["l2_mean"], "%.4g" % face]
                            + ["%.3f (%.1f h)" % (x, x / h) for x in sp] + ["yes" if same else "no"])
                for name, v in (("l2_mean", r["eval"]["l2_mean"]), ("face_bin_l2_ratio", face)) + tuple(
                        ("spread_%g" % t, x) for t, x in zip(SPREAD, sp)):
                    o.value("quasi-boundary", k, name, v, pad=pad, coefficients=m)
        o.line("### %s: the boundary" % k, "",
               "As section 3: L2 per distance bin against the same method at pad %d. The FFT's wrap-around "
               "spreads from the faces as far as its inverse filter's decay; quasi-interpolation reads the nearest "
               "neighbours only, clamped per coset at the stored edge, so with a pad as wide as kernel plus filter "
               "its reconstruction in the box is the reference's, bin for bin ('identical')." % REF_PAD, "")
        o.table(["coefficients", "pad", "L2", "L2 pad %d" % REF_PAD, "face-bin L2 / ref"]
                + ["spread >%g%%" % (100 * t) for t in SPREAD] + ["identical to ref"], rows)
        # (d) time and memory
        rows = []
        for r in [r for r in bench if r["kernel"] == k and r["case"] == "time"]:
            rows.append([r["method"], r["size"], "%.4f s" % r["seconds"], "%.3f" % r["ratio_to_fft"],
                         "%.0f MiB" % (r["peak_bytes"] / 2 ** 20), "%.2fx" % r["peak_over_input"]])
            for name in ("seconds", "ratio_to_fft", "peak_bytes", "peak_over_input"):
                o.value("quasi-time", k, name, r[name], coefficients=r["method"])
        t0 = next(r for r in bench if r["kernel"] == k and r["case"] == "time")
        o.line("### %s: time and memory" % k, "",
               "`bccvol-bench-quasi`: the library call on ML, BCC %s, best of %d with the methods alternating, %d "
               "hardware threads; peak: the resident-set high-water mark of a fresh process that resamples and "
               "filters once, over the float input's size." % (t0["size"], t0["rounds"], t0["threads"]), "")
        o.table(["coefficients", "lattice", "time", "vs fft", "peak", "peak / input"], rows)
    verdict = ("**Verdict: %s** - quasi-interpolation's measured white-noise gain is sqrt(sum of squared taps) "
               "(within %g%% away from the edge) and, at pad 4 and wider, its reconstruction in the box is the "
               "padded reference's bin for bin: the clamped edge stays in the pad."
               % ("holds" if ok_gain and ok_local else "does NOT hold", 100 * QUASI_GAIN))
    o.line(verdict, "")
    return ok_gain and ok_local, verdict


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--bccvol", required=True, help="the binary whose registry says what each kernel should do")
    a = ap.parse_args()
    runs = lib.read_jsonl(a.runs)
    expect = {k["name"]: k["alternating"] for k in lib.kernels(a.bccvol)}
    if not runs:
        sys.exit("format_stability.py: expected runs in %s, found none" % a.runs)
    o = Out()
    o.line("# Stability where methods fail", "",
           "From `scripts/stability.sh` (%d runs in stability.jsonl). Kernel names as in `bccvol kernels`." % len(runs), "")
    verdicts = [alternating(runs, o, expect)] + [f(runs, o) for f in (sweeps, boundary, float32, quasi)]
    o.md[4:4] = ["Verdicts:", ""] + ["- " + v for _, v in verdicts] + [""]
    text = "\n".join(o.md) + "\n"
    os.makedirs(a.out, exist_ok=True)
    lib.write_text(os.path.join(a.out, "stability.md"), text)
    lib.write_csv(os.path.join(a.out, "stability.csv"),
                  ["section", "kernel", "pad", "sigma", "epsilon", "lambda", "coefficients", "metric", "value"], o.csv)
    lib.print_text(text + "\nwrote %s/stability.md, stability.csv, stability.jsonl" % a.out)
    # The verdicts are findings, not failures: tests/test_stability.sh decides what must hold.
    return 0


if __name__ == "__main__":
    sys.exit(main())
