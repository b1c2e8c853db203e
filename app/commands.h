// Subcommands that orchestrate several modules: run (simulate, render, report), merge, verify.
#pragma once
#include "io/cli_context.h"

namespace talus::app {
void register_run_commands(CLI::App& app, cli::Context& ctx);
}
