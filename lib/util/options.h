#pragma once
// The library's process-wide configuration in one place (docs/DESIGN.md §errors-and-outputs), as pbrt-v4's
// one options struct: the program fills it once, from its global options, before the work
// (the CLI as it parses --max-memory, --densify, --allow-external-data), and the library
// only reads it. Not for changing while library calls run on other threads.
#include <cstdint>

namespace bcc {

struct LibraryOptions {
    // What one run may allocate (util/memory_budget.h); 0: the default, 80% of the smallest
    // system limit, and the refusals then say where that came from.
    std::uint64_t max_memory = 0;
    // A foreign VDB grid whose active voxels fill under 1/16 of their bounding box is read
    // densely over the box instead of refused (io/vdb_file.h).
    bool vdb_densify = false;
    // An NRRD header's `data file` may name a file outside the header's folder (io/nrrd.h).
    bool allow_external_data = false;
};

const LibraryOptions& options();
void set_options(const LibraryOptions& o);

// Sets `o` for a scope and puts back what was there before: for tests and embedders that
// must not leave their options to whatever runs next.
class ScopedOptions {
public:
    explicit ScopedOptions(const LibraryOptions& o) : saved_(options()) { set_options(o); }
    ~ScopedOptions() { set_options(saved_); }
    ScopedOptions(const ScopedOptions&) = delete;
    ScopedOptions& operator=(const ScopedOptions&) = delete;

private:
    LibraryOptions saved_;
};

}  // namespace bcc
