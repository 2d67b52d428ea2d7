#include <bccvol/lattice/world_frame.h>
#include <bccvol/util/error.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace bcc {

namespace {

double det(const Mat3& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Mat3 inverted(const Mat3& m) {
    const double d = det(m);
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            // cofactor of (j,i)
            const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            r[i][j] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / d;
        }
    return r;
}

std::string code_text(int c) { return std::to_string(c); }

int parse_code(const std::string& key, const std::string& s) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end || v < 0 || v > 5)
        throw Error("metadata " + key + ": expected a NIfTI xform code 0..5, given '" + s + "'");
    return int(v);
}

const char* const kFrame = "bccvol:frame";
const char* const kSpace = "bccvol:frame_space";
const char* const kSform = "bccvol:nifti_sform_code";
const char* const kQform = "bccvol:nifti_qform_code";

}  // namespace

Vec3 WorldFrame::apply_linear(const Vec3& d) const {
    Vec3 r{};
    for (int i = 0; i < 3; ++i) r[i] = matrix[i][0] * d[0] + matrix[i][1] * d[1] + matrix[i][2] * d[2];
    return r;
}

Vec3 WorldFrame::apply(const Vec3& box) const {
    Vec3 r = apply_linear(box);
    for (int i = 0; i < 3; ++i) r[i] += offset[i];
    return r;
}

Vec3 WorldFrame::inverse(const Vec3& scanner) const {
    const Mat3 inv = inverted(matrix);
    Vec3 d{scanner[0] - offset[0], scanner[1] - offset[1], scanner[2] - offset[2]}, r{};
    for (int i = 0; i < 3; ++i) r[i] = inv[i][0] * d[0] + inv[i][1] * d[1] + inv[i][2] * d[2];
    return r;
}

bool WorldFrame::is_identity() const {
    for (int i = 0; i < 3; ++i) {
        if (offset[i] != 0) return false;
        for (int j = 0; j < 3; ++j)
            if (matrix[i][j] != (i == j ? 1.0 : 0.0)) return false;
    }
    return true;
}

bool WorldFrame::oblique() const {
    for (int c = 0; c < 3; ++c) {
        const double norm = std::sqrt(matrix[0][c] * matrix[0][c] + matrix[1][c] * matrix[1][c] + matrix[2][c] * matrix[2][c]);
        for (int r = 0; r < 3; ++r)
            if (r != c && std::fabs(matrix[r][c]) > 1e-6 * norm) return true;
    }
    return false;
}

Vec3 ras_signs(const std::string& space) {
    if (space == "left-posterior-superior" || space == "LPS") return {-1, -1, 1};
    if (space == "left-anterior-superior" || space == "LAS") return {-1, 1, 1};
    return {1, 1, 1};
}

WorldFrame WorldFrame::to_ras() const {
    WorldFrame r = *this;
    const Vec3 s = ras_signs(space);
    for (int i = 0; i < 3; ++i) {
        r.offset[i] *= s[i];
        for (int j = 0; j < 3; ++j) r.matrix[i][j] *= s[i];
    }
    r.space = "right-anterior-superior";
    return r;
}

WorldFrame WorldFrame::in_space(const std::string& target) const {
    WorldFrame r = to_ras();
    const Vec3 s = ras_signs(target);  // its own inverse
    for (int i = 0; i < 3; ++i) {
        r.offset[i] *= s[i];
        for (int j = 0; j < 3; ++j) r.matrix[i][j] *= s[i];
    }
    r.space = target.empty() ? r.space : target;
    return r;
}

std::string WorldFrame::affine_string() const {
    std::string s;
    char buf[40];
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            std::snprintf(buf, sizeof buf, "%s%.17g", s.empty() ? "" : " ", matrix[i][j]);
            s += buf;
        }
        std::snprintf(buf, sizeof buf, " %.17g", offset[i]);
        s += buf;
    }
    return s;
}

WorldFrame WorldFrame::parse_affine(const std::string& s) {
    std::istringstream in(s);
    std::vector<double> v;
    for (std::string w; in >> w;) {
        char* end = nullptr;
        const double x = std::strtod(w.c_str(), &end);
        if (*end || !std::isfinite(x)) throw Error("frame: expected 12 finite numbers, given '" + s + "'");
        v.push_back(x);
    }
    if (v.size() != 12) throw Error("frame: expected 12 finite numbers, given '" + s + "'");
    WorldFrame f;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) f.matrix[i][j] = v[4 * i + j];
        f.offset[i] = v[4 * i + 3];
    }
    const double d = det(f.matrix);
    if (!std::isfinite(d) || d == 0) throw Error("frame: expected an invertible 3x3 matrix, given '" + s + "'");
    return f;
}

bool WorldFrame::operator==(const WorldFrame& o) const {
    return matrix == o.matrix && offset == o.offset && sform_code == o.sform_code && qform_code == o.qform_code &&
           space == o.space;
}

void put_code_keys(const WorldFrame& f, std::map<std::string, std::string>& meta) {
    if (f.sform_code) meta[kSform] = code_text(f.sform_code);
    if (f.qform_code) meta[kQform] = code_text(f.qform_code);
}

void take_code_keys(std::map<std::string, std::string>& meta, WorldFrame& f) {
    if (auto it = meta.find(kSform); it != meta.end()) {
        f.sform_code = parse_code(kSform, it->second);
        meta.erase(it);
    }
    if (auto it = meta.find(kQform); it != meta.end()) {
        f.qform_code = parse_code(kQform, it->second);
        meta.erase(it);
    }
}

void put_frame_keys(const WorldFrame& f, std::map<std::string, std::string>& meta) {
    if (!f.is_identity()) meta[kFrame] = f.affine_string();
    if (!f.space.empty()) meta[kSpace] = f.space;
    put_code_keys(f, meta);
}

WorldFrame take_frame_keys(std::map<std::string, std::string>& meta) {
    WorldFrame f;
    if (auto it = meta.find(kFrame); it != meta.end()) {
        try {
            f = WorldFrame::parse_affine(it->second);
        } catch (const Error& e) {
            throw Error(std::string("metadata ") + kFrame + ": " + e.what());
        }
        meta.erase(it);
    }
    if (auto it = meta.find(kSpace); it != meta.end()) {
        f.space = it->second;
        meta.erase(it);
    }
    take_code_keys(meta, f);
    return f;
}

IndexMap index_to_scanner(const WorldFrame& f, const LatticeSpec& spec, int c) {
    IndexMap m;
    const Vec3 o = spec.sample_world(c, 0, 0, 0);
    m.origin = f.apply(o);
    for (int a = 0; a < 3; ++a) {
        const int e[3] = {a == 0, a == 1, a == 2};
        const Vec3 p = spec.sample_world(c, e[0], e[1], e[2]);
        const Vec3 col = f.apply_linear({p[0] - o[0], p[1] - o[1], p[2] - o[2]});
        for (int r = 0; r < 3; ++r) m.matrix[r][a] = col[r];
    }
    return m;
}

}  // namespace bcc
