#pragma once
// What a command reports, filled once and written either as text or as one JSON object.
// Each value is added once under its JSON key; the text is a list of line templates that
// refer to the values by key ("{key}", or "{key:%.6f}" with a printf conversion), so the
// two outputs cannot drift apart. Values that only the text shows are added with text().
#include <string>
#include <variant>
#include <vector>

namespace bcc::cli {

class Report {
public:
    using Value = std::variant<std::string, double, long long, unsigned long long, bool>;

    // JSON and text.
    Report& add(const std::string& key, const std::string& v) { return put(key, v, true); }
    Report& add(const std::string& key, const char* v) { return put(key, std::string(v), true); }
    Report& add(const std::string& key, double v) { return put(key, v, true); }
    Report& add(const std::string& key, int v) { return put(key, (long long)v, true); }
    Report& add(const std::string& key, long long v) { return put(key, v, true); }
    Report& add(const std::string& key, unsigned long long v) { return put(key, v, true); }
    Report& add(const std::string& key, unsigned long v) { return put(key, (unsigned long long)v, true); }
    Report& add(const std::string& key, bool v) { return put(key, v, true); }
    // Text only (a JSON reader gets it from other keys, or does not need it).
    template <class T>
    Report& text(const std::string& key, const T& v) {
        add(key, v);
        fields_.back().json = false;
        return *this;
    }
    // A JSON array of objects under `key`; in the text, each element's lines at this point.
    Report& list(const std::string& key, std::vector<Report> items);

    // A text line: "{key}" is replaced by the value, "{key:%-28s}" formats it with that
    // printf conversion (integers take d/u/x, numbers f/g/e, anything s); "{{" is "{".
    Report& line(const std::string& tmpl);
    // A text line taken as it is (no templates): messages, logs.
    Report& literal(const std::string& text);

    std::string json() const;  // one line, keys in the order added
    std::string text() const;  // every line, each ending in '\n'

private:
    struct Field {
        std::string key;
        Value value;
        bool json;
        int list = -1;  // index into lists_ for a list field
    };
    struct Line {
        enum Kind { Template, Literal, List } kind;
        std::string text;  // the template, the literal, or the list's key
    };
    Report& put(const std::string& key, Value v, bool json);
    const Field& field(const std::string& key) const;
    std::string expand(const std::string& tmpl) const;

    std::vector<Field> fields_;
    std::vector<std::vector<Report>> lists_;
    std::vector<Line> lines_;
};

// printf into a std::string, for literal lines.
std::string printf_string(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// stdout: r.json() and a newline with `json`, else r.text().
void print(const Report& r, bool json);

}  // namespace bcc::cli
