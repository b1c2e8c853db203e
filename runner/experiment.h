// Experiment files: studies and cases as overrides of one model (README "Experiment file").
// load_experiment validates the experiment and every case's overridden model before any work,
// reporting every error at once.
#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/cvode_integrator.h"
#include "runner/json_reader.h"
#include "runner/sweep.h"

namespace talus::runner {

struct CaseSpec {
  std::string study, id, label;
  double horizon_s = 5.0;
  double report_step_s = 1e-3;
  core::SolverSettings solver;
  std::string coordinates_where;      // file:line:col of the "coordinates" that set solver.coordinates
  double baumgarte_alpha = 5.0, baumgarte_beta = 5.0;
  double euler_stabilization = 100.0;  // 1/s
  json model;                         // the model object after this case's overrides
  // a sweep's case (runner/sweep.h): its sample, factor ("" without factors) and parameter values
  long sample = -1;
  std::string factor;
  std::vector<json> parameters;       // in the order of the sweep's parameters
  int varied = -1;                    // one_at_a_time: the parameter moved from the base
  bool keep_series = true;            // writes timeseries.csv, timeseries.sto and poses.csv
  // without them (a sweep's keep_series "none"), the columns the experiment's figures plot, which
  // the case keeps decimated in timeseries.csv (docs/sweeps.md); null or empty: none
  std::shared_ptr<const std::vector<std::string>> figure_columns;
  bool render = true;                 // rendered by talus run (the manifest's "render": false otherwise)
  std::string dir() const { return study + "/" + id; }
};

struct StudySpec {
  std::string id, title;
  std::vector<CaseSpec> cases;
  std::shared_ptr<const sweep::Spec> sweep;  // null: the cases are written out in the file
  size_t samples = 0;                        // a sweep's number of samples
};

struct Experiment {
  std::filesystem::path file;
  std::string text;     // verbatim
  std::string sha256;   // of text
  std::string name;
  io::JsonDoc doc, model_doc;
  std::vector<StudySpec> studies;
  json render;          // the "render" object, or null
  json claims;          // the "claims" list (runner/claims.h), or null
  json figures;         // the "figures" list (checked by the report, reports/figure_spec.h), or null
  json report;          // the "report" object (section texts), or null
  std::vector<double> cost_horizons_s;
  std::vector<std::string> cost_studies;
  // what is valid but probably not meant ("file:line:col: ..."), for the log: a claim naming a case
  // that no study has (it will be "not evaluated")
  std::vector<std::string> warnings;
  std::vector<const CaseSpec*> all_cases() const;
};

Experiment load_experiment(const std::filesystem::path& file);

// where an override key points in `model` (README "Overrides"): a JSON pointer "/a/0/b" (RFC 6901,
// "~1" for '/' and "~0" for '~'), or the same path without the leading '/' in which a segment at an
// array may also be the "name" of one of its objects ("joints/hinge/axis_i/tilt_deg/y"). Every
// segment but the last must exist; the last may be a new key of an object. Returns the pointer
// with array indices, or nullopt with `why`.
std::optional<Pointer> resolve_override(const json& model, const std::string& key, std::string& why);
// sets the value there (null removes the key); false with `why` if the key does not resolve
bool apply_override(json& model, const std::string& key, const json& value, std::string& why);

}  // namespace talus::runner
