// The regression checker behind `talus check` (issue 6), callable without the talus binary.
//
// run_check compares a run folder with a baseline folder (docs/LAYOUT.md):
//  - time series: every column of every case's timeseries.csv on the shared reporting instants,
//    pass if |a - b| <= atol + rtol |b|, tolerances by column class (see Tolerances);
//  - solver counters and cost entries of manifest.json: relative change > warn warns, > fail fails;
//  - images: every PNG under a case folder and sampled frames of its video.webm / video.mp4;
//  - missing or extra cases, files and columns are differences;
// and writes RUN_DIR/check.json, RUN_DIR/check.html and RUN_DIR/check/ (image triplets).
// update_baseline copies the comparable files of a run into the baseline folder, atomically.
#pragma once
#include <filesystem>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace talus::check {

// --- settings (defaults, or a check file) -------------------------------------------------
// Column classes of timeseries.csv: positions (x,y,z), velocities (vx,vy,vz), accelerations
// (ax,ay,az), angles (*_deg), energy (energy,kinetic,potential,energy_balance, *_J, *_W),
// diagnostics (constraint_norm, euler_norm_dev), moments (*_N_m), other (anything else).
std::string column_class(const std::string& column);

struct TolOverride {
  std::optional<double> rtol, atol;
};
struct Settings {
  // time series: default rtol/atol = solver_factor x the baseline case's solver rtol/atol,
  // at least rtol_floor/atol_floor; diagnostics: rtol 0, atol = max(solver_factor x atol, diagnostics_atol)
  double solver_factor = 100.0;
  double rtol_floor = 1e-12;
  double atol_floor = 1e-12;
  double diagnostics_atol = 1e-9;
  double time_match = 1e-12;  // |t_a - t_b| within this: the same reporting instant
  std::map<std::string, TolOverride> classes;  // by class name
  std::map<std::string, TolOverride> columns;  // by column name (wins over its class)
  // counters (relative change |a-b|/|b|)
  double counter_warn = 0.10;
  double counter_fail = 0.25;
  // images
  int channel_tolerance = 4;         // of 255
  double max_bad_fraction = 0.005;   // fail above this fraction of bad pixels
  int video_frames = 5;              // evenly spaced frames decoded per video
};
// parses a check file (JSON). Unknown keys and bad values throw ConfigError naming the file and
// the JSON path. Schema: docs in check/README.md.
Settings load_settings(const std::filesystem::path& file);
Settings parse_settings(const nlohmann::json& root, const std::string& file);

struct Tolerance {
  double rtol = 0, atol = 0;
  std::string cls;
};
// the tolerance of `column` for a baseline case solved with `solver_rtol`, `solver_atol`
Tolerance tolerance_for(const Settings& s, const std::string& column, double solver_rtol, double solver_atol);

// --- results ------------------------------------------------------------------------------
struct Difference {
  std::string severity;  // "fail" | "warn" | "info"
  std::string kind;      // missing_case, extra_case, missing_file, extra_file, missing_column, extra_column,
                         // value, instants, status, counter, cost, missing_counter, image, image_size,
                         // video_frames, model, manifest
  std::string case_id;   // "study/case", empty for the run as a whole
  std::string file;      // relative to the run folder
  std::string column;    // column, counter or JSON pointer
  std::optional<double> time, a, b, abs_diff, allowed;
  std::optional<long long> bad_pixels, total_pixels;
  std::optional<int> frame;  // video frame index
  double score = 0;          // deviation / allowed (>1 fails); ranks the worst item
  std::string message;       // one line naming file, case, column and time or pixel counts
};

struct ColumnReport {
  std::string case_id, file, column, cls;
  double rtol = 0, atol = 0;
  long long compared = 0, violations = 0;
  // the worst instant (largest |a-b| / allowed)
  double time = 0, a = 0, b = 0, abs_diff = 0, allowed = 0, ratio = 0;
  bool pass = true;
};

struct ImageReport {
  std::string case_id, file;
  int frame = -1;  // video frame index, -1 for a PNG
  int width = 0, height = 0;
  long long bad = 0, total = 0;
  int max_channel_diff = 0;
  bool pass = true;
  std::string actual, expected, diff;  // written PNGs, relative to the run folder (empty if none)
};

struct CaseReport {
  std::string case_id;
  std::string status;  // pass | warn | fail
  std::string worst;   // one line
};

struct Options {
  std::filesystem::path run_dir, baseline_dir;
  std::optional<std::filesystem::path> check_file;
  bool write_outputs = true;  // check.json, check.html, check/
  std::ostream* out = nullptr;  // summary (default std::cout)
  std::ostream* err = nullptr;  // errors (default std::cerr)
};

struct Result {
  int exit_code = 0;     // 0 same within tolerance, 1 differences, 2 usage or unreadable input
  std::string error;     // the message when exit_code == 2
  std::vector<Difference> differences;
  std::vector<ColumnReport> columns;
  std::vector<ImageReport> images;
  std::vector<CaseReport> cases;
  int fails() const;
  int warnings() const;
};

Result run_check(const Options& options);
// the machine-readable report (what check.json holds)
nlohmann::json to_json(const Result& r, const Options& options);

struct UpdateResult {
  int exit_code = 0;  // 0 written, 2 usage or unreadable input or failed write
  std::string error;
  std::vector<std::string> added, changed, removed, unchanged;  // baseline-relative paths
};
UpdateResult update_baseline(const Options& options);

}  // namespace talus::check
