// The 3D view (gui/viewport3d.h): OpenGL 3.3 core, drawn into a framebuffer shown as an ImGui image.
#include "viewport3d.h"

#include "viewport.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <glm/gtc/type_ptr.hpp>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace aq::gui {

namespace {

// Shaded surfaces: per-vertex normal and colour, a key light above and to the side, a little
// from the eye and a highlight; two-sided (the surface of an open mesh shows from inside too).
const char* const k_shaded_vs = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
layout(location = 2) in vec3 col;
uniform mat4 mvp; uniform vec3 eye; uniform float push;
out vec3 n; out vec3 c; out vec3 w;
void main() {
    // push > 0 moves the surface away from the eye (the target by about a cell), so where the
    // liquid fills the target the liquid shows and the target only where it is clearly in front.
    vec3 p = pos + push * normalize(pos - eye);
    gl_Position = mvp * vec4(p, 1.0); n = nrm; c = col; w = pos;
})";
const char* const k_shaded_fs = R"(#version 330 core
in vec3 n; in vec3 c; in vec3 w;
uniform vec3 eye; uniform float alpha; uniform vec4 clip;
out vec4 frag;
void main() {
    if (dot(clip.xyz, w) + clip.w > 0.0) discard;  // the side of the slice towards the eye
    vec3 N = normalize(n);
    vec3 V = normalize(eye - w);
    if (dot(N, V) < 0.0) N = -N;
    vec3 L = normalize(vec3(0.35, 1.0, 0.55));
    float d = max(dot(N, L), 0.0);
    float s = pow(max(dot(N, normalize(L + V)), 0.0), 48.0);
    frag = vec4(c * (0.35 + 0.5 * d + 0.2 * max(dot(N, V), 0.0)) + 0.25 * s, alpha);
})";
// Lines, points and the floor: a colour per vertex, no light.
const char* const k_plain_vs = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 2) in vec3 col;
uniform mat4 mvp; uniform float point_size;
out vec3 c;
void main() { gl_Position = mvp * vec4(pos, 1.0); gl_PointSize = point_size; c = col; })";
const char* const k_plain_fs = R"(#version 330 core
in vec3 c; uniform float alpha; out vec4 frag;
void main() { frag = vec4(c, alpha); })";
// The slice: a textured quad.
const char* const k_tex_vs = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 3) in vec2 uv;
uniform mat4 mvp;
out vec2 t;
void main() { gl_Position = mvp * vec4(pos, 1.0); t = uv; })";
const char* const k_tex_fs = R"(#version 330 core
in vec2 t; uniform sampler2D tex; uniform float alpha; out vec4 frag;
void main() {
    vec4 c = texture(tex, t);
    if (c.a < 0.5) discard;  // the air of a pressure or J slice: the liquid behind shows through
    frag = vec4(c.rgb, alpha);
})";

GLuint compile(GLenum kind, const char* text) {
    const GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        std::fprintf(stderr, "aquaform: 3D view: a shader did not compile: %s\n", log);
    }
    return s;
}

GLuint program(const char* vs, const char* fs) {
    const GLuint p = glCreateProgram(), v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    glDeleteShader(v);
    glDeleteShader(f);
    return p;
}

// A vertex array of interleaved floats: position (3), then the attributes named by `layout`
// ('n' normal 3 at location 1, 'c' colour 3 at 2, 't' uv 2 at 3), and optional indices.
struct Buffer {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;  // indices (or vertices when there are none)
    bool indexed = false;
    void upload(const std::vector<float>& data, const char* layout, const std::vector<unsigned>* indices = nullptr) {
        if (!vao) {
            glGenVertexArrays(1, &vao);
            glGenBuffers(1, &vbo);
            glGenBuffers(1, &ebo);
        }
        int stride = 3;
        for (const char* l = layout; *l; ++l) stride += *l == 't' ? 2 : 3;
        glBindVertexArray(vao);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride * 4, nullptr);
        for (GLuint loc = 1; loc <= 3; ++loc) glDisableVertexAttribArray(loc);
        int offset = 3;
        for (const char* l = layout; *l; ++l) {
            const GLuint loc = *l == 'n' ? 1 : *l == 'c' ? 2 : 3;
            const int n = *l == 't' ? 2 : 3;
            glEnableVertexAttribArray(loc);
            glVertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, stride * 4, reinterpret_cast<void*>(std::intptr_t(offset * 4)));
            offset += n;
        }
        indexed = indices != nullptr;
        if (indexed) {
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
            glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices->size() * sizeof(unsigned)), indices->data(), GL_DYNAMIC_DRAW);
            count = GLsizei(indices->size());
        } else {
            count = GLsizei(data.size() / size_t(stride));
        }
        glBindVertexArray(0);
    }
    void draw(GLenum mode) const {
        if (!vao || count == 0) return;
        glBindVertexArray(vao);
        if (indexed) glDrawElements(mode, count, GL_UNSIGNED_INT, nullptr);
        else glDrawArrays(mode, 0, count);
        glBindVertexArray(0);
    }
    ~Buffer() {
        if (vao) {
            glDeleteVertexArrays(1, &vao);
            glDeleteBuffers(1, &vbo);
            glDeleteBuffers(1, &ebo);
        }
    }
};

// A surface as shaded triangles: smooth normals (area-weighted), a colour per vertex.
void upload_surface(Buffer& b, const SimplexMesh<3>& m, const std::vector<std::array<float, 3>>& colours) {
    std::vector<Vec<3>> normals(m.vertices.size(), Vec<3>::Zero());
    for (Index f = 0; f < m.n_faces(); ++f)
        for (int v : m.faces[size_t(f)]) normals[size_t(v)] += m.face_area_normal(f);
    std::vector<float> data;
    data.reserve(m.vertices.size() * 9);
    for (size_t i = 0; i < m.vertices.size(); ++i) {
        const Vec<3> n = normals[i].norm() > 0 ? Vec<3>(normals[i].normalized()) : Vec<3>(0, 1, 0);
        for (int a = 0; a < 3; ++a) data.push_back(float(m.vertices[i][a]));
        for (int a = 0; a < 3; ++a) data.push_back(float(n[a]));
        for (int a = 0; a < 3; ++a) data.push_back(colours[i][size_t(a)]);
    }
    std::vector<unsigned> idx;
    idx.reserve(m.faces.size() * 3);
    for (const auto& f : m.faces)
        for (int v : f) idx.push_back(unsigned(v));
    b.upload(data, "nc", &idx);
}

std::array<float, 3> rgb(const std::array<unsigned char, 3>& c) { return {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f}; }

const char* slice_name(SliceField f) {
    switch (f) {
    case SliceField::Pressure: return "pressure, Pa";
    case SliceField::Jump: return "J, Pa";
    case SliceField::TargetSdf: return "target SDF, m";
    case SliceField::Speed: return "speed, m/s";
    case SliceField::None: break;
    }
    return "";
}

}  // namespace

struct Viewport3D::Gl {
    GLuint shaded = 0, plain = 0, textured = 0;
    GLuint fbo = 0, colour = 0, depth = 0;
    int width = 0, height = 0;
    Buffer liquid, target, box, floor, slice, slice_edge, particles;
    int slice_axis = 2;
    float slice_at = 0;
    GLuint slice_tex = 0;
    unsigned serial = 0;
    bool jump_coloured = false;
    const SimplexMesh<3>* target_uploaded = nullptr;
    Vec<3> box_domain = Vec<3>::Zero();
    double jump_range = 0, slice_range = 0;
    SliceField slice_field = SliceField::None;

    Gl() {
        shaded = program(k_shaded_vs, k_shaded_fs);
        plain = program(k_plain_vs, k_plain_fs);
        textured = program(k_tex_vs, k_tex_fs);
    }
    ~Gl() {
        glDeleteProgram(shaded);
        glDeleteProgram(plain);
        glDeleteProgram(textured);
        if (fbo) {
            glDeleteFramebuffers(1, &fbo);
            glDeleteTextures(1, &colour);
            glDeleteRenderbuffers(1, &depth);
        }
        if (slice_tex) glDeleteTextures(1, &slice_tex);
    }

    void resize(int w, int h) {
        if (w == width && h == height && fbo) return;
        width = w;
        height = h;
        if (!fbo) {
            glGenFramebuffers(1, &fbo);
            glGenTextures(1, &colour);
            glGenRenderbuffers(1, &depth);
        }
        glBindTexture(GL_TEXTURE_2D, colour);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }

    // The box's twelve edges and the floor (y = 0) of the domain.
    void upload_box(const Vec<3>& d) {
        box_domain = d;
        std::vector<float> lines;
        auto corner = [&](int k) { return Vec<3>((k & 1) * d.x(), ((k >> 1) & 1) * d.y(), ((k >> 2) & 1) * d.z()); };
        for (int k = 0; k < 8; ++k)
            for (int a = 0; a < 3; ++a) {
                if (k & (1 << a)) continue;
                for (const Vec<3>& p : {corner(k), corner(k | (1 << a))}) {
                    for (int i = 0; i < 3; ++i) lines.push_back(float(p[i]));
                    for (int i = 0; i < 3; ++i) lines.push_back(0.45f);
                }
            }
        box.upload(lines, "c");
        std::vector<float> f;
        for (int k : {0, 1, 5, 0, 5, 4}) {  // corners (x, z) of y = 0
            const Vec<3> p = corner(k);
            for (int i = 0; i < 3; ++i) f.push_back(float(p[i]));
            for (int i = 0; i < 3; ++i) f.push_back(0.86f);
        }
        floor.upload(f, "c");
    }

    void upload(const Snapshot& snap, const View3DState& v) {
        const View3D& d = snap.view3;
        if (d.domain != box_domain) upload_box(d.domain);
        if (snap.serial != serial || v.jump != jump_coloured) {
            std::vector<double> mags;
            for (float j : d.surface_jump) mags.push_back(std::abs(j));
            jump_range = robust_max(mags);
            std::vector<std::array<float, 3>> colours(d.surface.vertices.size(), rgb({52, 122, 204}));
            if (v.jump && jump_range > 0)
                for (size_t i = 0; i < colours.size(); ++i) colours[i] = rgb(jump_colour(d.surface_jump[i], jump_range));
            upload_surface(liquid, d.surface, colours);
            jump_coloured = v.jump;
            // The slice: its cells coloured as the 2D overlays are.
            slice_field = d.slice.data.empty() ? SliceField::None : d.slice_request.field;
            if (slice_field != SliceField::None) {
                std::vector<double> vals;
                for (Real x : d.slice.data) vals.push_back(std::abs(x));
                slice_range = std::max(robust_max(vals), 1e-12);
                const IVec<2>& r = d.slice.shape.res;
                std::vector<unsigned char> px(static_cast<size_t>(r[0]) * static_cast<size_t>(r[1]) * 4);
                for (Index i = 0; i < d.slice.shape.n_cells(); ++i) {
                    const double x = d.slice[i];
                    const auto c = slice_field == SliceField::Speed ? sequential_colour(x, slice_range)
                                   : slice_field == SliceField::Jump ? jump_colour(x, slice_range)
                                                                     : diverging_colour(x, slice_range);
                    for (int k = 0; k < 3; ++k) px[size_t(i) * 4 + size_t(k)] = c[size_t(k)];
                    // Pressure and J live in the liquid: the air's cells of the plane are left open.
                    const bool air = d.slice_phi.data.size() == d.slice.data.size() && d.slice_phi[i] > 0;
                    const bool liquid_field = slice_field == SliceField::Pressure || slice_field == SliceField::Jump;
                    px[size_t(i) * 4 + 3] = liquid_field && air ? 0 : 255;
                }
                if (!slice_tex) glGenTextures(1, &slice_tex);
                glBindTexture(GL_TEXTURE_2D, slice_tex);
                glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
                glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, r[0], r[1], 0, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
                // The quad across the axis at the plane's cell centres, over the other two axes.
                const int axis = d.slice_request.axis;
                const IVec<2> uv = slice_axes(axis);
                const float at = float((d.slice_index + 0.5) * d.h);
                std::vector<float> q;
                for (const auto& [a, b] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{1, 1}, std::pair{0, 0}, std::pair{1, 1},
                                           std::pair{0, 1}}) {
                    Vec<3> p;
                    p[axis] = at;
                    p[uv[0]] = a * d.domain[uv[0]];
                    p[uv[1]] = b * d.domain[uv[1]];
                    for (int i = 0; i < 3; ++i) q.push_back(float(p[i]));
                    q.push_back(float(a));
                    q.push_back(float(b));
                }
                slice.upload(q, "t");
                slice_axis = axis;
                slice_at = at;
                // The plane's outline, so that it shows where the field is zero too.
                std::vector<float> e;
                for (const auto& [a, b] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{1, 0}, std::pair{1, 1}, std::pair{1, 1},
                                           std::pair{0, 1}, std::pair{0, 1}, std::pair{0, 0}}) {
                    Vec<3> p;
                    p[axis] = at;
                    p[uv[0]] = a * d.domain[uv[0]];
                    p[uv[1]] = b * d.domain[uv[1]];
                    for (int i = 0; i < 3; ++i) e.push_back(float(p[i]));
                    for (float c : {0.2f, 0.2f, 0.2f}) e.push_back(c);
                }
                slice_edge.upload(e, "c");
            }
            std::vector<float> pts;
            for (size_t i = 0; i < d.particles.size(); ++i) {
                for (int a = 0; a < 3; ++a) pts.push_back(float(d.particles[i][a]));
                const bool liquid_side = i < d.particle_signs.size() && d.particle_signs[i] < 0;
                for (float c : liquid_side ? std::array<float, 3>{0.05f, 0.12f, 0.35f} : std::array<float, 3>{0.95f, 0.95f, 0.95f})
                    pts.push_back(c);
            }
            particles.upload(pts, "c");
            serial = snap.serial;
        }
        if (d.target.get() != target_uploaded) {
            if (d.target) {
                const std::vector<std::array<float, 3>> orange(d.target->vertices.size(), rgb({236, 120, 40}));
                upload_surface(target, *d.target, orange);
            } else {
                target.upload({}, "nc", nullptr);
            }
            target_uploaded = d.target.get();
        }
    }

    void render(const View3DState& v, Real cell) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, width, height);
        glClearColor(0.97f, 0.97f, 0.975f, 1);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        glDisable(GL_SCISSOR_TEST);
        const glm::mat4 mvp = v.camera.projection(float(width) / float(height)) * v.camera.view();
        const glm::vec3 eye = v.camera.eye();

        glUseProgram(plain);
        glUniformMatrix4fv(glGetUniformLocation(plain, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
        glUniform1f(glGetUniformLocation(plain, "alpha"), 1.0f);
        glUniform1f(glGetUniformLocation(plain, "point_size"), 2.0f);
        floor.draw(GL_TRIANGLES);
        box.draw(GL_LINES);
        glEnable(GL_PROGRAM_POINT_SIZE);
        particles.draw(GL_POINTS);

        if (slice_field != SliceField::None) slice_edge.draw(GL_LINES);

        // With a slice, the liquid and the target are cut away on the plane's side towards the
        // eye, so the field shows where it lies inside the liquid.
        glm::vec4 clip(0, 0, 0, -1);  // nothing clipped
        if (slice_field != SliceField::None) {
            const float side = eye[slice_axis] > slice_at ? 1.0f : -1.0f;
            clip = glm::vec4(0);
            clip[slice_axis] = side;
            clip.w = -side * slice_at;
        }
        glUseProgram(shaded);
        glUniformMatrix4fv(glGetUniformLocation(shaded, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
        glUniform3fv(glGetUniformLocation(shaded, "eye"), 1, glm::value_ptr(eye));
        glUniform4fv(glGetUniformLocation(shaded, "clip"), 1, glm::value_ptr(clip));
        glUniform1f(glGetUniformLocation(shaded, "alpha"), 1.0f);
        glUniform1f(glGetUniformLocation(shaded, "push"), 0.0f);
        liquid.draw(GL_TRIANGLES);

        if (slice_field != SliceField::None) {
            glUseProgram(textured);
            glUniformMatrix4fv(glGetUniformLocation(textured, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
            glUniform1f(glGetUniformLocation(textured, "alpha"), 1.0f);
            glActiveTexture(GL_TEXTURE0);
            glBindTexture(GL_TEXTURE_2D, slice_tex);
            glUniform1i(glGetUniformLocation(textured, "tex"), 0);
            slice.draw(GL_TRIANGLES);
        }
        if (v.target) {  // translucent, over what lies behind it
            glEnable(GL_BLEND);
            glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
            glDepthMask(GL_FALSE);
            glUseProgram(shaded);
            glUniform1f(glGetUniformLocation(shaded, "alpha"), 0.4f);
            glUniform1f(glGetUniformLocation(shaded, "push"), float(1.5 * cell));
            target.draw(GL_TRIANGLES);
            glDepthMask(GL_TRUE);
            glDisable(GL_BLEND);
        }
        glUseProgram(0);
        glDisable(GL_DEPTH_TEST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
};

Viewport3D::Viewport3D() = default;
Viewport3D::~Viewport3D() = default;

void Viewport3D::draw(GuiState& s, const Snapshot& snap) {
    if (snap.serial == 0 || snap.dim != 3) {
        ImGui::TextUnformatted(s.message_is_error ? "no simulation: the scene did not build (see the message above)"
                                                  : "building the simulation ...");
        return;
    }
    if (!gl_) gl_ = std::make_unique<Gl>();
    View3DState& v = s.view3;
    if (!v.fitted) {
        v.camera.fit(snap.view3.domain);
        if (!v.camera_text.empty()) parse_camera(v.camera_text, v.camera);  // checked by run_gui
        v.fitted = true;
    }
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const int w = std::max(16, int(avail.x)), h = std::max(16, int(avail.y));
    gl_->resize(w, h);
    gl_->upload(snap, v);
    gl_->render(v, snap.view3.h);

    ImGui::InvisibleButton("view3d", avail, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                                ImGuiButtonFlags_MouseButtonMiddle);
    const bool hovered = ImGui::IsItemHovered();
    ImGuiIO& io = ImGui::GetIO();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    // The framebuffer's row 0 is its bottom: flip the texture coordinates.
    dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(gl_->colour)), origin,
                 ImVec2(origin.x + float(w), origin.y + float(h)), ImVec2(0, 1), ImVec2(1, 0));
    if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) v.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
    if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)))
        v.camera.pan(io.MouseDelta.x, io.MouseDelta.y, float(h));
    if (hovered && io.MouseWheel != 0) v.camera.zoom(io.MouseWheel);
    if (hovered && !io.WantTextInput && ImGui::IsKeyPressed('F', false)) v.camera.fit(snap.view3.domain);

    float ly = origin.y + 6;
    if (v.jump && gl_->jump_range > 0) {
        colour_bar(dl, ImVec2(origin.x + 6, ly), "J on the surface, Pa", gl_->jump_range, ColourMap::Jump);
        ly += 32;
    }
    if (gl_->slice_field != SliceField::None)
        colour_bar(dl, ImVec2(origin.x + 6, ly), slice_name(gl_->slice_field), gl_->slice_range,
                   gl_->slice_field == SliceField::Speed ? ColourMap::Sequential
                   : gl_->slice_field == SliceField::Jump ? ColourMap::Jump
                                                          : ColourMap::Diverging);
    char cam[96];
    std::snprintf(cam, sizeof cam, "camera %.0f, %.0f, %.2f m  (left drag orbits, right pans, wheel zooms, F fits)",
                  v.camera.azimuth_deg, v.camera.elevation_deg, v.camera.distance);
    dl->AddText(ImVec2(origin.x + 6, origin.y + float(h) - 18), IM_COL32(70, 70, 70, 255), cam);
}

}  // namespace aq::gui
