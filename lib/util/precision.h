#pragma once
// The real type the FFT prefilter computes in (docs/DESIGN.md §prefilter): a kernel's default
// (its registry row) and what a volume's coefficients were made in (lattice/holds.h), so it
// lives below both.
#include <string>

namespace bcc {

enum class Precision { Double, Single };
const char* to_string(Precision p);               // "double" | "single"
Precision parse_precision(const std::string& s);  // else UsageError

}  // namespace bcc
