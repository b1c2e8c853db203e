// The experiment file's "render" object, validated and with its defaults filled in. Every key is
// optional; unknown keys are rejected with their JSON path ("<file>: /render/<key>: ...").
//   width, height       snapshot and strip size in pixels, 16..8192 (1280 x 720)
//   msaa                1 | 2 | 4 | 8 samples (4)
//   cameras             names among sagittal, frontal, transverse, oblique (["sagittal","oblique"])
//   snapshot_times_s    times of the snapshots, s >= 0 (0, 0.1, ..., 1.0); later than the poses: skipped
//   strip               also one ghosted composite of the snapshot times per camera (true)
//   overlay             ImGui text: case, time, latitude/longitude (true)
//   trail               the main foot's centre-of-mass trail up to the frame's time (true)
//   placement           mesh placement file, relative to the source tree (assets/meshes/placement.json)
//   video               false, or {enabled (true), format "webm"|"mp4" ("webm"), fps 1..240 (30),
//                       slowdown 1..100 (1: real time), width, height even (640 x 360: keeps the
//                       paper set's 1500 frames within a minute on two cores), camera ("oblique")}
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace talus::render {

struct VideoSettings {
  bool enabled = true;
  std::string format = "webm";  // webm (VP9) | mp4 (H.264)
  int fps = 30;
  double slowdown = 1;          // video seconds per simulated second
  int width = 640, height = 360;
  std::string camera = "oblique";
};

struct RenderSettings {
  int width = 1280, height = 720;
  int msaa = 4;
  std::vector<std::string> cameras{"sagittal", "oblique"};
  std::vector<double> snapshot_times_s{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  bool strip = true;    // composite of the snapshot times, ghosted, per camera
  bool overlay = true;
  bool trail = true;
  std::filesystem::path placement;  // empty = <source>/assets/meshes/placement.json
  VideoSettings video;
};

// throws ConfigError "<file>: /render/<key>: expected X, got Y"; null = all defaults
RenderSettings parse_settings(const nlohmann::json& j, const std::string& file);
std::filesystem::path default_placement();

}  // namespace talus::render
