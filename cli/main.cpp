// bccvol: thin over libbccvol — parse, call the library, report.
#include "commands.h"

#include <bccvol_version.h>
#include <io/atomic_file.h>
#include <io/format.h>
#include <io/input_file.h>
#include <io/vdb_file.h>
#include <io/volume_file.h>
#include <util/echo.h>
#include <util/error.h>
#include <util/memory_budget.h>

#include <CLI/Version.hpp>
#include <OpenEXR/OpenEXRConfig.h>
#include <fftw3.h>
#include <openvdb/version.h>
#include <png.h>
#include <tbb/version.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>

namespace bcc::cli {

static std::string g_command_line;

const std::string& command_line() { return g_command_line; }

std::string version_string() {
    std::string s = "bccvol " BCCVOL_VERSION "\n";
    s += "  OpenVDB " + std::string(OPENVDB_LIBRARY_VERSION_STRING) + "\n";
    s += "  OpenEXR " OPENEXR_VERSION_STRING "\n";
    s += "  FFTW " + std::string(fftw_version) + "\n";
    s += "  CLI11 " CLI11_VERSION "\n";
    s += "  TBB " + std::to_string(TBB_VERSION_MAJOR) + "." + std::to_string(TBB_VERSION_MINOR) + "\n";
    s += "  libpng " PNG_LIBPNG_VER_STRING;
    return s;
}

void check_output(const std::string& path, LatticeKind kind) {
    check_volume_name(path, kind);
    check_writable(path);
}

void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i)
        for (std::size_t j = i + 1; j < outputs.size(); ++j)
            if (same_output(outputs[i].second, outputs[j].second))
                throw UsageError(outputs[i].first + " '" + outputs[i].second + "' and " + outputs[j].first + " '" +
                                 outputs[j].second + "' name the same file: expected two different outputs");
}

void write_output(Volume& v, const std::string& path) {
    v.meta["bccvol:command"] = g_command_line;
    v.meta["bccvol:version"] = BCCVOL_VERSION;
    write_volume(v, path);
}

}  // namespace bcc::cli

namespace {

// The one error line: whatever a message quotes is escaped and cut once more here (a reader
// that forgot echo() must still not reach the terminal raw or print a second line).
int fail_line(const char* kind, const std::string& msg, const char* tail, int code) {
    std::fprintf(stderr, "bccvol: %s%s%s\n", kind, bcc::echo(msg, 2000).c_str(), tail);
    return code;
}

// Output that never arrived is a failure (issue 17): `info --json > /dev/full`, a full disk
// or a closed stdout left no output and exit 0.
int check_stdout(int code) {
    std::cout.flush();
    if (std::fflush(stdout) == 0 && !std::ferror(stdout) && std::cout.good()) return code;
    const int err = errno;
    std::fprintf(stderr, "bccvol: error: cannot write to standard output: %s\n",
                 err && std::ferror(stdout) ? std::strerror(err) : "the write failed");
    return code ? code : 1;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace bcc;
    // A file-size limit (RLIMIT_FSIZE) then fails the write with EFBIG, one line naming it,
    // instead of killing the process with SIGXFSZ.
    std::signal(SIGXFSZ, SIG_IGN);
    for (int i = 0; i < argc; ++i) cli::g_command_line += (i ? " " : "") + std::string(argv[i]);

    CLI::App app{"bccvol: volume data on the body-centered cubic lattice (resample, prefilter, render, eval)"};
    app.set_version_flag("--version", cli::version_string());
    app.require_subcommand(1);
    // Global options, accepted before or after the subcommand (fallthrough), applied the
    // moment they are parsed so that every later check sees them.
    app.fallthrough();
    app.add_option_function<std::string>(
           "--max-memory", [](const std::string& s) { set_memory_budget(parse_memory_size(s)); },
           "cap on what one run may allocate, e.g. 512M or 4G (binary units); default 80% of the smallest of "
           "physical memory, the cgroup limit and RLIMIT_AS, here " + format_bytes(double(default_memory_budget())))
        ->type_name("SIZE")
        ->trigger_on_parse();
    app.add_flag_callback("--densify", [] { set_vdb_densify(true); },
                          "read a sparse foreign VDB grid (active voxels under 1/16 of their bounding box) densely "
                          "over its whole box, 8 B a voxel of the box")
        ->trigger_on_parse();
    app.add_flag_callback("--allow-external-data", [] { set_allow_external_data(true); },
                          "let an NRRD header's 'data file' name a file outside the header's folder (an absolute "
                          "path, '..' or a link that leads out)")
        ->trigger_on_parse();
    cli::add_resample(app);
    cli::add_prefilter(app);
    cli::add_render(app);
    cli::add_eval(app);
    cli::add_info(app);
    cli::add_kernels(app);
    cli::add_plan(app);
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands({})) {
            names += (names.empty() ? "" : ", ") + sub->get_name();
            known = known || sub->get_name() == argv[1];
        }
        if (!known) {
            std::fprintf(stderr, "bccvol: usage error: unknown command '%s' (expected one of: %s)\n", echo(argv[1]).c_str(), names.c_str());
            return 2;
        }
    }
    // An empty value acted as if the option were absent (issue 17: `--at ""`, `--reference ""`,
    // `--tf ""`); no option or operand of bccvol takes an empty string.
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool joined = arg.size() > 3 && arg.compare(0, 2, "--") == 0 && arg.back() == '=';
        if (!arg.empty() && !joined) continue;
        const std::string what = joined ? arg.substr(0, arg.size() - 1)
                                 : i > 1 && argv[i - 1][0] == '-' ? std::string(argv[i - 1])
                                                                  : "argument " + std::to_string(i);
        return fail_line("usage error: ", what + ": expected a value, given an empty one", " (see --help)", 2);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return check_stdout(app.exit(e));
    } catch (const CLI::ParseError& e) {
        return fail_line("usage error: ", e.what(), " (see --help)", 2);
    } catch (const UsageError& e) {
        return fail_line("usage error: ", e.what(), "", 2);
    } catch (const Error& e) {
        return fail_line("error: ", e.what(), "", 1);
    } catch (const std::bad_alloc&) {
        return fail_line("error: ", "out of memory", "", 1);
    } catch (const std::exception& e) {
        return fail_line("error: ", e.what(), "", 1);
    }
    return check_stdout(0);
}
