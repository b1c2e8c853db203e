// Text overlay drawn with Dear ImGui on top of a frame (case, time, latitude/longitude, labels,
// legend, scale bar, triad). Text is rasterized by FreeType from a TrueType font at the exact pixel
// size each output resolution needs (the font atlas is rebuilt when the sizes change), so it stays
// sharp at 4K; the font is DejaVu Sans (Debian fonts-dejavu-core).
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

#include "render/gl_api.h"
#include "render/scene.h"

struct ImGuiContext;
struct ImFont;

namespace talus::render {

class Overlay {
 public:
  explicit Overlay(const GlApi& gl);
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;
  // draws into the bound framebuffer: the frame's overlay lines (boxed, top left) and its placed
  // texts; text height scales with the image height
  void draw(const Frame& frame, int width, int height);
  // the legend's box (width, height in px, its margin not counted) and its margin, as draw would
  // set it in an image of `height` rows
  struct Extent {
    float width = 0, height = 0, pad = 0;
  };
  Extent legend_extent(const std::vector<LegendEntry>& entries, int height);

 private:
  // the fonts at these pixel sizes, building the atlas again when they are not those of the last frame
  void ensure_fonts(const std::set<int>& sizes);
  ImFont* font(float size) const;

  const GlApi& gl_;
  ImGuiContext* ctx_ = nullptr;
  std::vector<unsigned char> ttf_;  // the font file (empty: ImGui's own bitmap font, scaled)
  std::set<int> built_;
  std::map<int, ImFont*> fonts_;
  unsigned program_ = 0, vao_ = 0, vbo_ = 0, ibo_ = 0, font_tex_ = 0;
  int u_proj_ = -1, u_tex_ = -1;
};

// the TrueType font the overlay uses, or empty when none of the known places has it
std::string overlay_font_file();

unsigned link_program(const GlApi& gl, const char* vs, const char* fs);  // gl_renderer.cpp

}  // namespace talus::render
