// Dear ImGui overlay with a renderer of our own for ImGui's draw data.
// Why not the imgui_impl_opengl3 backend that Debian's libimgui.a does ship: it loads GL through
// its own gl3w-style loader (dlopen libGL.so + glXGetProcAddress), i.e. glvnd's GLX dispatch,
// which cannot reach an OSMesa context, and it keeps per-frame state we do not need. Our draw
// data renderer is a GL 3.3 shader and one draw call per ImDrawCmd, through the same GlApi table.
// Text goes on ImGui's foreground draw list, which has no window state, so every frame is drawn
// identically whatever came before (no auto-resize frames, no ini file).
#include "render/overlay.h"

#include <imgui.h>
#include <imgui_freetype.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace talus::render {
namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_proj;
out vec2 v_uv;
out vec4 v_colour;
void main() { v_uv = a_uv; v_colour = a_colour; gl_Position = u_proj * vec4(a_pos, 0.0, 1.0); }
)";
const char* kFragment = R"(#version 330 core
in vec2 v_uv;
in vec4 v_colour;
uniform sampler2D u_tex;
out vec4 o_colour;
void main() { o_colour = v_colour * texture(u_tex, v_uv); }
)";

// text sizes in px at 720 rows
constexpr double kOverlayPx = 22, kLegendPx = 17, kScalePx = 18, kTriadPx = 16;

// a text size of `base` px at 720 rows in an image of `height` rows (12 px at the least), and the
// margin of the boxes in it
float text_px(double base, int height) {
  return std::max(12.0f, std::round(static_cast<float>(base) * static_cast<float>(height) / 720.0f));
}
float margin_px(int height) { return std::max(6.0f, std::round(11.0f * static_cast<float>(height) / 720.0f)); }

ImU32 colour32(const Vec4& c) {
  auto b = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  return IM_COL32(b(c[0]), b(c[1]), b(c[2]), b(c[3]));
}

// the legend's box: margin, swatch, margin, the longest label, margin; a row per entry
ImVec2 legend_box(ImFont* font, float size, const std::vector<LegendEntry>& entries, float pad) {
  const float row = std::round(size * 1.4f), sw = std::round(2.2f * size);
  float text_w = 0;
  for (const auto& e : entries) text_w = std::max(text_w, font->CalcTextSizeA(size, 1e9f, 0.0f, e.label.c_str()).x);
  return ImVec2(pad * 3 + sw + text_w, pad * 2 + row * static_cast<float>(entries.size()));
}

// the legend, top right: a swatch of each colour drawn as what it shows, then its label
void draw_legend(ImDrawList* dl, ImFont* font, float size, const std::vector<LegendEntry>& entries, float width, float scale, float pad) {
  const float row = std::round(size * 1.4f), sw = std::round(2.2f * size);
  const ImVec2 box = legend_box(font, size, entries, pad);
  const float w = box.x, h = box.y;
  const ImVec2 a(width - pad - w, pad), b(width - pad, pad + h);
  dl->AddRectFilled(a, b, IM_COL32(255, 255, 255, 220), size * 0.3f);
  dl->AddRect(a, b, IM_COL32(60, 60, 60, 255), size * 0.3f);
  float y = a.y + pad;
  for (const auto& e : entries) {
    const ImU32 c = colour32(e.colour);
    const float mid = y + 0.5f * row, x0 = a.x + pad;
    if (e.swatch == Swatch::Dot) dl->AddCircleFilled(ImVec2(x0 + 0.5f * sw, mid), 0.3f * size, c, 24);
    else if (e.swatch == Swatch::Line) dl->AddLine(ImVec2(x0, mid), ImVec2(x0 + sw, mid), c, std::max(2.0f, std::round(3.0f * scale)));
    else if (e.swatch == Swatch::Ramp) {  // the force ramp's two ends, linear between them as force_colour is
      const ImU32 lo = colour32(force_colour(0.0)), hi = colour32(force_colour(1.0));
      dl->AddRectFilledMultiColor(ImVec2(x0, std::round(mid - 0.3f * size)), ImVec2(x0 + sw, std::round(mid + 0.3f * size)), lo, hi, hi, lo);
    }
    else dl->AddRectFilled(ImVec2(x0, std::round(mid - 0.2f * size)), ImVec2(x0 + sw, std::round(mid + 0.2f * size)), c);
    dl->AddText(font, size, ImVec2(x0 + sw + pad, std::round(mid - 0.5f * size)), IM_COL32(20, 20, 20, 255), e.label.c_str());
    y += row;
  }
}

}  // namespace

Overlay::Overlay(const GlApi& gl) : gl_(gl) {
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ctx_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(ctx_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
  gl_.GenTextures(1, &font_tex_);
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(font_tex_)));
  const std::string file = overlay_font_file();
  if (file.empty()) {
    spdlog::warn("render: no TrueType font (install fonts-dejavu-core); the overlay text uses ImGui's bitmap font, scaled");
  } else {
    std::ifstream in(file, std::ios::binary);
    ttf_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  program_ = link_program(gl_, kVertex, kFragment);
  u_proj_ = gl_.GetUniformLocation(program_, "u_proj");
  u_tex_ = gl_.GetUniformLocation(program_, "u_tex");
  gl_.GenVertexArrays(1, &vao_);
  gl_.GenBuffers(1, &vbo_);
  gl_.GenBuffers(1, &ibo_);
  gl_.BindVertexArray(vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  gl_.EnableVertexAttribArray(0);
  gl_.EnableVertexAttribArray(1);
  gl_.EnableVertexAttribArray(2);
  gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert), reinterpret_cast<void*>(offsetof(ImDrawVert, pos)));
  gl_.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert), reinterpret_cast<void*>(offsetof(ImDrawVert, uv)));
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(ImDrawVert), reinterpret_cast<void*>(offsetof(ImDrawVert, col)));
  gl_.BindVertexArray(0);
  ImGui::SetCurrentContext(previous);
}

std::string overlay_font_file() {
  for (const char* f : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf"})
    if (std::filesystem::is_regular_file(f)) return f;
  return "";
}

void Overlay::ensure_fonts(const std::set<int>& sizes) {
  if (sizes == built_) return;
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  atlas->Clear();
  fonts_.clear();
  if (!ttf_.empty()) {
    atlas->FontBuilderIO = ImGuiFreeType::GetBuilderForFreeType();
    atlas->FontBuilderFlags = 0;  // FreeType's hinting: stems on the pixel grid at every size
  }
  for (int px : sizes) {
    ImFontConfig cfg;
    cfg.SizePixels = static_cast<float>(px);
    cfg.OversampleH = cfg.OversampleV = 1;
    cfg.PixelSnapH = true;
    cfg.FontDataOwnedByAtlas = false;
    fonts_[px] = ttf_.empty() ? atlas->AddFontDefault(&cfg)
                              : atlas->AddFontFromMemoryTTF(ttf_.data(), static_cast<int>(ttf_.size()), static_cast<float>(px), &cfg,
                                                            atlas->GetGlyphRangesDefault());
  }
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  atlas->GetTexDataAsRGBA32(&pixels, &w, &h);
  gl_.BindTexture(GL_TEXTURE_2D, font_tex_);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  atlas->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(font_tex_)));
  built_ = sizes;
}

ImFont* Overlay::font(float size) const {
  auto it = fonts_.lower_bound(static_cast<int>(std::lround(size)));
  return it != fonts_.end() ? it->second : fonts_.rbegin()->second;
}

Overlay::~Overlay() {
  gl_.DeleteTextures(1, &font_tex_);
  gl_.DeleteBuffers(1, &vbo_);
  gl_.DeleteBuffers(1, &ibo_);
  gl_.DeleteVertexArrays(1, &vao_);
  gl_.DeleteProgram(program_);
  ImGui::DestroyContext(ctx_);
}

Overlay::Extent Overlay::legend_extent(const std::vector<LegendEntry>& entries, int height) {
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(ctx_);
  const float size = text_px(kLegendPx, height), pad = margin_px(height);
  ensure_fonts({static_cast<int>(size)});
  const ImVec2 box = legend_box(font(size), size, entries, pad);
  ImGui::SetCurrentContext(previous);
  return {box.x, box.y, pad};
}

void Overlay::draw(const Frame& frame, int width, int height) {
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(ctx_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = 1.0f / 30.0f;
  const float scale = static_cast<float>(height) / 720.0f;
  auto px = [&](double base) { return text_px(base, height); };
  std::set<int> sizes;  // every text size of this frame, rasterized at that size
  for (double base : {kOverlayPx, kLegendPx, kScalePx, kTriadPx}) sizes.insert(static_cast<int>(px(base)));
  for (const Text& t : frame.texts) sizes.insert(static_cast<int>(px(t.size_px)));
  ensure_fonts(sizes);
  ImGui::NewFrame();
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const auto& lines = frame.overlay;
  if (!lines.empty()) {
    const float size = px(kOverlayPx);
    ImFont* font = this->font(size);
    const float pad = size * 0.5f;
    float text_w = 0;
    for (const auto& l : lines) text_w = std::max(text_w, font->CalcTextSizeA(size, 1e9f, 0.0f, l.c_str()).x);
    const float box_h = static_cast<float>(lines.size()) * size * 1.15f;
    dl->AddRectFilled(ImVec2(pad, pad), ImVec2(pad * 3 + text_w, pad * 3 + box_h), IM_COL32(255, 255, 255, 210), size * 0.3f);
    dl->AddRect(ImVec2(pad, pad), ImVec2(pad * 3 + text_w, pad * 3 + box_h), IM_COL32(60, 60, 60, 255), size * 0.3f);
    float y = pad * 2;
    for (const auto& l : lines) {
      dl->AddText(font, size, ImVec2(pad * 2, y), IM_COL32(20, 20, 20, 255), l.c_str());
      y += size * 1.15f;
    }
  }
  for (const Text& t : frame.texts) {
    const float size = px(t.size_px);
    ImFont* font = this->font(size);
    const ImVec2 ext = font->CalcTextSizeA(size, 1e9f, 0.0f, t.text.c_str());
    const float x = std::round(static_cast<float>(t.x) * static_cast<float>(width) - static_cast<float>(t.anchor_x) * ext.x);
    const float y = std::round(static_cast<float>(t.y) * static_cast<float>(height) - static_cast<float>(t.anchor_y) * ext.y);
    dl->AddText(font, size, ImVec2(x, y), colour32(t.colour), t.text.c_str());
  }
  const float pad = margin_px(height);
  if (!frame.legend.empty()) draw_legend(dl, font(px(kLegendPx)), px(kLegendPx), frame.legend, static_cast<float>(width), scale, pad);
  if (frame.scale_bar) {
    // a bar of 1, 2 or 5 x 10^n m at the target's depth, at most a fifth of the image wide
    const double ppm = pixels_per_metre(frame.camera, height);
    const double L = scale_bar_m(ppm, 0.2 * width);
    const float len = static_cast<float>(L * ppm), thick = std::max(2.0f, std::round(4.0f * scale));
    const float size = px(kScalePx);
    ImFont* font = this->font(size);
    const float x0 = 2 * pad, y1 = static_cast<float>(height) - 2 * pad;
    const ImU32 ink = IM_COL32(20, 20, 20, 255);
    dl->AddRectFilled(ImVec2(x0, y1 - thick), ImVec2(x0 + len, y1), ink);
    dl->AddRectFilled(ImVec2(x0, y1 - 3 * thick), ImVec2(x0 + thick, y1), ink);
    dl->AddRectFilled(ImVec2(x0 + len - thick, y1 - 3 * thick), ImVec2(x0 + len, y1), ink);
    const std::string label = length_label(L);
    const ImVec2 ext = font->CalcTextSizeA(size, 1e9f, 0.0f, label.c_str());
    dl->AddText(font, size, ImVec2(std::round(x0 + 0.5f * (len - ext.x)), std::round(y1 - 3 * thick - ext.y - 0.2f * size)), ink, label.c_str());
  }
  if (frame.triad) {
    // the global axes seen by the camera: x red, y green, z blue (the floor's triad's colours)
    const Mat4 V = view_matrix(frame.camera);
    const float R = std::max(14.0f, std::round(38.0f * scale)), thick = std::max(2.0f, std::round(3.0f * scale));
    const float size = px(kTriadPx);
    ImFont* font = this->font(size);
    const ImVec2 c(static_cast<float>(width) - pad - 1.5f * R, static_cast<float>(height) - pad - 1.5f * R);
    const char* names[] = {"x", "y", "z"};
    const ImU32 colours[] = {IM_COL32(217, 38, 38, 255), IM_COL32(38, 166, 51, 255), IM_COL32(38, 77, 217, 255)};
    // the axis pointing most away from the viewer first, so the nearer ones are drawn over it
    int order[] = {0, 1, 2};
    std::sort(order, order + 3, [&](int a, int b) { return V(2, a) < V(2, b); });
    for (int a : order) {
      const ImVec2 tip(c.x + R * static_cast<float>(V(0, a)), c.y - R * static_cast<float>(V(1, a)));
      dl->AddLine(c, tip, colours[a], thick);
      const ImVec2 ext = font->CalcTextSizeA(size, 1e9f, 0.0f, names[a]);
      const float k = 1.0f + 0.45f * size / R;
      dl->AddText(font, size, ImVec2(std::round(c.x + k * (tip.x - c.x) - 0.5f * ext.x), std::round(c.y + k * (tip.y - c.y) - 0.5f * ext.y)), colours[a], names[a]);
    }
  }
  ImGui::Render();
  const ImDrawData* dd = ImGui::GetDrawData();

  gl_.Enable(GL_BLEND);
  gl_.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Disable(GL_CULL_FACE);
  gl_.Enable(GL_SCISSOR_TEST);
  gl_.UseProgram(program_);
  const float L = dd->DisplayPos.x, R = dd->DisplayPos.x + dd->DisplaySize.x;
  const float T = dd->DisplayPos.y, B = dd->DisplayPos.y + dd->DisplaySize.y;
  const float proj[16] = {2.0f / (R - L), 0, 0, 0, 0, 2.0f / (T - B), 0, 0, 0, 0, -1, 0, (R + L) / (L - R), (T + B) / (B - T), 0, 1};
  gl_.UniformMatrix4fv(u_proj_, 1, GL_FALSE, proj);
  gl_.Uniform1i(u_tex_, 0);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindVertexArray(vao_);
  for (int n = 0; n < dd->CmdListsCount; ++n) {
    const ImDrawList* cl = dd->CmdLists[n];
    gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(cl->VtxBuffer.Size) * static_cast<GLsizeiptr>(sizeof(ImDrawVert)), cl->VtxBuffer.Data, GL_STREAM_DRAW);
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(cl->IdxBuffer.Size) * static_cast<GLsizeiptr>(sizeof(ImDrawIdx)), cl->IdxBuffer.Data, GL_STREAM_DRAW);
    for (const ImDrawCmd& cmd : cl->CmdBuffer) {
      if (cmd.UserCallback) continue;
      const ImVec4 c = cmd.ClipRect;
      if (c.z <= c.x || c.w <= c.y) continue;
      gl_.Scissor(static_cast<int>(c.x - L), static_cast<int>(static_cast<float>(height) - (c.w - T)), static_cast<int>(c.z - c.x), static_cast<int>(c.w - c.y));
      gl_.BindTexture(GL_TEXTURE_2D, static_cast<unsigned>(reinterpret_cast<intptr_t>(cmd.GetTexID())));
      gl_.DrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount), sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                                 reinterpret_cast<void*>(cmd.IdxOffset * sizeof(ImDrawIdx)), static_cast<GLint>(cmd.VtxOffset));
    }
  }
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.BindVertexArray(0);
  gl_.Enable(GL_DEPTH_TEST);
  ImGui::SetCurrentContext(previous);
}

}  // namespace talus::render
