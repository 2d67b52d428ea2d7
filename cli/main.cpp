// bccvol: thin over libbccvol — parse, call the library, report.
#include "commands.h"
#include "progress_line.h"

#include <bccvol_version.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/format.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/vdb_file.h>
#include <bccvol/io/volume_file.h>
#include <bccvol/util/echo.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/options.h>
#include <bccvol/util/suggest.h>

#include <CLI/Version.hpp>
#include <OpenEXR/OpenEXRConfig.h>
#include <fftw3.h>
#include <openvdb/version.h>
#include <png.h>
#include <tbb/version.h>

#include <cerrno>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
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

std::uint64_t write_output(Volume& v, const std::string& path, const WriteOptions& o, bool quiet) {
    if (g_interrupted) throw Cancelled();  // the work was stopped: write nothing of it
    v.meta["bccvol:command"] = g_command_line;
    v.meta["bccvol:version"] = BCCVOL_VERSION;
    const double bytes = double(v.spec.stored_count()) * sizeof(float);
    const bool large = !quiet && bytes > kLargeOutput;
    if (large) std::fprintf(stderr, "writing %s: %s of samples...\n", path.c_str(), format_bytes(bytes).c_str());
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t clamped = write_volume(v, path, o);
    if (!large) return clamped;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    struct stat st {};
    const std::string size = ::stat(path.c_str(), &st) == 0 ? format_bytes(double(st.st_size)) : "?";
    std::fprintf(stderr, "wrote %s: %s on disk in %.1f s\n", path.c_str(), size.c_str(), secs);
    return clamped;
}

// The options a first run needs, listed first in each command's --help; the rest follow
// under "Other options". Kept here, in one table, so each command's file stays about its work.
void group_options(CLI::App& app) {
    static const std::map<std::string, std::vector<std::string>> kMain = {
        {"resample", {"--function", "--lattice", "--size", "--samples-ratio", "--kernel", "--output"}},
        {"prefilter", {"--kernel", "--method", "--output"}},
        {"render", {"--kernel", "--iso", "--tf", "--size", "--output"}},
        {"eval", {"--kernel", "--function", "--reference", "--samples", "--at"}},
        {"slice", {"--kernel", "--output", "--axis", "--position", "--index", "--reference", "--window"}},
        {"plan", {"--target-error", "--function", "--reference", "--metric"}},
    };
    for (CLI::App* sub : app.get_subcommands({})) {
        const auto main = kMain.find(sub->get_name());
        if (main == kMain.end()) continue;
        for (CLI::Option* o : sub->get_options()) {
            if (o->get_positional()) continue;
            const std::string name = o->get_name();
            // The help flag opens the first group: CLI11 lists groups in the order of their first option.
            const bool first = o == sub->get_help_ptr() ||
                               std::find(main->second.begin(), main->second.end(), name) != main->second.end();
            o->group(first ? "Main options" : "Other options");
        }
    }
}

// CLI11's "The following arguments were not expected: 0.7 --sampels-ratio" names the
// value first and suggests nothing: name the unknown option and the closest ones of the
// command (and the global options) instead; "" when no extra argument is an option.
std::string unknown_option_message(CLI::App& app) {
    CLI::App* sub = nullptr;
    for (CLI::App* s : app.get_subcommands()) sub = s;
    std::vector<std::string> names;
    for (CLI::App* a : {&app, sub}) {
        if (!a) continue;
        for (const CLI::Option* o : a->get_options()) {
            for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
            for (const std::string& n : o->get_snames()) names.push_back("-" + n);
        }
    }
    std::vector<std::string> extras = sub ? sub->remaining() : app.remaining();
    if (sub)
        for (const std::string& e : app.remaining()) extras.push_back(e);
    for (const std::string& e : extras) {
        if (e.size() < 2 || e[0] != '-' || (e[1] >= '0' && e[1] <= '9') || e[1] == '.') continue;
        const std::string name = e.substr(0, e.find('='));
        return "unknown option '" + name + "'" + (sub ? " of " + sub->get_name() : std::string()) +
               did_you_mean(name, names);
    }
    return "";
}

}  // namespace bcc::cli

namespace {

// The one error line: whatever a message quotes is escaped and cut once more here (a reader
// that forgot echo() must still not reach the terminal raw or print a second line).
int fail_line(const char* kind, const std::string& msg, const char* tail, int code) {
    bcc::cli::clear_progress_line();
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

// SIGINT and SIGTERM (docs/commands.md, exit codes): the first, while the library computes,
// sets the flag that the CLI's sink reports as cancelled(), so the step throws
// bcc::Cancelled at its next progress report and main exits 128+signal with one line, no
// output and no temporary. During a write (a temporary file exists), after kGraceSeconds
// in a step that reports nothing, or at a second signal, the signal does what it did before
// this handler: the temporaries being written unlinked (io/atomic_file.h), then death by it.
// Only over the default action, as atomic_file's own handler: a signal the shell ignores
// (nohup) stays ignored.
constexpr unsigned kGraceSeconds = 2;
volatile std::sig_atomic_t g_signal = 0;

// The default action back, and the signal again: delivered at once from the alarm's
// handler, and when it returns from the signal's own (which blocks it meanwhile).
extern "C" void die_of_signal(int) {
    const int sig = g_signal ? int(g_signal) : SIGINT;
    (void)bcc::unlink_temporaries_in_signal_handler();
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(sig, &dfl, nullptr);
    ::raise(sig);
}

extern "C" void on_interrupt(int sig) {
    g_signal = sig;
    if (bcc::cli::g_interrupted || bcc::unlink_temporaries_in_signal_handler() > 0) {
        die_of_signal(sig);
        return;
    }
    bcc::cli::g_interrupted = true;
    ::alarm(kGraceSeconds);
}

void install_interrupt_handlers() {
    struct sigaction sa {};
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGALRM}) sigaddset(&sa.sa_mask, sig);
    for (int sig : {SIGINT, SIGTERM}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0 || (old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
        sa.sa_handler = on_interrupt;
        ::sigaction(sig, &sa, nullptr);
    }
    sa.sa_handler = die_of_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGALRM, &sa, nullptr);
}

}  // namespace

// Failures no catch in main can see: log4cplus (loaded with OpenVDB) starts a thread in its
// static initializer, so under `prlimit --as=100000000` std::system_error reached the
// default terminate handler, two lines and SIGABRT (issue 17). This handler is installed
// from .preinit_array, which runs before any shared library's initializers.
static bool g_in_main = false;

[[noreturn]] static void terminate_in_one_line() {
    std::string what = "an exception nothing caught";
    if (const std::exception_ptr e = std::current_exception()) {
        try {
            std::rethrow_exception(e);
        } catch (const std::exception& x) {
            what = x.what();
        } catch (...) {
        }
    }
    std::string limit;
    rlimit as{};
    if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
        limit = ", under an address-space limit (ulimit -v) of " + std::to_string(as.rlim_cur >> 20) + " MiB";
    std::fprintf(stderr, "bccvol: error: %s (%s%s)\n", bcc::echo(what).c_str(),
                 g_in_main ? "uncaught" : "before main, while its libraries loaded", limit.c_str());
    std::fflush(stderr);
    ::_exit(1);
}

static void install_terminate(int, char**, char**) { std::set_terminate(terminate_in_one_line); }
[[gnu::section(".preinit_array"), gnu::used]] static void (*g_preinit)(int, char**, char**) = install_terminate;

int main(int argc, char** argv) {
    using namespace bcc;
    g_in_main = true;
    // A file-size limit (RLIMIT_FSIZE) then fails the write with EFBIG, one line naming it,
    // instead of killing the process with SIGXFSZ.
    std::signal(SIGXFSZ, SIG_IGN);
    install_interrupt_handlers();
    for (int i = 0; i < argc; ++i) cli::g_command_line += (i ? " " : "") + std::string(argv[i]);

    CLI::App app{"bccvol: volume data on the body-centered cubic lattice (resample, prefilter, render, eval)"};
    app.set_version_flag("--version", cli::version_string());
    app.require_subcommand(1);
    // Global options, accepted before or after the subcommand (fallthrough): the library's
    // options (util/options.h), set the moment each is parsed so that every later check sees them.
    app.fallthrough();
    LibraryOptions lib;
    app.add_option_function<std::string>(
           "--max-memory",
           [&lib](const std::string& s) {
               lib.max_memory = parse_memory_size(s);
               set_options(lib);
           },
           "cap on what one run may allocate, e.g. 512M or 4G (binary units); default 80% of the smallest of "
           "physical memory, the cgroup limit and RLIMIT_AS, here " + format_bytes(double(default_memory_budget())))
        ->type_name("SIZE")
        ->trigger_on_parse();
    app.add_flag_callback("--densify",
                          [&lib] {
                              lib.vdb_densify = true;
                              set_options(lib);
                          },
                          "read a sparse foreign VDB grid (active voxels under 1/16 of their bounding box) densely "
                          "over its whole box, 8 B a voxel of the box")
        ->trigger_on_parse();
    app.add_flag_callback("--allow-external-data",
                          [&lib] {
                              lib.allow_external_data = true;
                              set_options(lib);
                          },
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
    cli::add_slice(app);
    cli::group_options(app);
    if (argc > 1 && argv[1][0] != '-') {
        std::string names;
        std::vector<std::string> list;
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands({})) {
            names += (names.empty() ? "" : ", ") + sub->get_name();
            list.push_back(sub->get_name());
            known = known || sub->get_name() == argv[1];
        }
        if (!known) {
            std::fprintf(stderr, "bccvol: usage error: unknown command '%s'%s (expected one of: %s)\n", echo(argv[1]).c_str(),
                         did_you_mean(argv[1], list).c_str(), names.c_str());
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
    } catch (const CLI::ExtrasError& e) {
        const std::string unknown = cli::unknown_option_message(app);
        return fail_line("usage error: ", unknown.empty() ? e.what() : unknown.c_str(), " (see --help)", 2);
    } catch (const CLI::ParseError& e) {
        return fail_line("usage error: ", e.what(), " (see --help)", 2);
    } catch (const Cancelled&) {
        ::alarm(0);  // stopped in time: no forced death now
        return fail_line("", "interrupted", "", 128 + (g_signal ? int(g_signal) : SIGINT));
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
