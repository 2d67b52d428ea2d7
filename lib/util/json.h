#pragma once
// Minimal JSON output for --json: one flat object, keys in insertion order.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace bcc {

class JsonObject {
public:
    JsonObject& add(const std::string& k, const std::string& v) { return raw(k, quote(v)); }
    JsonObject& add(const std::string& k, const char* v) { return raw(k, quote(v)); }
    JsonObject& add(const std::string& k, bool v) { return raw(k, v ? "true" : "false"); }
    JsonObject& add(const std::string& k, double v) {
        if (!std::isfinite(v)) return raw(k, "null");
        char b[64];
        std::snprintf(b, sizeof b, "%.17g", v);
        return raw(k, b);
    }
    JsonObject& add(const std::string& k, long long v) { return raw(k, std::to_string(v)); }
    JsonObject& add(const std::string& k, unsigned long long v) { return raw(k, std::to_string(v)); }
    JsonObject& add(const std::string& k, int v) { return raw(k, std::to_string(v)); }
    JsonObject& raw(const std::string& k, const std::string& json) {
        items_.emplace_back(k, json);
        return *this;
    }
    std::string str() const {
        std::string s = "{";
        for (std::size_t i = 0; i < items_.size(); ++i)
            s += (i ? ", " : "") + quote(items_[i].first) + ": " + items_[i].second;
        return s + "}";
    }
    // Valid JSON for any bytes: '"', '\\' and control characters escaped, well-formed UTF-8
    // kept, and every byte that does not start a well-formed UTF-8 sequence (a stray
    // continuation byte, an overlong form, a surrogate, beyond U+10FFFF, a cut sequence)
    // replaced by the escape for U+FFFD, so that a file's metadata in Latin-1 cannot make --json unparsable.
    static std::string quote(const std::string& v) {
        std::string s = "\"";
        const std::size_t n = v.size();
        for (std::size_t i = 0; i < n;) {
            const unsigned char c = (unsigned char)v[i];
            if (c == '"' || c == '\\') {
                s += '\\';
                s += char(c);
                ++i;
            } else if (c < 0x20 || c == 0x7f) {
                char b[8];
                std::snprintf(b, sizeof b, "\\u%04x", unsigned(c));
                s += b;
                ++i;
            } else if (c < 0x80) {
                s += char(c);
                ++i;
            } else {
                const std::size_t len = utf8_length(v, i);
                if (len) s.append(v, i, len);
                else s += "\\ufffd";
                i += len ? len : 1;
            }
        }
        return s + "\"";
    }

    // The length of the well-formed UTF-8 sequence of 2 to 4 bytes at v[i], 0 if there is none
    // (the Unicode standard's table 3-7).
    static std::size_t utf8_length(const std::string& v, std::size_t i) {
        const unsigned char c = (unsigned char)v[i];
        std::size_t len;
        unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
        if (c >= 0xC2 && c <= 0xDF) len = 2;
        else if (c >= 0xE0 && c <= 0xEF) {
            len = 3;
            if (c == 0xE0) lo = 0xA0;       // overlong
            else if (c == 0xED) hi = 0x9F;  // surrogates
        } else if (c >= 0xF0 && c <= 0xF4) {
            len = 4;
            if (c == 0xF0) lo = 0x90;       // overlong
            else if (c == 0xF4) hi = 0x8F;  // beyond U+10FFFF
        } else {
            return 0;
        }
        if (i + len > v.size()) return 0;
        for (std::size_t k = 1; k < len; ++k) {
            const unsigned char b = (unsigned char)v[i + k];
            if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return 0;
        }
        return len;
    }

private:
    std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace bcc
