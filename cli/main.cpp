// bccvol: thin over libbccvol — parse, call the library, report.
#include "commands.h"

#include <bccvol_version.h>
#include <io/atomic_file.h>
#include <io/format.h>
#include <io/input_file.h>
#include <io/vdb_file.h>
#include <io/volume_file.h>
#include <util/error.h>
#include <util/memory_budget.h>

#include <CLI/Version.hpp>
#include <OpenEXR/OpenEXRConfig.h>
#include <fftw3.h>
#include <openvdb/version.h>
#include <png.h>
#include <tbb/version.h>

#include <csignal>
#include <cstdio>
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

std::uint64_t write_output(Volume& v, const std::string& path, const WriteOptions& o) {
    v.meta["bccvol:command"] = g_command_line;
    v.meta["bccvol:version"] = BCCVOL_VERSION;
    return write_volume(v, path, o);
}

}  // namespace bcc::cli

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
            std::fprintf(stderr, "bccvol: usage error: unknown command '%s' (expected one of: %s)\n", argv[1], names.c_str());
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "bccvol: usage error: %s (see --help)\n", e.what());
        return 2;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "bccvol: usage error: %s\n", e.what());
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "bccvol: error: %s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "bccvol: error: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bccvol: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
