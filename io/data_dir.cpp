#include "io/data_dir.h"

#include <cstdlib>
#include <system_error>

namespace talus::io {

std::filesystem::path data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("TALUS_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  // P/bin/talus -> P/share/talus; build/talus, build/tests/x/y -> build/share/talus
  for (fs::path d = exe.parent_path(); !d.empty(); d = d.parent_path()) {
    for (const fs::path& c : {d / "share" / "talus", d.parent_path() / "share" / "talus"})
      if (fs::is_directory(c / "experiments", ec)) return c;
    if (d == d.root_path()) break;
  }
  return {};
}

}  // namespace talus::io
