// The light-start figures as whole processes (README "Benchmarks", "Design notes: a light start"):
// the median wall time of `talus --help` and of one 5-s case with --no-render --no-cost (one job),
// each run REPETITIONS times, with the case's breakdown from `talus run --timings` (the medians of
// each phase: cli, load, validate, modules, simulate, write, findings, render, report, publish; the
// process's start and exit are what the whole process takes beyond main). Also the CPU time of
// each (user + system: on a busy machine wall times wait for a core) and the shared objects the
// dynamic loader maps for talus. Targets: --help <= 15 ms, the case <= 0.15 s. Prints figures;
// asserts nothing.
//   build/bench/startup_bench [TALUS] [REPETITIONS] [EXPERIMENT] [STUDY/CASE]
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/timing.h"
#include "io/data_dir.h"
#include "io/io.h"

extern char** environ;

namespace {

using talus::bench::median;

struct Timed {
  double wall_s = -1, cpu_s = -1;  // -1: the command failed
};

// runs args with stdout to /dev/null and stderr to `err` (or /dev/null)
Timed run(const std::vector<std::string>& args, const std::string& err = "/dev/null") {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  Timed t;
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return t;
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return t;
  t.wall_s = wall;
  t.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return t;
}


struct Phase {
  std::string name;
  double wall, cpu;
};

// "talus: timings (s): cli 0.0001/0.0001 load 0.002/0.002 ... main 0.09/0.08" (talus run
// --timings: wall/CPU per phase), in order
std::vector<Phase> parse_timings(const std::string& text) {
  std::vector<Phase> out;
  const std::string key = "talus: timings (s):";
  const size_t at = text.rfind(key);
  if (at == std::string::npos) return out;
  std::istringstream in(text.substr(at + key.size(), text.find('\n', at) - at - key.size()));
  std::string name, pair;
  while (in >> name >> pair) {
    const size_t slash = pair.find('/');
    if (slash == std::string::npos) break;
    out.push_back({name, std::atof(pair.substr(0, slash).c_str()), std::atof(pair.substr(slash + 1).c_str())});
  }
  return out;
}

// the shared objects the dynamic loader maps for the program at its start (what ldd lists)
int mapped_libraries(const std::string& program) {
  const std::string cmd = "LD_TRACE_LOADED_OBJECTS=1 '" + program + "' 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  int lines = 0;
  for (int c; (c = std::fgetc(p)) != EOF;) lines += c == '\n';
  return ::pclose(p) == 0 ? lines : -1;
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
  const fs::path scratch = fs::temp_directory_path() / ("talus-startup-bench-" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  const fs::path out = scratch / "run", err = scratch / "stderr.txt";
  std::vector<double> help, help_cpu, one, one_cpu, main_s, main_cpu;
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> phases, phases_cpu;
  int failed = 0;
  bool timings = true;
  for (int k = 0; k < n; ++k) {
    const Timed h = run({talus, "--help"});
    fs::remove_all(out);
    std::vector<std::string> args = {talus, "run", exp, "--case", first_case, "--no-render", "--no-cost", "--jobs", "1",
                                     "--out", out.string(), "--log-level", "warn", "--no-progress"};
    if (timings) args.push_back("--timings");
    Timed c = run(args, err.string());
    if (c.wall_s < 0 && timings && k == 0) {  // a talus from before --timings: the totals alone
      timings = false;
      args.pop_back();
      fs::remove_all(out);
      c = run(args, err.string());
    }
    if (h.wall_s < 0 || c.wall_s < 0) {
      ++failed;
      continue;
    }
    help.push_back(h.wall_s);
    help_cpu.push_back(h.cpu_s);
    one.push_back(c.wall_s);
    one_cpu.push_back(c.cpu_s);
    for (const Phase& p : parse_timings(talus::io::read_file(err))) {
      if (p.name == "main") {
        main_s.push_back(p.wall);
        main_cpu.push_back(p.cpu);
        continue;
      }
      if (!phases.count(p.name)) order.push_back(p.name);
      phases[p.name].push_back(p.wall);
      phases_cpu[p.name].push_back(p.cpu);
    }
  }
  fs::remove_all(scratch);
  if (help.empty()) {
    std::fprintf(stderr, "startup_bench: every run of %s failed\n", talus.c_str());
    return 1;
  }
  const int runs = static_cast<int>(help.size());
  std::printf("talus: %s; %d shared objects mapped at start (ldd)\n", talus.c_str(), mapped_libraries(talus));
  std::printf("talus --help:                                  median %6.1f ms wall, %6.1f ms CPU, over %d runs (target <= 15 ms)\n",
              1e3 * median(help), 1e3 * median(help_cpu), runs);
  std::printf("one 5-s case, --no-render --no-cost (process): median %6.3f s wall, %6.3f s CPU (target <= 0.15 s), case %s\n",
              median(one), median(one_cpu), first_case.c_str());
  if (!timings) {
    std::printf("  (no breakdown: this talus has no run --timings)\n");
  } else {
    std::printf("  breakdown (medians, s; talus run --timings):  %8s %8s\n", "wall", "CPU");
    std::printf("    %-40s %8.4f %8.4f\n", "process start and exit (beyond main)", median(one) - median(main_s),
                median(one_cpu) - median(main_cpu));
    for (const std::string& name : order)
      std::printf("    %-40s %8.4f %8.4f\n", name.c_str(), median(phases[name]), median(phases_cpu[name]));
    std::printf("    %-40s %8.4f %8.4f\n", "main, in all", median(main_s), median(main_cpu));
  }
  if (failed) std::printf("  (%d of %d repetitions failed and are left out)\n", failed, n);
  return 0;
}
