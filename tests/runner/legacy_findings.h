// The paper's nine findings as they were evaluated in C++ before claims became data (the
// "claims" of experiments/paper.json): kept in the tests as an independent formulation that the
// declared claims must reproduce, verdicts and numbers alike.
#pragma once
#include <filesystem>

#include <nlohmann/json.hpp>

namespace talus::testing::legacy {
// {"findings": [{"id", "statement", "verdict": "confirmed" | "not confirmed" | "not evaluated",
//                "numbers": {...}, "detail"}]}
nlohmann::json evaluate_findings(const std::filesystem::path& run_dir);
}  // namespace talus::testing::legacy
