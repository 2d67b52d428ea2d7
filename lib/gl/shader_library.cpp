#include <bccvol/gl/embedded_shaders.h>
#include <bccvol/gl/shader_library.h>
#include <bccvol/io/input_file.h>
#include <bccvol/util/error.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace bcc {

ShaderLibrary::ShaderLibrary(std::string dir) : dir_(std::move(dir)) {}

std::string ShaderLibrary::text(const std::string& name) const {
    if (!dir_.empty()) {
        // The checked open (issue 17): a FIFO or a link to /dev/zero among the shaders is one
        // line at once, not a hang or an endless read.
        try {
            return read_small_file(dir_ + "/" + name, 1 << 20, "a GLSL shader");
        } catch (const Error& e) {
            throw Error(std::string(e.what()) + " (--shader-dir " + dir_ + ")");
        }
    }
    for (std::size_t i = 0; i < kEmbeddedShaderCount; ++i)
        if (name == kEmbeddedShaders[i].name) return kEmbeddedShaders[i].text;
    throw Error("shader '" + name + "' is not among the embedded shaders/*.glsl");
}

std::string ShaderLibrary::display_name(const std::string& name) const {
    return (dir_.empty() ? std::string("shaders") : dir_) + "/" + name;
}

std::vector<std::string> ShaderLibrary::embedded_names() {
    std::vector<std::string> v;
    for (std::size_t i = 0; i < kEmbeddedShaderCount; ++i) v.push_back(kEmbeddedShaders[i].name);
    return v;
}

namespace {

struct Assembler {
    const ShaderLibrary& lib;
    ShaderSource out;
    std::set<std::string> seen;  // also what ends include cycles

    void piece(int number, int line, const std::string& text) {
        if (text.empty()) return;
        out.pieces.push_back("#line " + std::to_string(line) + " " + std::to_string(number) + "\n" + text);
    }

    // from: "FILE:LINE" of the #include that names this file, "" for the stage's own files.
    void add(const std::string& name, const std::string& from) {
        if (seen.count(name)) return;
        seen.insert(name);
        std::string text;
        try {
            text = lib.text(name);
        } catch (const Error& e) {
            if (from.empty()) throw;
            throw Error(std::string(e.what()) + ", included from " + from);
        }
        const int number = int(out.files.size());
        out.files.push_back(lib.display_name(name));
        static const std::regex include(R"re(^\s*#\s*include\s+"([^"]+)"\s*$)re");
        std::istringstream in(text);
        std::string line, chunk;
        int lineno = 0, chunk_start = 1;
        while (std::getline(in, line)) {
            ++lineno;
            std::smatch m;
            if (std::regex_match(line, m, include)) {
                piece(number, chunk_start, chunk);
                chunk.clear();
                // The directive's line stays as a blank one, so the numbering after it holds.
                chunk_start = lineno;
                chunk = "\n";
                add(m[1].str(), lib.display_name(name) + ":" + std::to_string(lineno));
                continue;
            }
            chunk += line + "\n";
        }
        piece(number, chunk_start, chunk);
    }
};

}  // namespace

ShaderSource assemble_shader(const ShaderLibrary& lib, const std::string& preamble,
                             const std::vector<std::string>& files) {
    Assembler a{lib, {}, {}};
    a.out.pieces.push_back(preamble);
    a.out.files.push_back("(preamble)");
    for (const std::string& f : files) a.add(f, "");
    return a.out;
}

std::string map_shader_log(const ShaderSource& s, const std::string& log) {
    static const std::regex forms[] = {std::regex(R"(^(\d+):(\d+)\(\d+\): (.*)$)"),
                                       std::regex(R"(^(\d+)\((\d+)\) ?: (.*)$)"),
                                       std::regex(R"(^((?:ERROR|WARNING): )(\d+):(\d+): (.*)$)")};
    std::istringstream in(log);
    std::string line, out;
    while (std::getline(in, line)) {
        std::smatch m;
        std::string mapped = line;
        auto file = [&](const std::string& n) {
            const std::size_t i = std::stoul(n);
            return i < s.files.size() ? s.files[i] : "source " + n;
        };
        if (std::regex_match(line, m, forms[0]) || std::regex_match(line, m, forms[1]))
            mapped = file(m[1]) + ":" + m[2].str() + ": " + m[3].str();
        else if (std::regex_match(line, m, forms[2]))
            mapped = file(m[2]) + ":" + m[3].str() + ": " + m[1].str() + m[4].str();
        out += (out.empty() ? "" : "\n") + mapped;
    }
    return out;
}

}  // namespace bcc
