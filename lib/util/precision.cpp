#include <bccvol/util/error.h>
#include <bccvol/util/precision.h>

namespace bcc {

const char* to_string(Precision p) { return p == Precision::Single ? "single" : "double"; }

Precision parse_precision(const std::string& s) {
    if (s == "double") return Precision::Double;
    if (s == "single") return Precision::Single;
    throw UsageError("unknown precision '" + s + "' (expected double or single)");
}

}  // namespace bcc
