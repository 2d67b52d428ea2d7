#pragma once
// Running the bccvol binary from tests the way a user does, in a temporary folder that
// is removed afterwards; files() lists hidden files too, so a temporary output left
// behind by a failed write is caught.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace bcc::test {

struct Run {
    int code;
    std::string out, err;
};

inline std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct TempDir {
    std::string path;
    TempDir() {
        char t[] = "/tmp/bccvol-test-XXXXXX";
        path = mkdtemp(t);
    }
    ~TempDir() { std::system(("rm -rf '" + path + "'").c_str()); }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::string operator/(const std::string& f) const { return path + "/" + f; }
    bool has(const std::string& f) const { return std::ifstream(*this / f).good(); }
    std::vector<std::string> files() const {
        std::vector<std::string> v;
        if (DIR* d = opendir(path.c_str())) {
            while (dirent* e = readdir(d)) {
                const std::string n = e->d_name;
                if (n != "." && n != "..") v.push_back(n);
            }
            closedir(d);
        }
        std::sort(v.begin(), v.end());
        return v;
    }
};

// env: "NAME=value " prefixes for the command line.
inline Run bccvol(const TempDir& t, const std::string& args, const std::string& env = "") {
    const std::string out = t / ".stdout", err = t / ".stderr";
    const std::string cmd = env + std::string(BCCVOL_BINARY) + " " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
    const int st = std::system(cmd.c_str());
    Run r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out), slurp(err)};
    std::remove(out.c_str());
    std::remove(err.c_str());
    return r;
}

inline int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

// Usage errors of one command: each `before + args + after` exits 2 with one line that
// says "usage error" and the expected text.
struct UsageCase {
    std::string args, expect;
};
inline void check_usage_errors(const TempDir& t, const std::string& before, const std::vector<UsageCase>& cases,
                               const std::string& after) {
    for (const UsageCase& c : cases) {
        INFO(c.args);
        const Run r = bccvol(t, before + c.args + after);
        CHECK(r.code == 2);
        CHECK_THAT(r.err, Catch::Contains("usage error") && Catch::Contains(c.expect));
        CHECK(lines(r.err) == 1);
    }
}

}  // namespace bcc::test
