#pragma once
// What a message may quote of its input (issue 17): control characters as \n, \r, \t or \xNN,
// so that a file's newlines cannot forge report lines and its escape sequences never reach the
// terminal raw; and at most `most` bytes of it, the cut said with the whole length.
#include <cstddef>
#include <cstdio>
#include <string>

namespace bcc {

inline std::string echo(const std::string& given, std::size_t most = 48) {
    std::string out;
    const std::size_t n = given.size() < most ? given.size() : most;
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned char c = (unsigned char)given[i];
        if (c == '\n') out += "\\n";
        else if (c == '\r') out += "\\r";
        else if (c == '\t') out += "\\t";
        else if (c < 0x20 || c == 0x7f) {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            out += hex;
        } else out += char(c);
    }
    if (n < given.size()) out += "... (" + std::to_string(given.size()) + " bytes)";
    return out;
}

}  // namespace bcc
