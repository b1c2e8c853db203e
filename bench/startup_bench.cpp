// The light-start figures as whole processes (README "Benchmarks"): the median wall time of
// `talus --help` and of one 5-s case with --no-render --no-cost, each run REPETITIONS times, and
// the share of the case's process that is the simulation (the manifest's wall_s). Targets:
// --help <= 15 ms, the case <= 0.15 s. Prints figures; asserts nothing.
//   build/bench/startup_bench [TALUS] [REPETITIONS]
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/data_dir.h"
#include "io/io.h"

extern char** environ;

namespace {

double run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", 0x1 /*O_WRONLY*/, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", 0x1, 0);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  posix_spawn_file_actions_destroy(&fa);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? s : -1;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string talus = argc > 1 ? argv[1] : (fs::path(argv[0]).parent_path().parent_path() / "talus").string();
  const int n = argc > 2 ? std::max(1, std::atoi(argv[2])) : 11;
  const std::string exp = argc > 3 ? argv[3] : (talus::io::data_dir() / "experiments/paper.json").string();
  // the single case timed: the experiment's first case (argv[4] to choose another)
  std::string first_case;
  if (argc > 4) {
    first_case = argv[4];
  } else {
    const auto e = nlohmann::json::parse(talus::io::read_file(exp));
    first_case = e["studies"][0]["id"].get<std::string>() + "/" + e["studies"][0]["cases"][0]["id"].get<std::string>();
  }
  const fs::path out = fs::temp_directory_path() / ("talus-startup-bench-" + std::to_string(::getpid()));
  std::vector<double> help, one, sim;
  for (int k = 0; k < n; ++k) {
    help.push_back(run({talus, "--help"}));
    fs::remove_all(out);
    one.push_back(run({talus, "run", exp, "--case", first_case, "--no-render", "--no-cost", "--jobs", "1",
                       "--out", out.string(), "--log-level", "warn"}));
    const auto m = nlohmann::json::parse(talus::io::read_file(out / "manifest.json"));
    sim.push_back(m["cases"][0]["wall_s"].get<double>());
  }
  fs::remove_all(out);
  std::printf("talus --help:                                  median %.1f ms over %d runs (target <= 15 ms)\n", 1e3 * median(help), n);
  std::printf("one 5-s case, --no-render --no-cost (process): median %.3f s (target <= 0.15 s)\n", median(one));
  std::printf("  of which simulation and outputs in memory:   median %.3f s (manifest wall_s)\n", median(sim));
  std::printf("  the rest (load, validate, write, report, publish, process start): %.3f s\n", median(one) - median(sim));
  return 0;
}
