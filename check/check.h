// Public interface of the regression checker, `talus check` (check/README.md).
#pragma once
#include "io/cli_context.h"

namespace talus::check {
// adds `talus check RUN_DIR --baseline BASE_DIR [--update]`
void register_cli(CLI::App& app, cli::Context& ctx);
}  // namespace talus::check
