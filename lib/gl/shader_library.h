#pragma once
// The GLSL files of shaders/, embedded in the binary at build time (docs/DESIGN.md §render); a
// directory (--shader-dir) replaces them, so shaders can be edited without a rebuild.
#include <string>
#include <vector>

namespace bcc {

class ShaderLibrary {
public:
    explicit ShaderLibrary(std::string dir = "");  // "": the embedded copies
    // The text of a file; Error naming it and where it was looked for when absent.
    std::string text(const std::string& name) const;
    // What messages call a file: "shaders/NAME" when embedded, "DIR/NAME" otherwise.
    std::string display_name(const std::string& name) const;
    static std::vector<std::string> embedded_names();

private:
    std::string dir_;
};

// One stage's source: the preamble, then files in order with their `#include "name"` lines
// expanded (each file once in the stage). Every piece is its own source string and starts with a #line giving
// it the number of its file, so compiler messages map back to file and line.
struct ShaderSource {
    std::vector<std::string> pieces;  // for glShaderSource
    std::vector<std::string> files;   // display name by source number; 0 is the preamble
};
ShaderSource assemble_shader(const ShaderLibrary& lib, const std::string& preamble,
                             const std::vector<std::string>& files);

// Compiler messages with "FILE:LINE: " in place of the source number and line, in the
// forms Mesa ("N:L(C): "), NVIDIA ("N(L) : ") and AMD ("ERROR: N:L: ") print.
std::string map_shader_log(const ShaderSource& s, const std::string& log);

}  // namespace bcc
