// placeholder until the report lands (issue 5)
#include <CLI/CLI.hpp>
#include "io/errors.h"
#include "reports/report.h"
namespace talus::reports {
void write_report(const std::filesystem::path&) { throw Error("the report is not built yet"); }
void register_cli(CLI::App&, cli::Context&) {}
}  // namespace talus::reports
