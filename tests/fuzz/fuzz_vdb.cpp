// libFuzzer target (make fuzz): bccvol's VDB reading and validation run in-process
// (read_vdb_unguarded: the header checks, OpenVDB's stream parse, then VdbFile's walk of the
// tree, the grid checks and the dense copy). Crashes inside OpenVDB itself are what the
// guarded reader contains (docs/DESIGN.md §3); a reproducer of one goes to
// tests/fuzz/regressions/vdb/, where test_vdb_guard.cpp checks the guard turns it into one line.
#include <io/vdb_file.h>
#include <util/error.h>
#include <util/memory_budget.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace {

// OpenVDB reads files by name: one temporary file for the whole run, rewritten per input.
const std::string& scratch() {
    static const std::string path = [] {
        const char* dir = std::getenv("TMPDIR");
        std::string p = std::string(dir && *dir ? dir : "/tmp") + "/bccvol-fuzz-vdb-XXXXXX";
        const int fd = ::mkstemp(&p[0]);
        if (fd < 0) std::abort();
        ::close(fd);
        std::atexit([] { ::unlink(scratch().c_str()); });
        return p;
    }();
    return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const bool once = (bcc::set_memory_budget(std::uint64_t(256) << 20), true);
    (void)once;
    std::FILE* f = std::fopen(scratch().c_str(), "wb");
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
