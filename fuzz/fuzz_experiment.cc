// libFuzzer target: arbitrary bytes as an experiment file, through the whole experiment
// validation (studies, cases, settings, overrides applied to the shipped model, every case's
// model built) and the limit estimate. Any input must end in an experiment or a typed talus
// error (bad data, missing input), never a crash, a hang or another exception.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "io/io.h"
#include "runner/experiment.h"
#include "runner/limits.h"
#include "runner/run.h"

namespace fs = std::filesystem;

namespace {
// a folder holding the input as exp.json beside models/ (the repository's), so that the seeds'
// relative "model" paths resolve
const fs::path& folder() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("talus-fuzz-experiment-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::error_code ec;
    fs::create_directory_symlink(fs::path(TALUS_FUZZ_SOURCE_DIR) / "experiments" / "models", d / "models", ec);
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = folder() / "exp.json";
  talus::io::write_file(file, std::string(reinterpret_cast<const char*>(data), size));
  try {
    const talus::runner::Experiment ex = talus::runner::load_experiment(file);
    talus::runner::RunOptions opt;
    talus::runner::RunLimits limits;
    limits.max_disk_bytes = 1;  // only the estimate, never the free space of this machine
    talus::runner::check_limits(talus::runner::select_cases(ex, opt), limits, folder());
  } catch (const talus::ConfigError&) {
  } catch (const talus::LimitError&) {
  } catch (const talus::MissingInputError&) {
  }
  return 0;
}
