#pragma once
// A volume in R32F 3D textures, laid out as the paper stores each kernel's data (§4.1):
// CC in one texture; BCC for the box splines (and nearest) with NN fetches in one
// interleaved texture (Fig. 6); BCC in two CC textures, one per coset, for the kernels
// built per coset (B-splines, cosine-weighted, DC) and for every LIN fetch, where a linear
// fetch must blend samples of one coset only. NEAREST filtering for NN fetches, LINEAR for
// LIN, CLAMP_TO_EDGE.
#include <bccvol/gl/kernel_variant.h>
#include <bccvol/gl/objects.h>
#include <bccvol/lattice/volume.h>

#include <array>
#include <vector>

namespace bcc {

enum class TextureLayout { Cc, BccCosets, BccInterleaved };
// By lattice, family and fetch mode: the layout the kernel's shader reads in that mode.
TextureLayout texture_layout(const Kernel& k, Fetch fetch);

// One R32F 3D texture, CLAMP_TO_EDGE, NEAREST for NN and LINEAR for LIN; Error where a side
// exceeds GL_MAX_3D_TEXTURE_SIZE. The volume's textures and the ray caster's brick grid.
GlTexture r32f_texture_3d(const std::array<int, 3>& n, const float* data, Fetch fetch);

class VolumeTextures {
public:
    VolumeTextures(const Volume& v, TextureLayout layout, Fetch fetch);
    // Binds the textures to units first_unit, first_unit+1 and sets the program's sampler
    // uniforms (shaders/storage_*.glsl) and u_pad.
    void bind(const GlProgram& p, int first_unit) const;

private:
    TextureLayout layout_;
    int pad_;
    std::vector<GlTexture> textures_;
};

}  // namespace bcc
