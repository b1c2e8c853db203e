// libFuzzer target: arbitrary bytes as the manifest.json of a shard given to `talus merge` (and
// so to `talus verify`'s reader, which merge runs first). Any input must end in a merged run or a
// typed talus error (bad data 65, usage 64, missing input 66), never a crash or another exception,
// and nothing may be written outside the output folder.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "io/io.h"
#include "runner/merge.h"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path root = fs::temp_directory_path() / ("talus-fuzz-merge-" + std::to_string(::getpid()));
  static const bool ready = [] {
    // a small shard: one case folder with one file
    fs::remove_all(root);
    talus::io::write_file(root / "shard" / "experiment.json", "{}\n");
    talus::io::write_file(root / "shard" / "study-a" / "case-1" / "model.json", "{}\n");
    return true;
  }();
  (void)ready;
  const fs::path out = root / "out";
  std::error_code ec;
  fs::remove_all(out, ec);
  fs::create_directories(out);
  talus::io::write_file(root / "shard" / "manifest.json", std::string(reinterpret_cast<const char*>(data), size));
  try {
    talus::runner::merge_runs({root / "shard"}, out);
  } catch (const talus::ConfigError&) {
  } catch (const talus::UsageError&) {
  } catch (const talus::MissingInputError&) {
  }
  // confinement: the shard's folder holds only what the setup wrote and manifest.json
  for (const auto& e : fs::recursive_directory_iterator(root / "shard")) {
    const std::string rel = e.path().lexically_relative(root / "shard").generic_string();
    if (rel != "experiment.json" && rel != "study-a" && rel != "study-a/case-1" &&
        rel != "study-a/case-1/model.json" && rel != "manifest.json")
      __builtin_trap();
  }
  return 0;
}
