// PNG files of RGBA images (libpng), written through a temporary file and a rename.
#pragma once
#include <filesystem>
#include <string>

#include "render/gl_renderer.h"

namespace talus::render {

std::string encode_png(const Image& img, int compression = 6);  // the bytes of a PNG file
void write_png(const std::filesystem::path& path, const Image& img, int compression = 6);  // IoError
Image read_png(const std::filesystem::path& path);  // MissingInputError / MeshError-free: Error naming the path

}  // namespace talus::render
