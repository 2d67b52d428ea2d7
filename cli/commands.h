#pragma once
// Each subcommand registers itself on the app; its callback throws bcc::Error (exit 1) or
// bcc::UsageError (exit 2), and main turns either into one line on stderr.
#include <CLI/CLI.hpp>

#include <bccvol/io/write_options.h>
#include <bccvol/lattice/volume.h>

#include <string>
#include <utility>
#include <vector>

namespace bcc::cli {

void add_resample(CLI::App& app);
void add_prefilter(CLI::App& app);
void add_render(CLI::App& app);
void add_eval(CLI::App& app);
void add_info(CLI::App& app);
void add_kernels(CLI::App& app);
void add_plan(CLI::App& app);
void add_slice(CLI::App& app);

// The whole command line, recorded in every file written (bccvol:command).
const std::string& command_line();
// Before the work: the output name is of a format that holds `kind` (io/format.h), and
// its folder is writable.
void check_output(const std::string& path, LatticeKind kind);
// Before the work: no two of the (option, path) outputs name one file (an empty path is
// an output not asked for); bcc::UsageError naming both options.
void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);
// Stamps provenance (command, version) and writes the volume (write_volume); returns how
// many samples o.type clamped. Unless `quiet`, an output of more than kLargeOutput bytes of
// samples gets a line on stderr before (its size) and after (the file's size and the time),
// since writing it can take seconds with nothing else to show.
constexpr double kLargeOutput = 64.0 * 1024 * 1024;
std::uint64_t write_output(Volume& v, const std::string& path, const WriteOptions& o = {}, bool quiet = false);
inline std::uint64_t write_output(Volume& v, const std::string& path, bool quiet) {
    return write_output(v, path, WriteOptions{}, quiet);
}
std::string version_string();

}  // namespace bcc::cli
