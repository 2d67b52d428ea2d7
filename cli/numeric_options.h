#pragma once
// Every numeric option of every command is checked here, while CLI11 parses (so before any
// work): the whole text must be a number (no trailing junk), a real must be finite, an
// integer must fit in 64 bits (an unsigned one is never negative: "-1" would wrap), and the
// value must lie in the option's range. The refusal is one line naming the range and the
// text given: "--step: expected a finite number > 0 and <= 100 (voxels), given 'nan'"
// (docs/DESIGN.md §errors-and-outputs). Ranges that depend on the data (render's steps per ray) are
// checked where the data are known, still before the work.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace bcc::cli {

enum class Bound { Closed, Open, None };

// A finite real in [lo, hi], each end closed, open or absent (Bound::None: no limit that side).
CLI::Validator real_in(double lo, Bound lo_kind, double hi, Bound hi_kind, const std::string& unit = "");
// Any finite real.
CLI::Validator finite_real(const std::string& unit = "");
// A signed integer lo..hi.
CLI::Validator integer_in(long long lo, long long hi, const std::string& unit = "");
// An unsigned 64-bit integer lo..hi (a seed, a point count).
CLI::Validator unsigned_in(std::uint64_t lo, std::uint64_t hi = UINT64_MAX, const std::string& unit = "");

// Above every GL driver's GL_MAX_VIEWPORT_DIMS (checked once there is a context), and small
// enough that W x H pixels of RGBA float stay within 64-bit arithmetic everywhere.
inline constexpr int kMaxImageSide = 65536;

// "WxH" or "N" (square), each 1..max, parsed in 64 bits so that the message echoes what was
// given; bcc::UsageError "OPTION: expected WxH (or N) with 1 <= W, H <= max, given 'S'".
std::pair<int, int> parse_image_size(const std::string& s, const char* option, int max);

// The formatting every message uses for a real: "%g" (1e-09, 100, nan).
std::string number_text(double x);

}  // namespace bcc::cli
