// A strip of one camera over the snapshot times: panels side by side, each the snapshot at its
// time labelled "t = ... s" (the layout of a paper's figure of snapshots), or one ghosted frame
// with the earlier poses lighter (settings "strip": {"layout": "panels" | "ghosted"}). The
// annotations are drawn in the first panel; a legend that would cover more than a fifth of it is
// drawn instead as a key to the right of the panels.
#pragma once
#include <vector>

#include "render/case_scene.h"
#include "render/gl_renderer.h"
#include "render/settings.h"

namespace talus::render {

// where the panels of n times go: columns x rows of panel_width x panel_height with `gap` px of
// background between and around them; panel k at (x(k), y(k)) (its top left corner)
struct PanelLayout {
  int panel_width = 0, panel_height = 0, columns = 1, rows = 1, gap = 0, width = 0, height = 0;
  int x(size_t k) const { return gap + static_cast<int>(k % static_cast<size_t>(columns)) * (panel_width + gap); }
  int y(size_t k) const { return gap + static_cast<int>(k / static_cast<size_t>(columns)) * (panel_height + gap); }
};
PanelLayout panel_layout(const RenderSettings& s, size_t n);

// draws the strip (renderer target changed; it is set back to the snapshot size afterwards)
Image draw_strip(Renderer& r, const CaseScene& scene, const CameraSpec& camera, const std::vector<double>& times, const RenderSettings& s);

}  // namespace talus::render
