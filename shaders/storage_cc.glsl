// A CC volume: one texture.
#include "cc_texture.glsl"

uniform sampler3D u_volume;
