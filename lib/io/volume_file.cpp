#include <io/volume_file.h>
#include <io/atomic_file.h>
#include <io/nrrd.h>
#include <io/vdb_file.h>
#include <util/error.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace bcc {

namespace {

enum class Format { Unknown, Vdb, Nrrd };

// Content first: a misnamed file still reads, and a .vdb that is really NRRD (or
// garbage) gets the message of the format it actually is.
Format sniff(const std::string& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    unsigned char b[8] = {0};
    const std::size_t n = f ? std::fread(b, 1, sizeof b, f.get()) : 0;
    // OpenVDB writes the int64 magic 0x56444220 ("VDB ") in little-endian order.
    if (n >= 8 && b[0] == 0x20 && b[1] == 0x42 && b[2] == 0x44 && b[3] == 0x56 && !b[4] && !b[5] && !b[6] && !b[7])
        return Format::Vdb;
    if (n >= 7 && std::memcmp(b, "NRRD000", 7) == 0) return Format::Nrrd;
    return Format::Unknown;
}

bool ends_with(const std::string& s, const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    if (s.size() < n) return false;
    for (std::size_t i = 0; i < n; ++i)
        if (std::tolower((unsigned char)s[s.size() - n + i]) != suffix[i]) return false;
    return true;
}

}  // namespace

Volume read_volume(const std::string& path, const RawLayout* raw) {
    check_readable(path);
    if (raw) return read_raw(path, *raw);
    switch (sniff(path)) {
        case Format::Vdb: return read_vdb(path);
        case Format::Nrrd: return read_nrrd(path);
        case Format::Unknown: break;
    }
    // Unrecognised content under a known name: let that reader say what is wrong.
    if (ends_with(path, ".vdb")) return read_vdb(path);
    if (ends_with(path, ".nrrd") || ends_with(path, ".nhdr")) return read_nrrd(path);
    throw Error(path + ": unknown volume format; expected .vdb, .nrrd, .nhdr, or raw data with --dims and --type");
}

void check_finite(const Volume& v, const std::string& what) {
    std::uint64_t bad = 0;
    int first_c = -1;
    std::size_t first_i = 0;
    for (int c = 0; c < v.spec.coset_count(); ++c) {
        const auto& d = v.coset[c];
        for (std::size_t i = 0; i < d.size(); ++i) {
            if (std::isfinite(d[i])) continue;
            if (bad++ == 0) {
                first_c = c;
                first_i = i;
            }
        }
    }
    if (bad == 0) return;
    const float x = v.coset[first_c][first_i];
    const auto n = v.spec.stored_dims();
    const int p = v.spec.pad;
    const long i = long(first_i % n[0]) - p;
    const long j = long(first_i / n[0] % n[1]) - p;
    const long k = long(first_i / n[0] / n[1]) - p;
    const char* kind = std::isnan(x) ? "NaN" : x > 0 ? "+Inf" : "-Inf";
    char buf[200];
    std::snprintf(buf, sizeof buf, ": %llu non-finite sample%s (first %s at coset %d index (%ld,%ld,%ld))",
                  (unsigned long long)bad, bad == 1 ? "" : "s", kind, first_c, i, j, k);
    throw Error(what + buf + "; expected finite data (use --allow-nonfinite to accept)");
}

}  // namespace bcc
