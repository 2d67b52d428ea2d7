#include "report.h"

#include <bccvol/util/json.h>

#include <cstdarg>
#include <cstdio>
#include <stdexcept>

namespace bcc::cli {

namespace {

// A report's template is the program's own text: a bad one is a bug, not a user error.
[[noreturn]] void bad_template(const std::string& what) { throw std::logic_error("report template: " + what); }

template <class... T>
std::string format_one(const std::string& spec, T... v) {
    const int n = std::snprintf(nullptr, 0, spec.c_str(), v...);
    std::string s(std::size_t(n > 0 ? n : 0), '\0');
    std::snprintf(&s[0], s.size() + 1, spec.c_str(), v...);
    return s;
}

// spec: "" (the natural form) or one printf conversion such as "%-28s", "%.6f", "%9llu".
std::string format(const Report::Value& v, const std::string& spec) {
    const char conv = spec.empty() ? 0 : spec.back();
    const bool as_int = conv == 'd' || conv == 'u' || conv == 'x', as_real = conv == 'f' || conv == 'g' || conv == 'e';
    if (!spec.empty() && (spec[0] != '%' || !(as_int || as_real || conv == 's'))) bad_template("conversion '" + spec + "'");
    const std::string len = spec.substr(0, spec.size() - (conv ? 1 : 0));  // "%-9" of "%-9d"
    if (const auto* s = std::get_if<std::string>(&v)) {
        if (conv && conv != 's') bad_template("'" + spec + "' for a string");
        return conv ? format_one(spec, s->c_str()) : *s;
    }
    if (const auto* b = std::get_if<bool>(&v)) {
        if (conv && conv != 's') bad_template("'" + spec + "' for a bool");
        return format_one(conv ? spec : "%s", *b ? "true" : "false");
    }
    if (const auto* d = std::get_if<double>(&v)) {
        if (as_int) bad_template("'" + spec + "' for a real number");
        if (conv == 's') return format_one(spec, format_one("%g", *d).c_str());
        return format_one(conv ? spec : "%g", *d);
    }
    const bool is_signed = std::holds_alternative<long long>(v);
    const long long i = is_signed ? std::get<long long>(v) : 0;
    const unsigned long long u = is_signed ? 0 : std::get<unsigned long long>(v);
    if (as_real) return format_one(spec, is_signed ? double(i) : double(u));
    const std::string natural = is_signed ? std::to_string(i) : std::to_string(u);
    if (!conv) return natural;
    if (conv == 's') return format_one(spec, natural.c_str());
    return is_signed ? format_one(len + "ll" + conv, i) : format_one(len + "ll" + conv, u);
}

}  // namespace

// A key may come twice (info lists a file's own metadata keys): JSON gets both, as
// before, and a template the first.
Report& Report::put(const std::string& key, Value v, bool json) {
    fields_.push_back({key, std::move(v), json});
    return *this;
}

Report& Report::list(const std::string& key, std::vector<Report> items) {
    put(key, std::string(), true);
    fields_.back().list = int(lists_.size());
    lists_.push_back(std::move(items));
    lines_.push_back({Line::List, key});
    return *this;
}

Report& Report::line(const std::string& tmpl) {
    lines_.push_back({Line::Template, tmpl});
    return *this;
}

Report& Report::literal(const std::string& text) {
    lines_.push_back({Line::Literal, text});
    return *this;
}

const Report::Field& Report::field(const std::string& key) const {
    for (const Field& f : fields_)
        if (f.key == key) return f;
    bad_template("no value '" + key + "'");
}

std::string Report::expand(const std::string& tmpl) const {
    std::string out;
    for (std::size_t i = 0; i < tmpl.size(); ++i) {
        if (tmpl[i] != '{') {
            out += tmpl[i];
            continue;
        }
        if (i + 1 < tmpl.size() && tmpl[i + 1] == '{') {
            out += '{';
            ++i;
            continue;
        }
        const std::size_t end = tmpl.find('}', i);
        if (end == std::string::npos) bad_template("unclosed '{' in '" + tmpl + "'");
        const std::string ref = tmpl.substr(i + 1, end - i - 1);
        const std::size_t colon = ref.find(':');
        const Field& f = field(ref.substr(0, colon));
        out += format(f.value, colon == std::string::npos ? "" : ref.substr(colon + 1));
        i = end;
    }
    return out;
}

std::string Report::json() const {
    JsonObject o;
    for (const Field& f : fields_) {
        if (!f.json) continue;
        if (f.list >= 0) {
            std::string a = "[";
            for (std::size_t j = 0; j < lists_[f.list].size(); ++j) a += (j ? ", " : "") + lists_[f.list][j].json();
            o.raw(f.key, a + "]");
            continue;
        }
        std::visit([&](const auto& v) { o.add(f.key, v); }, f.value);
    }
    return o.str();
}

std::string Report::text() const {
    std::string s;
    for (const Line& l : lines_) {
        if (l.kind == Line::List) {
            for (const Report& r : lists_[field(l.text).list]) s += r.text();
            continue;
        }
        s += (l.kind == Line::Literal ? l.text : expand(l.text)) + "\n";
    }
    return s;
}

std::string printf_string(const char* fmt, ...) {
    va_list ap, ap2;
    va_start(ap, fmt);
    va_copy(ap2, ap);
    const int n = std::vsnprintf(nullptr, 0, fmt, ap);
    va_end(ap);
    std::string s(std::size_t(n > 0 ? n : 0), '\0');
    std::vsnprintf(&s[0], s.size() + 1, fmt, ap2);
    va_end(ap2);
    return s;
}

void print(const Report& r, bool json) {
    const std::string s = json ? r.json() + "\n" : r.text();
    std::fwrite(s.data(), 1, s.size(), stdout);
}

}  // namespace bcc::cli
