#include "render/png_io.h"

#include <png.h>

#include <cstring>

#include "io/errors.h"
#include "io/io.h"

namespace talus::render {

std::string encode_png(const Image& img, int compression) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) throw Error("png: out of memory");
  std::string out;
  std::vector<png_bytep> rows(static_cast<size_t>(img.height));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("png: encoding failed");
  }
  png_set_write_fn(png, &out, [](png_structp p, png_bytep data, png_size_t n) {
    static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
  }, nullptr);
  png_set_compression_level(png, compression);
  // the images are opaque: store RGB (smaller), no time chunk (same pixels, same bytes)
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_filler(png, 0, PNG_FILLER_AFTER);  // input rows are RGBA: drop A
  for (int y = 0; y < img.height; ++y)
    rows[static_cast<size_t>(y)] = const_cast<png_bytep>(img.rgba.data() + static_cast<size_t>(y) * static_cast<size_t>(img.width) * 4);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_png(const std::filesystem::path& path, const Image& img, int compression) {
  io::write_file(path, encode_png(img, compression));
}

Image read_png(const std::filesystem::path& path) {
  const std::string bytes = io::read_file(path);
  png_image im;
  std::memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&im, bytes.data(), bytes.size()))
    throw Error(path.string() + ": not a readable PNG: " + im.message);
  im.format = PNG_FORMAT_RGBA;
  Image img;
  img.width = static_cast<int>(im.width);
  img.height = static_cast<int>(im.height);
  img.rgba.resize(PNG_IMAGE_SIZE(im));
  if (!png_image_finish_read(&im, nullptr, img.rgba.data(), 0, nullptr)) {
    png_image_free(&im);
    throw Error(path.string() + ": PNG decoding failed: " + im.message);
  }
  return img;
}

}  // namespace talus::render
