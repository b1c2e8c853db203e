// Where talus finds its data (experiments, meshes): $TALUS_DATA_DIR, else the first
// share/talus/ beside or above the running executable. An installed talus (P/bin/talus) finds
// P/share/talus (cmake --install); a build tree gets build/share/talus linking to the sources
// (CMakeLists.txt). No source folder is compiled into the program.
#pragma once
#include <filesystem>

namespace talus::io {

// the data folder; ConfigError-free: returns an empty path when none is found
std::filesystem::path data_dir();

}  // namespace talus::io
