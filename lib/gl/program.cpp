#include <bccvol/gl/program.h>
#include <bccvol/util/error.h>

#include <vector>

namespace bcc {

namespace {

// A shader's or a program's info log: the two differ only in the two GL calls.
template <class GetLength, class GetLog>
std::string info_log(GLuint object, GetLength get_length, GetLog get_log) {
    GLint n = 0;
    get_length(object, GL_INFO_LOG_LENGTH, &n);
    std::string s(std::size_t(n > 0 ? n : 1), '\0');
    get_log(object, GLsizei(s.size()), nullptr, s.data());
    s.resize(s.find('\0'));
    return s;
}

std::string shader_log(GLuint shader) { return info_log(shader, glGetShaderiv, glGetShaderInfoLog); }

std::string program_log(GLuint program) { return info_log(program, glGetProgramiv, glGetProgramInfoLog); }

std::string names(const ShaderLibrary& lib, const ShaderFiles& files) {
    std::string s;
    for (const std::string& f : files) s += (s.empty() ? "" : " + ") + lib.display_name(f);
    return s;
}

GlShader compile(const ShaderLibrary& lib, const std::string& preamble, GLenum type, const ShaderFiles& files) {
    const ShaderSource src = assemble_shader(lib, preamble, files);
    std::vector<const char*> strings;
    for (const std::string& p : src.pieces) strings.push_back(p.c_str());
    GlShader s(glCreateShader(type));
    glShaderSource(s.id(), GLsizei(strings.size()), strings.data(), nullptr);
    glCompileShader(s.id());
    GLint ok = 0;
    glGetShaderiv(s.id(), GL_COMPILE_STATUS, &ok);
    if (!ok)
        throw Error("GLSL compile error in " + names(lib, files) + ":\n" + map_shader_log(src, shader_log(s.id())));
    return s;
}

}  // namespace

GlProgram build_program(const ShaderLibrary& lib, const std::string& defines, const ShaderFiles& vertex,
                        const ShaderFiles& fragment) {
    const std::string preamble = kGlslVersion + defines;
    const GlShader vs = compile(lib, preamble, GL_VERTEX_SHADER, vertex);
    const GlShader fs = compile(lib, preamble, GL_FRAGMENT_SHADER, fragment);
    GlProgram p(glCreateProgram());
    glAttachShader(p.id(), vs.id());
    glAttachShader(p.id(), fs.id());
    glLinkProgram(p.id());
    GLint ok = 0;
    glGetProgramiv(p.id(), GL_LINK_STATUS, &ok);
    if (!ok)
        throw Error("GLSL link error in " + names(lib, vertex) + " with " + names(lib, fragment) + ":\n" +
                    program_log(p.id()));
    glDetachShader(p.id(), vs.id());
    glDetachShader(p.id(), fs.id());
    return p;
}

GLint uniform_location(const GlProgram& p, const char* name) {
    const GLint loc = glGetUniformLocation(p.id(), name);
    if (loc < 0) throw Error(std::string("GLSL program has no uniform '") + name + "'");
    return loc;
}

}  // namespace bcc
