// The report's 3D viewer (README "Viewer"), opened in headless Chromium with software WebGL
// (web/viewer_shot.js: playwright-core driving Debian's chromium, SwiftShader): the report loads
// with no console error, the page's hash sets the time to 0.5 s and the camera, and the silhouette
// of the screenshot (every pixel that differs from the white background) matches the OSMesa
// silhouette of the same camera and instant (CaseScene::silhouette: the visuals white on black),
// both decoded from PNG here: intersection over union >= 0.9. Play then pause moves the time on.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>
#include <unistd.h>

#include "io/io.h"
#include "render/case_scene.h"
#include "render/gl_context.h"
#include "render/gl_renderer.h"
#include "render/png_io.h"
#include "render/render.h"
#include "render/settings.h"
#include "reports/report.h"
#include "tests/render/synthetic_run.h"

namespace fs = std::filesystem;
using nlohmann::json;
namespace tr = talus::render;

namespace {
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

TEST(Viewer, ChromiumScreenshotAtHalfSecondMatchesTheOsmesaSilhouette) {
  const std::string node = TALUS_NODE;
  if (node.empty()) GTEST_SKIP() << "node is not installed (scripts/install-deps.sh installs nodejs and npm): the viewer test cannot run";
  const fs::path web = TALUS_WEB_DIR;
  ASSERT_TRUE(fs::exists(web / "node_modules/playwright-core")) << web << "/node_modules is missing: run `npm ci` in " << web;
  const fs::path d = fs::temp_directory_path() / ("talus_viewer_test_" + std::to_string(::getpid()));
  fs::remove_all(d);
  json s = tr::synthetic::paper_settings_json();
  s["width"] = 640;
  s["height"] = 360;
  s["cameras"] = {"sagittal", "oblique"};
  s["snapshot_times_s"] = {0.5};
  s["video"] = false;
  tr::synthetic::write_fixture(d, s, 1.0, 0.001);
  {  // the fixture's centre of mass gets its velocity (central differences), so that the report has time-series figures
    const fs::path ts = d / "free-motion/modified/timeseries.csv";
    std::istringstream in(talus::io::read_file(ts));
    std::string line, out;
    std::getline(in, line);
    out = line + ",vx,vy,vz\n";
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
      std::vector<double> v;
      std::istringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
      rows.push_back(v);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& a = rows[i == 0 ? 0 : i - 1];
      const auto& b = rows[i + 1 < rows.size() ? i + 1 : i];
      std::string l;
      for (double v : rows[i]) l += (l.empty() ? "" : ",") + num(v);
      for (int c = 1; c <= 3; ++c) l += "," + num((b[static_cast<std::size_t>(c)] - a[static_cast<std::size_t>(c)]) / (b[0] - a[0]));
      out += l + "\n";
    }
    talus::io::write_file(ts, out);
  }
  tr::RenderRequest req;
  req.video = false;
  tr::render_run(d, s, req);
  talus::reports::write_report(d);
  ASSERT_TRUE(fs::exists(d / "viewer/three.min.js"));

  // the OSMesa silhouette: the same camera (the settings' sagittal view) at t = 0.5 s
  const tr::RenderSettings rs = tr::parse_settings(s, "test");
  auto ctx = tr::make_gl_context("osmesa");
  tr::Renderer r(*ctx);
  tr::MeshCache meshes(r);
  const tr::CaseScene scene(meshes, d, "free-motion/modified", "free-motion / modified", rs);
  r.set_target(640, 360, rs.msaa);
  const tr::Image ref = r.draw(scene.silhouette(0.5, scene.camera(tr::find_camera(rs, "sagittal"), 0.5, 640.0 / 360.0), "*"));
  tr::write_png(d / "osmesa-silhouette.png", ref);

  const std::string url = "file://" + (d / "index.html").string() + "#view=pictures-free-motion-modified&t=0.5&camera=sagittal&size=640x360";
  const fs::path shot = d / "viewer.png", result = d / "viewer.json";
  const std::string cmd = "\"" + node + "\" \"" + (web / "viewer_shot.js").string() + "\" \"" + url + "\" \"" + shot.string() + "\" \"" + result.string() + "\"";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(fs::exists(result)) << cmd << " exited with " << rc;
  const json res = json::parse(talus::io::read_file(result));
  for (const auto& e : res.at("errors")) ADD_FAILURE() << "console error: " << e.get<std::string>();
  ASSERT_EQ(rc, 0) << cmd;
  EXPECT_NEAR(res.at("t_before").get<double>(), 0.5, 1e-9) << "the hash's t";
  // the time-series figures show a cursor at the viewer's time; hovering one shows its values
  EXPECT_GT(res.value("cursors", 0), 0) << "no plot cursor shown";
  const std::string tip = res.value("tip", "");
  std::printf("plot cursors shown: %d; hover tip: %s\n", res.value("cursors", 0), tip.c_str());
  EXPECT_NE(tip.find("t = "), std::string::npos) << tip;
  EXPECT_NE(tip.find(": "), std::string::npos) << "a series value: " << tip;
  EXPECT_NE(res.at("t_after").get<double>(), 0.5) << "play, then pause, moved the time on (wrapping at the end)";

  // the cursor is drawn where the figure's own time axis puts t = 0.5 s: its orange line (#e07000)
  // found in the screenshot's pixels, against the x of t = 0.5 interpolated between the first
  // panel's x tick labels as the SVG file draws them (text-anchor middle, before its y ticks)
  ASSERT_TRUE(res.contains("plot") && res["plot"].is_object()) << "no time-axis figure";
  {
    const json& pl = res["plot"];
    const std::string svg = talus::io::read_file(d / pl.at("svg").get<std::string>());
    std::vector<std::pair<double, double>> ticks;  // (value, x) of the first panel's x ticks
    for (std::size_t at = svg.find("<text class=\"tick-label\""); at != std::string::npos; at = svg.find("<text class=\"tick-label\"", at + 1)) {
      const std::size_t end = svg.find("</text>", at);
      const std::string el = svg.substr(at, end - at);
      if (el.find("text-anchor=\"middle\"") == std::string::npos) {
        if (!ticks.empty()) break;  // the first panel's x ticks are done
        continue;
      }
      const std::size_t xq = el.find(" x=\"") + 4;
      ticks.emplace_back(std::stod(el.substr(el.rfind('>') + 1)), std::stod(el.substr(xq, el.find('"', xq) - xq)));
    }
    ASSERT_GE(ticks.size(), 2u) << "x ticks of the first panel";
    const auto& [v0, x0] = ticks.front();
    const auto& [v1, x1] = ticks.back();
    ASSERT_LT(v0, 0.5);
    ASSERT_GT(v1, 0.5);
    const double k = pl.at("width").get<double>() / pl.at("natural_width").get<double>();
    const double expected = (x0 + (0.5 - v0) / (v1 - v0) * (x1 - x0)) * k + pl.at("left").get<double>() - pl["clip"].at("x").get<double>();
    const tr::Image shot_plot = tr::read_png(d / "viewer-plot.png");
    // columns of the first panel (between its extreme ticks) holding a run of cursor-orange pixels
    double sum = 0;
    int n = 0;
    const int c_lo = static_cast<int>(x0 * k), c_hi = std::min(shot_plot.width - 1, static_cast<int>(x1 * k) + 1);
    for (int c = std::max(0, c_lo); c <= c_hi; ++c) {
      int orange = 0;
      for (int r = 0; r < shot_plot.height; ++r) {
        const std::uint8_t* px = &shot_plot.rgba[4 * (static_cast<std::size_t>(r) * static_cast<std::size_t>(shot_plot.width) + static_cast<std::size_t>(c))];
        orange += px[0] > 170 && px[1] > 60 && px[1] < 160 && px[2] < 90 && px[0] > px[1] + 60;
      }
      if (orange >= 20) {
        sum += c + 0.5;
        ++n;
      }
    }
    ASSERT_GT(n, 0) << "no cursor line in the plot's screenshot";
    const double found = sum / n;
    std::printf("plot cursor at t = 0.5 s: drawn at x = %.2f px (%d columns), the figure's time axis puts it at %.2f px\n", found, n, expected);
    EXPECT_LE(n, 3) << "one thin line";
    EXPECT_NEAR(found, expected, 1.5);
  }

  const tr::Image img = tr::read_png(shot);
  ASSERT_EQ(img.width, ref.width);
  ASSERT_EQ(img.height, ref.height);
  // the same against the silhouettes at other instants: the match is of that instant, not of any pose
  auto iou_at = [&](double t) {
    const tr::Image o = r.draw(scene.silhouette(t, scene.camera(tr::find_camera(rs, "sagittal"), t, 640.0 / 360.0), "*"));
    long b = 0, e = 0;
    for (std::size_t p = 0; p < o.rgba.size() / 4; ++p) {
      const std::uint8_t* a = &img.rgba[4 * p];
      const bool fg = std::max({255 - a[0], 255 - a[1], 255 - a[2]}) > 24, fr = o.rgba[4 * p] > 127;
      b += fg && fr;
      e += fg || fr;
    }
    return static_cast<double>(b) / static_cast<double>(e);
  };
  const double iou_0 = iou_at(0.0), iou_1 = iou_at(1.0);
  long both = 0, either = 0, in_ref = 0, in_img = 0;
  for (std::size_t p = 0; p < static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height); ++p) {
    const std::uint8_t* a = &img.rgba[4 * p];
    const bool fg = std::max({255 - a[0], 255 - a[1], 255 - a[2]}) > 24;  // differs from the white background
    const bool fr = ref.rgba[4 * p] > 127;                                // white on black
    both += fg && fr;
    either += fg || fr;
    in_img += fg;
    in_ref += fr;
  }
  ASSERT_GT(in_ref, 1000) << "the silhouette shows the model";
  const double iou = static_cast<double>(both) / static_cast<double>(either);
  std::printf("viewer vs OSMesa silhouette at t = 0.5 s, camera sagittal: IoU %.4f (%ld and %ld pixels, %ld in both); "
              "against t = 0: %.4f, t = 1: %.4f; WebGL %s; %zu warnings\n",
              iou, in_img, in_ref, both, iou_0, iou_1, res.value("webgl", "?").c_str(), res.at("warnings").size());
  EXPECT_GE(iou, 0.9);
  EXPECT_GT(iou, iou_0);
  EXPECT_GT(iou, iou_1);
  if (!HasFailure()) fs::remove_all(d);
}
