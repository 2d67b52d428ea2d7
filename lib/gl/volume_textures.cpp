#include <bccvol/gl/program.h>
#include <bccvol/gl/volume_textures.h>
#include <bccvol/util/error.h>

#include <algorithm>
#include <array>
#include <cstring>

namespace bcc {

TextureLayout texture_layout(const Kernel& k, Fetch fetch) {
    if (k.lattice == LatticeKind::CC) return TextureLayout::Cc;
    if (fetch == Fetch::LIN) return TextureLayout::BccCosets;
    const bool whole_lattice = k.family == Family::BoxSpline || k.family == Family::Nearest;
    return whole_lattice ? TextureLayout::BccInterleaved : TextureLayout::BccCosets;
}

GlTexture r32f_texture_3d(const std::array<int, 3>& n, const float* data, Fetch fetch) {
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max_size);
    if (*std::max_element(n.begin(), n.end()) > max_size)
        throw Error("volume texture " + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" + std::to_string(n[2]) +
                    ": this GL allows at most " + std::to_string(max_size) + " texels per side");
    GlTexture t = make_texture();
    glBindTexture(GL_TEXTURE_3D, t.id());
    const GLint filter = fetch == Fetch::LIN ? GL_LINEAR : GL_NEAREST;
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_EDGE);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_R32F, n[0], n[1], n[2], 0, GL_RED, GL_FLOAT, data);
    check_gl("uploading a volume texture");
    return t;
}

VolumeTextures::VolumeTextures(const Volume& v, TextureLayout layout, Fetch fetch)
    : layout_(layout), pad_(v.spec.pad) {
    const std::array<int, 3> n = v.spec.stored_dims();
    if (layout != TextureLayout::BccInterleaved) {
        for (int c = 0; c < v.spec.coset_count(); ++c) textures_.push_back(r32f_texture_3d(n, v.coset[c].data(), fetch));
        return;
    }
    // Fig. 6: slice 2k of the texture is slice k of the primary coset, 2k+1 the secondary's.
    const std::size_t slice = std::size_t(n[0]) * n[1];
    std::vector<float> interleaved(slice * n[2] * 2);
    for (int k = 0; k < n[2]; ++k)
        for (int c = 0; c < 2; ++c)
            std::memcpy(&interleaved[(2 * std::size_t(k) + c) * slice], &v.coset[c][k * slice], slice * sizeof(float));
    textures_.push_back(r32f_texture_3d({n[0], n[1], 2 * n[2]}, interleaved.data(), fetch));
}

void VolumeTextures::bind(const GlProgram& p, int first_unit) const {
    std::vector<const char*> samplers;
    switch (layout_) {
        case TextureLayout::Cc: samplers = {"u_volume"}; break;
        case TextureLayout::BccCosets: samplers = {"u_coset0", "u_coset1"}; break;
        case TextureLayout::BccInterleaved: samplers = {"u_bcc"}; break;
    }
    glUseProgram(p.id());
    for (std::size_t i = 0; i < textures_.size(); ++i) {
        glActiveTexture(GLenum(GL_TEXTURE0 + first_unit + int(i)));
        glBindTexture(GL_TEXTURE_3D, textures_[i].id());
        glUniform1i(uniform_location(p, samplers[i]), first_unit + int(i));
    }
    glUniform1i(uniform_location(p, "u_pad"), pad_);
    check_gl("binding the volume textures");
}

}  // namespace bcc
