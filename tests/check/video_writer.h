// Test helper: writes RGBA frames as an MPEG-4 part 2 video in an .mp4 file (libavcodec), high quality.
#pragma once
#include <filesystem>
#include <vector>

#include "check/image.h"

namespace talus::check::testing {
void write_mp4(const std::filesystem::path& path, const std::vector<Image>& frames, int fps = 10);
}
