// libFuzzer target (make fuzz): bccvol's VDB reading and validation run in-process
// (read_vdb_unguarded: the header checks, OpenVDB's stream parse, then VdbFile's walk of the
// tree, the grid checks and the dense copy). Crashes inside OpenVDB itself are what the
// guarded reader contains (docs/DESIGN.md §files); a reproducer of one goes to
// tests/fuzz/regressions/vdb/, where test_vdb_guard.cpp checks the guard turns it into one line.
#include <bccvol/io/vdb_file.h>
#include <bccvol/util/error.h>
#include <bccvol/util/options.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace {

// OpenVDB reads files by name: one temporary file for the whole run, rewritten per input. A
// plain array, so that the exit handler never sees a destroyed string.
char g_scratch[4096];

const char* scratch() {
    if (!g_scratch[0]) {
        const char* dir = std::getenv("TMPDIR");
        std::snprintf(g_scratch, sizeof g_scratch, "%s/bccvol-fuzz-vdb-XXXXXX", dir && *dir ? dir : "/tmp");
        const int fd = ::mkstemp(g_scratch);
        if (fd < 0) std::abort();
        ::close(fd);
        std::atexit([] { ::unlink(g_scratch); });
    }
    return g_scratch;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // 64 MiB, not the others' 256: --densify (odd-sized inputs) fills whole boxes up to it.
    static const bool once = (bcc::set_options(bcc::LibraryOptions{std::uint64_t(64) << 20}), true);
    (void)once;
    std::FILE* f = std::fopen(scratch(), "wb");
    if (!f) std::abort();
    if (std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    try {
        (void)bcc::read_vdb_unguarded(scratch(), (size & 1) != 0);
    } catch (const bcc::Error&) {
    } catch (const std::exception&) {  // what read_vdb's child reports as a damaged file
    }
    return 0;
}
