// `talus check RUN_DIR --baseline BASE_DIR [--check-file FILE] [--update [--verbose]]`.
// Exit codes: 0 same within tolerance, 1 differences, 64 usage, 65 bad data, 66 missing input,
// 73 a baseline folder that is not talus's, 74 write error (README "Exit codes").
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "check/check.h"
#include "check/checker.h"
#include "io/errors.h"

namespace talus::check {

namespace {
struct CliArgs {
  std::string run_dir, baseline_dir, check_file;
  bool update = false, verbose = false;
};
}  // namespace

void register_cli(CLI::App& app, cli::Context& ctx) {
  auto args = std::make_shared<CliArgs>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "compare a run folder with a baseline (time series, solver counters, images, video frames); "
      "--update writes the baseline");
  sub->footer(
      "Exit codes: 0 same within tolerance (or only declared intended changes), 1 differences, 64 usage error,\n"
      "65 bad data (check file, manifest, CSV), 66 missing input, 73 --update: BASE_DIR is not a talus folder, 74 write error.\n"
      "Writes RUN_DIR/.check/: check.json, check.html and actual/expected/diff images.\n"
      "With --update, writes or refreshes BASE_DIR from RUN_DIR instead (only an empty, new or talus folder).\n"
      "Tolerances and the check-file schema: check/README.md.");
  // RUN_DIR and --baseline are checked in the callback, to name what is missing
  sub->add_option("RUN_DIR", args->run_dir, "run folder to check (written by talus run)");
  sub->add_option("--baseline", args->baseline_dir, "baseline folder (written by talus check --update)");
  sub->add_option("--check-file", args->check_file, "JSON file overriding tolerances (see check/README.md)");
  sub->add_flag("--update", args->update, "write or refresh the baseline from RUN_DIR, counting what changed by file kind");
  sub->add_flag("--verbose", args->verbose, "with --update: list every added, changed and removed file");
  sub->allow_extras();
  sub->callback([sub, args, &ctx]() {
    auto usage = [&](const std::string& why) {
      std::cerr << "talus check: usage error: " << why << "\n"
                << "usage: talus check RUN_DIR --baseline BASE_DIR [--check-file FILE] [--update [--verbose]]\n";
      ctx.exit_code = kExitUsage;
    };
    if (!sub->remaining().empty()) return usage("unexpected argument '" + sub->remaining().front() + "'");
    if (args->run_dir.empty()) return usage("RUN_DIR is required");
    if (args->baseline_dir.empty()) return usage("--baseline BASE_DIR is required");
    Options o;
    o.run_dir = args->run_dir;
    o.baseline_dir = args->baseline_dir;
    if (!args->check_file.empty()) o.check_file = args->check_file;
    if (args->update) {
      if (o.check_file) return usage("--check-file has no effect with --update");
      o.verbose = args->verbose;
      ctx.exit_code = update_baseline(o).exit_code;
    } else {
      if (args->verbose) return usage("--verbose is for --update");
      ctx.exit_code = run_check(o).exit_code;
    }
  });
}

}  // namespace talus::check
