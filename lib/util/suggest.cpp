#include "suggest.h"

#include <algorithm>
#include <climits>

namespace bcc {

int edit_distance(const std::string& a, const std::string& b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = int(i);
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = int(j);
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::vector<std::string> closest_names(const std::string& given, const std::vector<std::string>& names) {
    if (given.empty()) return {};
    const int limit = std::clamp(int(given.size()) / 3, 1, 3);
    auto affix = [&](const std::string& n) {
        return given.size() >= 3 && n.size() > given.size() &&
               (n.compare(n.size() - given.size(), given.size(), given) == 0 || n.compare(0, given.size(), given) == 0);
    };
    int best = INT_MAX;
    std::vector<std::string> out;
    for (const std::string& n : names) {
        if (n == given) continue;
        // An affix counts as one edit: as close as a typo, never closer.
        const int d = affix(n) ? 1 : edit_distance(given, n);
        if (d > limit || d > best) continue;
        if (d < best) out.clear(), best = d;
        if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    }
    return out;
}

std::string did_you_mean(const std::string& given, const std::vector<std::string>& names) {
    const std::vector<std::string> c = closest_names(given, names);
    if (c.empty()) return "";
    std::string s = ": did you mean ";
    for (std::size_t i = 0; i < c.size(); ++i)
        s += (i == 0 ? "" : i + 1 == c.size() ? " or " : ", ") + ("'" + c[i] + "'");
    return s + "?";
}

}  // namespace bcc
