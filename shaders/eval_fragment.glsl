// bccvol eval: one reconstruction per pixel. Pixel (x, y) holds the point whose lattice
// coordinates are texel (x, y) of u_points (the target's size). RECONSTRUCT names the
// kernel's function (a preamble #define), whose file comes before this one.
uniform sampler2D u_points;

out float o_value;

void main() {
    o_value = RECONSTRUCT(texelFetch(u_points, ivec2(gl_FragCoord.xy), 0).xyz);
}
