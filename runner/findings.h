// SPEC §6's nine findings of the paper, evaluated from a run folder's saved results
// (timeseries.csv of each case and cost.csv). Each verdict is computed from the numbers.
#pragma once
#include <filesystem>

#include <nlohmann/json.hpp>

namespace talus::runner {
// {"findings": [{"id", "statement", "verdict": "confirmed" | "not confirmed" | "not evaluated",
//                "numbers": {...}, "detail"}]}
nlohmann::json evaluate_findings(const std::filesystem::path& run_dir);
}  // namespace talus::runner
