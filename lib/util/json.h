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
    static std::string quote(const std::string& v) {
        std::string s = "\"";
        for (char c : v) {
            if (c == '"' || c == '\\') {
                s += '\\';
                s += c;
            } else if ((unsigned char)c < 0x20) {
                char b[8];
                std::snprintf(b, sizeof b, "\\u%04x", c);
                s += b;
            } else {
                s += c;
            }
        }
        return s + "\"";
    }

private:
    std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace bcc
