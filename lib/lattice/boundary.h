#pragma once
// How a lattice's samples continue past its faces, where a filter over the whole lattice (the
// FFT prefilter, resample's in-run prefilter) needs them (docs/DESIGN.md §prefilter): the
// prefilter's option and what a volume's coefficients record (lattice/holds.h).
#include <string>

namespace bcc {

enum class Boundary { Clamp, Periodic, Mirror, Reflect };
const char* to_string(Boundary b);
// "reflect" | "clamp" | "periodic" | "mirror", else UsageError
Boundary parse_boundary(const std::string& s);

}  // namespace bcc
