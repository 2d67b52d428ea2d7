#pragma once
// Error of a reconstruction against a reference volume — a scan — instead of an analytic
// function (docs/DESIGN.md §eval): the truth is the reference's own samples, at its own grid
// points inside the reconstructed volume's box less a margin. The statistics are
// error_statistics' (the paper's Eqs. 20-23), plus RMSE and PSNR.
#include <bccvol/eval/error_stats.h>

#include <cstdint>
#include <optional>
#include <string>

namespace bcc {

struct ReferenceOptions {
    // World units cut from every face of the volume's box; unset: default_margin.
    std::optional<double> margin;
    // Only reference points whose value is >= this (the object, not the air).
    std::optional<double> mask_above;
    // 0: every reference point in the region; else a seeded random subset of that many.
    std::uint64_t points = 0;
    std::uint64_t seed = 1;
    Form form = Form::PP;
    int profile_bins = 0;  // > 0: also the error against distance from the volume's box faces
};

// A reference must be a CC volume of samples (not coefficients), finite. Throws bcc::Error
// naming `name` and what it holds.
void check_reference(const Volume& ref, const std::string& name);

// Throws bcc::Error naming both boxes unless ref's samples (padding included) span in's box.
void check_covers(const LatticeSpec& ref, const LatticeSpec& in, const std::string& ref_name);

// The kernel's support in world units — support_radius lattice units times in's world step
// per lattice unit, the largest over the axes — plus one reference spacing (the largest):
// the reference points closer than that to a face see the reconstruction's boundary
// handling (clamp, periodic prefilter seam) rather than the data.
double default_margin(const Kernel& k, const LatticeSpec& in, const LatticeSpec& ref);

// `box` shrunk by `margin` on every side (it may come out empty: lo > hi on some axis).
Box inner_box(const Box& box, double margin);

// The reference's grid points inside `region` (faces included), masked, as world points
// with the reference's value as the truth, in storage order. With opt.points > 0 and fewer
// than the eligible points, a subset of exactly opt.points: selection sampling (Knuth's
// Algorithm S), decision j a pure function of (seed, j), so the subset depends only on the
// seed and the eligible set. `eligible` receives the count before the subset.
EvalPoints reference_points(const Volume& ref, const Box& region, const ReferenceOptions& opt,
                            std::uint64_t* eligible = nullptr);

// Peak signal-to-noise ratio in dB: 10 log10(peak^2 / mse). +inf for mse 0 and peak > 0;
// NaN when peak is 0 (a constant reference has no signal range to compare with).
double psnr_db(double mse, double peak);

struct ReferenceResult {
    EvalResult stats;  // stats.samples = the reference points used
    double rmse = 0;   // sqrt(mu_2)
    double psnr = 0;   // psnr_db(mu_2, peak)
    double peak = 0;   // the reference's value range, max - min over all its samples
    double margin = 0;
    bool default_margin = true;
    Box region;
    std::uint64_t eligible = 0;  // reference points in the region (and the mask) before any subset
};

// A reference checked once (check_reference) with its peak, for measuring many volumes
// against it (the planner); it refers to `volume`, which must outlive it.
struct Reference {
    const Volume* volume = nullptr;
    std::string name;
    double peak = 0;  // max - min over all its samples
};
Reference make_reference(const Volume& ref, const std::string& name);

// IN reconstructed with k (CPU, double, TBB) at the reference's points, after checking the
// coverage; nullopt when no reference point is left in the region (or the mask).
std::optional<ReferenceResult> try_eval_reference(const Volume& in, const Kernel& k, const Reference& ref,
                                                  const ReferenceOptions& opt);
// The same, throwing bcc::Error (naming the region and the margin) when no point is left.
ReferenceResult eval_reference(const Volume& in, const Kernel& k, const Reference& ref, const ReferenceOptions& opt);

}  // namespace bcc
