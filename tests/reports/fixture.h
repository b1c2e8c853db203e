// A small but realistic run folder for the report tests (docs/LAYOUT.md): the ten cases of experiments/paper.json
// with synthetic time series (a damped swing of the foot about the ankle, a mediolateral drift whose
// sign and size depend on the joint model and the link length), model.json, manifest.json,
// cost.csv, findings.json and, optionally, rendered frames and a video.
#pragma once
#include <filesystem>
#include <string>

namespace talus::reports::testing {

struct FixtureOptions {
  int rows = 301;               // reporting instants per case (t = 0 .. 5 s)
  bool render = true;           // frames/*.png, frames/*-strip.png and video.webm
  std::string failed_case;      // "study/case" to mark as failed (no timeseries.csv)
  bool flip_ml_drift = false;   // classical drifts medially, modified laterally (finding 3 flips)
  bool write_findings = true;   // a findings.json written by hand (nine rows)
};

// writes the run folder `dir` (created; existing files overwritten)
void write_fixture(const std::filesystem::path& dir, const FixtureOptions& opt = {});

// the folder of the committed fixture files (tiny.webm)
std::filesystem::path fixture_source_dir();

}  // namespace talus::reports::testing
