#include "render/strip.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace talus::render {

namespace {
constexpr int kMaxSide = 8192;  // the largest image side the settings allow
const std::uint8_t kBorder = 150;  // grey frame of each panel
}  // namespace

PanelLayout panel_layout(const RenderSettings& s, size_t n) {
  PanelLayout L;
  L.panel_width = s.strip_style.panel_width > 0 ? s.strip_style.panel_width : std::max(16, s.width / 2);
  L.panel_height = s.strip_style.panel_height > 0 ? s.strip_style.panel_height : std::max(16, s.height / 2);
  L.gap = std::max(2, L.panel_height / 60);
  const int fit = std::max(1, (kMaxSide - L.gap) / (L.panel_width + L.gap));
  const int count = static_cast<int>(std::max<size_t>(n, 1));
  L.columns = std::min({s.strip_style.columns > 0 ? s.strip_style.columns : count, count, fit});
  L.rows = (count + L.columns - 1) / L.columns;
  L.width = L.gap + L.columns * (L.panel_width + L.gap);
  L.height = L.gap + L.rows * (L.panel_height + L.gap);
  return L;
}

Image draw_strip(Renderer& r, const CaseScene& scene, const CameraSpec& camera, const std::vector<double>& times, const RenderSettings& s) {
  Image out;
  if (s.strip_style.layout == "ghosted" || times.empty()) {
    r.set_target(s.width, s.height, s.msaa);
    const double aspect = static_cast<double>(s.width) / s.height;
    return r.draw(scene.strip(times, scene.camera(camera, times.empty() ? 0.0 : times.back(), aspect), s.overlay, s.trail));
  }
  const PanelLayout L = panel_layout(s, times.size());
  const double aspect = static_cast<double>(L.panel_width) / L.panel_height;
  std::vector<Frame> panels;
  for (size_t k = 0; k < times.size(); ++k)
    panels.push_back(scene.panel(times[k], scene.camera(camera, times[k], aspect), s.overlay, s.trail, s.overlay && k == 0));
  // a legend that would cover more than a fifth of the first panel goes into a key of its own, to
  // the right of the panels, as tall as a panel (or the legend), as wide as the legend
  Frame key;
  int key_w = 0, key_h = 0;
  if (!panels.empty() && !panels[0].legend.empty()) {
    Overlay::Extent e = r.legend_extent(panels[0].legend, L.panel_height);
    if (e.width * e.height > 0.2f * static_cast<float>(L.panel_width) * static_cast<float>(L.panel_height)) {
      key_h = std::max(L.panel_height, static_cast<int>(std::ceil(e.height + 2 * e.pad)));
      if (key_h != L.panel_height) e = r.legend_extent(panels[0].legend, key_h);
      key_w = static_cast<int>(std::ceil(e.width + 2 * e.pad));
      key.legend = std::move(panels[0].legend);
      key.camera = panels[0].camera;
      panels[0].legend.clear();
    }
  }
  out.width = key_w > 0 ? L.width + key_w + L.gap : L.width;
  out.height = std::max(L.height, key_h > 0 ? key_h + 2 * L.gap : 0);
  out.rgba.assign(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * 4, 255);
  // copies an image to (x0, y0) of the strip with a one-pixel grey frame on its edge
  const auto place = [&](const Image& p, int x0, int y0) {
    const size_t row = static_cast<size_t>(p.width) * 4;
    for (int y = 0; y < p.height; ++y)
      std::memcpy(out.rgba.data() + (static_cast<size_t>(y0 + y) * static_cast<size_t>(out.width) + static_cast<size_t>(x0)) * 4,
                  p.rgba.data() + static_cast<size_t>(y) * row, row);
    auto put = [&](int x, int y) {
      std::uint8_t* q = out.rgba.data() + (static_cast<size_t>(y) * static_cast<size_t>(out.width) + static_cast<size_t>(x)) * 4;
      q[0] = q[1] = q[2] = kBorder;
      q[3] = 255;
    };
    for (int x = x0; x < x0 + p.width; ++x) put(x, y0), put(x, y0 + p.height - 1);
    for (int y = y0; y < y0 + p.height; ++y) put(x0, y), put(x0 + p.width - 1, y);
  };
  r.set_target(L.panel_width, L.panel_height, s.msaa);
  for (size_t k = 0; k < panels.size(); ++k) place(r.draw(panels[k]), L.x(k), L.y(k));
  if (key_w > 0) {
    r.set_target(key_w, key_h, s.msaa);
    place(r.draw(key), L.width, L.gap);
  }
  r.set_target(s.width, s.height, s.msaa);
  return out;
}

}  // namespace talus::render
