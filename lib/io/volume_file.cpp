#include <bccvol/io/volume_file.h>
#include <bccvol/io/input_file.h>
#include <bccvol/io/atomic_file.h>
#include <bccvol/io/format.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <cstdio>

namespace bcc {

const char* const kAllowNonfiniteHint = "use --allow-nonfinite to accept";

Volume read_volume(const std::string& path, const RawLayout* raw) {
    check_input_file(path);
    if (raw) return layout_format().read(path, raw);
    // Content first: a misnamed file still reads, and a .vdb that is really NRRD (or
    // garbage) gets the message of the format it actually is.
    if (const VolumeFormat* f = format_by_content(path)) return f->read(path, nullptr);
    // Unrecognised content under a known name: let that reader say what is wrong.
    if (const VolumeFormat* f = format_by_extension(path, false)) return f->read(path, nullptr);
    throw Error(path + ": unknown volume format; expected " + readable_formats(false) + " (resample also reads " +
                layout_format().layout_help + ")");
}

std::uint64_t write_volume(const Volume& v, const std::string& path, const WriteOptions& o) {
    check_volume_name(path, v.spec.kind);
    check_write_options(path, o);
    if (!o.is_float() && !v.holds.is_samples())
        throw UsageError("output '" + path + "': --output-type " + o.type + " is for samples; expected float32 for '" +
                         v.holds.name() + "' coefficients (rounding them changes every reconstructed value)");
    return format_by_extension(path, true)->write(v, path, o);
}

void check_finite(const Volume& v, const std::string& what, const std::string& hint) {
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
    throw Error(what + buf + "; expected finite data (" + hint + ")");
}

}  // namespace bcc
