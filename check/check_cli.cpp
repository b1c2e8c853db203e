// `talus check RUN_DIR --baseline BASE_DIR [--check-file FILE] [--update]` (issue 6).
// Exit codes: 0 same within tolerance, 1 differences, 2 usage or unreadable input.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "check/check.h"
#include "check/checker.h"

namespace talus::check {

namespace {
struct CliArgs {
  std::string run_dir, baseline_dir, check_file;
  bool update = false;
};
}  // namespace

void register_cli(CLI::App& app, cli::Context& ctx) {
  auto args = std::make_shared<CliArgs>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "compare a run folder with a baseline (time series, solver counters, images, video frames); "
      "--update writes the baseline");
  sub->footer(
      "Exit codes: 0 same within tolerance, 1 differences, 2 usage error or unreadable input.\n"
      "Writes RUN_DIR/check.json, RUN_DIR/check.html and RUN_DIR/check/ (actual/expected/diff images).\n"
      "With --update, writes or refreshes BASE_DIR from RUN_DIR instead, listing what changed.\n"
      "Tolerances and the check-file schema: check/README.md.");
  // RUN_DIR and --baseline are checked in the callback so that a usage error exits with 2
  sub->add_option("RUN_DIR", args->run_dir, "run folder to check (written by talus run)");
  sub->add_option("--baseline", args->baseline_dir, "baseline folder (written by talus check --update)");
  sub->add_option("--check-file", args->check_file, "JSON file overriding tolerances (see check/README.md)");
  sub->add_flag("--update", args->update, "write or refresh the baseline from RUN_DIR, listing what changed");
  sub->allow_extras();
  sub->callback([sub, args, &ctx]() {
    auto usage = [&](const std::string& why) {
      std::cerr << "talus check: usage error: " << why << "\n"
                << "usage: talus check RUN_DIR --baseline BASE_DIR [--check-file FILE] [--update]\n";
      ctx.exit_code = 2;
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
      ctx.exit_code = update_baseline(o).exit_code;
    } else {
      ctx.exit_code = run_check(o).exit_code;
    }
  });
}

}  // namespace talus::check
