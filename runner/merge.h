// Assembling shard run folders (talus run --shard K/N) into one run folder.
#pragma once
#include <filesystem>
#include <vector>

#include "runner/run.h"

namespace talus::runner {
// copies every case of the shards into `dir` (an empty staging folder), merges their manifests,
// cost entries and logs in experiment order, and recomputes findings.json from the data.
// The shards must come from the same experiment file (same SHA-256) and must not overlap.
RunSummary merge_runs(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& dir);
}  // namespace talus::runner
