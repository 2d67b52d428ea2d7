#include <bccvol/io/holds_keys.h>
#include <bccvol/util/error.h>

#include <cstdio>
#include <cstdlib>

namespace bcc {

namespace {

const char* const kCoefficients = "bccvol:coefficients";
const char* const kMethod = "bccvol:prefilter_method";
const char* const kPrecision = "bccvol:prefilter_precision";
const char* const kEpsilon = "bccvol:epsilon";
const char* const kLambda = "bccvol:lambda";
const char* const kBoundary = "bccvol:boundary";
const char* const kMinG = "bccvol:min_G";
const char* const kMaxG = "bccvol:max_G";
const char* const kCondition = "bccvol:condition";
const char* const kNoiseGain = "bccvol:noise_gain";
const char* const kResidual = "bccvol:least_squares_residual";
const char* const kIterations = "bccvol:least_squares_iterations";
const char* const kQuasiPrefix = "quasi:";
const char* const kFft = "fft";
const char* const kLeastSquares = "least-squares";

const char* const kFftKeys[] = {kPrecision, kEpsilon, kLambda, kBoundary, kMinG, kMaxG, kCondition};

// The text each key has always had (docs/formats.md): %.17g for the options given, %.6g
// for statistics, so a file written before the type existed reads back to the same text.
void put_number(std::map<std::string, std::string>& m, const char* key, const Recorded& x, const char* fmt) {
    if (!x) return;
    char b[40];
    std::snprintf(b, sizeof b, fmt, *x);
    m[key] = b;
}

void put_text(std::map<std::string, std::string>& m, const char* key, const std::string& s) {
    if (!s.empty()) m[key] = s;
}

template <class E>
void put_name(std::map<std::string, std::string>& m, const char* key, const std::optional<E>& e) {
    if (e) m[key] = to_string(*e);
}

struct KeyWriter {
    std::map<std::string, std::string>& m;
    void operator()(const UnknownMethod& u) const { put_text(m, kMethod, u.name); }
    void operator()(const FftPrefilter& f) const {
        m[kMethod] = kFft;
        put_name(m, kPrecision, f.precision);
        put_number(m, kEpsilon, f.epsilon, "%.17g");
        put_number(m, kLambda, f.lambda, "%.17g");
        put_name(m, kBoundary, f.boundary);
        put_number(m, kMinG, f.min_g, "%.6g");
        put_number(m, kMaxG, f.max_g, "%.6g");
        put_number(m, kCondition, f.condition, "%.6g");
        put_number(m, kNoiseGain, f.noise_gain, "%.6g");
    }
    void operator()(const QuasiPrefilter& q) const {
        m[kMethod] = kQuasiPrefix + q.filter;
        put_number(m, kNoiseGain, q.noise_gain, "%.6g");
    }
    void operator()(const LeastSquaresFit& l) const {
        m[kMethod] = kLeastSquares;
        put_number(m, kResidual, l.residual, "%g");
        put_number(m, kIterations, l.iterations, "%.0f");
    }
};

// Takes `key` out of the map: its text, or "" when absent.
std::string take(std::map<std::string, std::string>& m, const char* key) {
    auto it = m.find(key);
    if (it == m.end()) return "";
    std::string s = std::move(it->second);
    m.erase(it);
    return s;
}

Recorded take_number(std::map<std::string, std::string>& m, const char* key) {
    const std::string s = take(m, key);
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size())
        throw Error(std::string(key) + ": expected a number, found '" + s.substr(0, 40) + "'");
    return x;
}

// A name the option parser knows ("single", "reflect"); another is a damaged file, not a
// user's typo: an Error naming the key.
template <class E>
std::optional<E> take_name(std::map<std::string, std::string>& m, const char* key, E (*parse)(const std::string&)) {
    const std::string s = take(m, key);
    if (s.empty()) return std::nullopt;
    try {
        return parse(s);
    } catch (const UsageError& e) {
        throw Error(std::string(key) + ": " + e.what());
    }
}

FftPrefilter take_fft(std::map<std::string, std::string>& m) {
    FftPrefilter f;
    f.precision = take_name(m, kPrecision, parse_precision);
    f.epsilon = take_number(m, kEpsilon);
    f.lambda = take_number(m, kLambda);
    f.boundary = take_name(m, kBoundary, parse_boundary);
    f.min_g = take_number(m, kMinG);
    f.max_g = take_number(m, kMaxG);
    f.condition = take_number(m, kCondition);
    f.noise_gain = take_number(m, kNoiseGain);
    return f;
}

bool has_fft_keys(const std::map<std::string, std::string>& m) {
    for (const char* k : kFftKeys)
        if (m.count(k)) return true;
    return false;
}

void drop_method_keys(std::map<std::string, std::string>& m) {
    for (const char* k : kFftKeys) m.erase(k);
    for (const char* k : {kMethod, kNoiseGain, kResidual, kIterations}) m.erase(k);
}

}  // namespace

void put_holds_keys(const Holds& h, std::map<std::string, std::string>& meta) {
    drop_method_keys(meta);  // a key in meta is nobody's state: the type's are written
    meta[kCoefficients] = h.name();
    if (!h.is_samples()) std::visit(KeyWriter{meta}, h.method);
}

std::map<std::string, std::string> holds_keys(const Holds& h) {
    std::map<std::string, std::string> m;
    put_holds_keys(h, m);
    return m;
}

Holds take_holds_keys(std::map<std::string, std::string>& m) {
    const std::string kernel = take(m, kCoefficients);
    if (kernel.empty() || kernel == "samples") {
        drop_method_keys(m);
        return Holds::samples();
    }
    const std::string method = take(m, kMethod);
    Holds h = Holds::coefficients(kernel, UnknownMethod{method});
    if (method == kFft || (method.empty() && has_fft_keys(m))) {
        h.method = take_fft(m);
    } else if (method.rfind(kQuasiPrefix, 0) == 0) {
        h.method = QuasiPrefilter{method.substr(std::string(kQuasiPrefix).size()), take_number(m, kNoiseGain)};
    } else if (method == kLeastSquares) {
        LeastSquaresFit l;
        l.residual = take_number(m, kResidual);
        l.iterations = take_number(m, kIterations);
        h.method = l;
    }
    drop_method_keys(m);  // what the method found does not describe
    return h;
}

}  // namespace bcc
