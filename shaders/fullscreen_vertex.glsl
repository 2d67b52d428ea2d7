// One triangle over the whole viewport, from the vertex id alone (no vertex buffers).
void main() {
    vec2 c = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(2.0 * c - 1.0, 0.0, 1.0);
}
