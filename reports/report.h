// Public interface of the HTML report (docs/report.md).
#pragma once
#include <filesystem>

#include "io/cli_context.h"

namespace talus::reports {
// Writes index.html, figures/*.svg and figures/*.csv into run_dir from the saved results only.
void write_report(const std::filesystem::path& run_dir);
// adds `talus report RUN_DIR`
void register_cli(CLI::App& app, cli::Context& ctx);
}  // namespace talus::reports
