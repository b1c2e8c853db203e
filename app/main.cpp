// talus: a headless visual experiment workbench for multibody biomechanics.
// Each subcommand lives with its module; main only wires them and maps errors to exit codes.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "io/cli_context.h"
#include "app/commands.h"
#include "check/check.h"
#include "io/errors.h"
#include "render/render.h"
#include "reports/report.h"

int main(int argc, char** argv) {
  CLI::App app{"talus " TALUS_VERSION
               ": run forward-dynamics experiment sets of multibody models, render them off-screen, "
               "report them as HTML and check them against earlier runs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("talus ") + TALUS_VERSION);
  talus::cli::Context ctx;
  talus::app::register_run_commands(app, ctx);  // run, merge, verify
  talus::render::register_cli(app, ctx);
  talus::reports::register_cli(app, ctx);
  talus::check::register_cli(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    if (rc == 0) return 0;
    return talus::kExitUsage;
  } catch (const talus::Error& e) {
    std::fprintf(stderr, "talus: error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "talus: internal error: %s\n", e.what());
    return talus::kExitSoftware;
  }
  return ctx.exit_code;
}
