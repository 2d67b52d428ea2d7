#include "numeric_options.h"

#include <bccvol/util/error.h>

#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace bcc::cli {

namespace {

std::string unit_suffix(const std::string& unit) { return unit.empty() ? "" : " (" + unit + ")"; }

// The whole text, as strtod/strtoll see it: leading blanks allowed, nothing after.
bool whole(const std::string& s, const char* end) {
    if (s.empty() || std::isspace((unsigned char)s[0])) return false;
    return end != s.c_str() && *end == '\0';
}

std::string range_words(double lo, Bound lk, double hi, Bound hk) {
    std::string w;
    if (lk != Bound::None) w += std::string(lk == Bound::Open ? "> " : ">= ") + number_text(lo);
    if (hk != Bound::None) w += (w.empty() ? "" : " and ") + std::string(hk == Bound::Open ? "< " : "<= ") + number_text(hi);
    return w;
}

std::string range_interval(double lo, Bound lk, double hi, Bound hk) {
    const std::string l = lk == Bound::None ? "(-inf" : (lk == Bound::Open ? "(" : "[") + number_text(lo);
    const std::string h = hk == Bound::None ? "inf)" : number_text(hi) + (hk == Bound::Open ? ")" : "]");
    return l + "," + h;
}

}  // namespace

std::string number_text(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
}

CLI::Validator real_in(double lo, Bound lk, double hi, Bound hk, const std::string& unit) {
    const std::string expected =
        "expected a finite number" + (lk == Bound::None && hk == Bound::None ? "" : " " + range_words(lo, lk, hi, hk)) +
        unit_suffix(unit);
    auto check = [=](const std::string& s) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(s.c_str(), &end);
        // Overflow gives HUGE_VAL (not finite); underflow (1e-400) a tiny value, judged by the range.
        const bool ok = whole(s, end) && std::isfinite(v) &&
                        !(lk == Bound::Closed && !(v >= lo)) && !(lk == Bound::Open && !(v > lo)) &&
                        !(hk == Bound::Closed && !(v <= hi)) && !(hk == Bound::Open && !(v < hi));
        return ok ? std::string() : expected + ", given '" + s + "'";
    };
    const std::string desc = lk == Bound::None && hk == Bound::None ? "finite" : range_interval(lo, lk, hi, hk);
    return CLI::Validator(check, desc);
}

CLI::Validator finite_real(const std::string& unit) { return real_in(0, Bound::None, 0, Bound::None, unit); }

CLI::Validator integer_in(long long lo, long long hi, const std::string& unit) {
    const std::string expected =
        "expected an integer " + std::to_string(lo) + ".." + std::to_string(hi) + unit_suffix(unit);
    auto check = [=](const std::string& s) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(s.c_str(), &end, 10);
        const bool ok = whole(s, end) && errno != ERANGE && v >= lo && v <= hi;
        return ok ? std::string() : expected + ", given '" + s + "'";
    };
    return CLI::Validator(check, std::to_string(lo) + ".." + std::to_string(hi));
}

CLI::Validator unsigned_in(std::uint64_t lo, std::uint64_t hi, const std::string& unit) {
    const std::string hi_text = hi == UINT64_MAX ? "2^64-1" : std::to_string(hi);
    const std::string expected = "expected an integer " + std::to_string(lo) + ".." + hi_text + unit_suffix(unit);
    auto check = [=](const std::string& s) -> std::string {
        char* end = nullptr;
        errno = 0;
        // strtoull takes "-1" as 2^64-1: a sign is refused before it can wrap.
        const bool digits = !s.empty() && std::isdigit((unsigned char)s[0]);
        const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
        const bool ok = digits && whole(s, end) && errno != ERANGE && v >= lo && v <= hi;
        return ok ? std::string() : expected + ", given '" + s + "'";
    };
    return CLI::Validator(check, std::to_string(lo) + ".." + hi_text);
}

std::pair<int, int> parse_image_size(const std::string& s, const char* option, int max) {
    auto refuse = [&]() -> std::pair<int, int> {
        throw UsageError(std::string(option) + ": expected WxH (or N) with 1 <= W, H <= " + std::to_string(max) +
                         ", given '" + s + "'");
    };
    auto side = [&](const std::string& t) -> long long {
        if (t.empty() || !std::isdigit((unsigned char)t[0])) return -1;
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(t.c_str(), &end, 10);
        return (*end != '\0' || errno == ERANGE) ? -1 : v;
    };
    const std::size_t x = s.find_first_of("xX");
    const long long w = side(s.substr(0, x)), h = x == std::string::npos ? w : side(s.substr(x + 1));
    if (w < 1 || h < 1 || w > max || h > max) return refuse();
    return {int(w), int(h)};
}

}  // namespace bcc::cli
