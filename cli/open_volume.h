#pragma once
// The open step of every command that reconstructs a volume with a kernel: read it, check
// that it is on the kernel's lattice, finite, and holds what the command needs. Its
// options (the input, --force, --allow-nonfinite, raw layout) are registered here too, so
// a message never names an option the command lacks.
#include <bccvol/kernels/kernel.h>
#include <bccvol/lattice/volume.h>

#include <CLI/CLI.hpp>

#include <string>

namespace bcc::cli {

enum class VolumeUse {
    Resample,     // raw input; --force, --allow-nonfinite (the coefficient rule: resample_volume.h)
    Prefilter,    // samples (--force: whatever it holds); always finite: the DFT spreads a NaN everywhere
    Reconstruct,  // eval, render: the kernel's coefficients (--force: whatever it holds); --allow-nonfinite
};

struct VolumeInput {
    VolumeUse use;
    std::string path;
    bool force = false, allow_nonfinite = false;
    std::string dims, type, spacing, endian = "little";  // VolumeUse::Resample: raw data

    explicit VolumeInput(VolumeUse u) : use(u) {}
};

// Adds the input (required unless the command has other sources) and the options of `in.use`.
CLI::Option* add_volume_input(CLI::App& s, VolumeInput& in, const std::string& what, bool required);

// The volume, checked; every failure is one bcc::Error (or UsageError) naming the file.
Volume open_volume(const VolumeInput& in, const Kernel& k);

}  // namespace bcc::cli
