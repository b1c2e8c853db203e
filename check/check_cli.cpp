// placeholder until the checker lands (issue 6)
#include <CLI/CLI.hpp>
#include "check/check.h"
namespace talus::check {
void register_cli(CLI::App&, cli::Context&) {}
}  // namespace talus::check
