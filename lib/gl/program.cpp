#include <gl/program.h>
#include <util/error.h>

#include <vector>

namespace bcc {

namespace {

std::string shader_log(GLuint shader) {
    GLint n = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &n);
    std::string s(std::size_t(n > 0 ? n : 1), '\0');
    glGetShaderInfoLog(shader, GLsizei(s.size()), nullptr, s.data());
    s.resize(s.find('\0'));
    return s;
}

std::string program_log(GLuint program) {
    GLint n = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &n);
    std::string s(std::size_t(n > 0 ? n : 1), '\0');
    glGetProgramInfoLog(program, GLsizei(s.size()), nullptr, s.data());
    s.resize(s.find('\0'));
    return s;
}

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
