// A synthetic run folder for the renderer's tests, bench and demos (no physics: written by hand):
// analytic motion, the foot and toes turning about the talocrural axis s_j through P by
// theta(t) = 0.6 sin(pi t / 2) + 0.2 t (rad), the leg fixed. Follows docs/LAYOUT.md.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace talus::render::synthetic {

struct FixtureCase {
  std::string study = "free-motion", name = "modified";
  double link_length = 0.0417;  // 0 = classical universal joint
};

// writes manifest.json (with render_settings), and per case model.json, poses.csv, timeseries.csv
void write_fixture(const std::filesystem::path& dir, const nlohmann::json& render_settings, double horizon_s = 1.0,
                   double step_s = 0.001, const std::vector<FixtureCase>& cases = {FixtureCase{}});

double fixture_angle(double t);

}  // namespace talus::render::synthetic
