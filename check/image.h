// Images for the regression checker: PNG decoding/encoding (libpng), sampled video frames
// (libavformat/libavcodec/libswscale), and the per-pixel comparison rule.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace talus::check {

// 8-bit RGBA, rows top to bottom, no padding: pixels.size() == width * height * 4
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

// decodes any PNG (palette, grey, 16-bit, with or without alpha) to RGBA8;
// throws MissingInputError (missing/unreadable) or ConfigError (not a PNG) naming the path
Image read_png(const std::filesystem::path& path);
// encodes RGBA8 as PNG bytes (deterministic: same pixels, same bytes)
std::string encode_png(const Image& image);

// number of decoded frames of the first video stream; throws MissingInputError/ConfigError naming the path
int count_video_frames(const std::filesystem::path& path);
// decodes the frames with the given indices (ascending, 0-based) to RGBA8 (alpha 255);
// indices past the end are left out of the result
std::vector<Image> decode_video_frames(const std::filesystem::path& path, const std::vector<int>& indices);
// one pass over a video: `n` evenly spaced frames (chosen from the packet count), decoded, and
// the number of frames the decoder produced
struct VideoSample {
  int frame_count = 0;
  std::vector<int> indices;   // of the frames in `frames`
  std::vector<Image> frames;
};
VideoSample sample_video(const std::filesystem::path& path, int n);
// `n` evenly spaced indices in [0, count): first and last included, all when count <= n
std::vector<int> sample_indices(int count, int n);

// per-pixel rule: a pixel is bad if any channel differs by more than `channel_tolerance` (0..255)
struct PixelStats {
  bool same_size = false;
  long long bad = 0;     // bad pixels (all of them when the sizes differ)
  long long total = 0;   // pixels of the expected image
  int max_channel_diff = 0;
  double bad_fraction() const { return total > 0 ? static_cast<double>(bad) / static_cast<double>(total) : 0.0; }
};
PixelStats compare_pixels(const Image& actual, const Image& expected, int channel_tolerance);
// visual diff: dimmed grey expected image, bad pixels red, changed-but-tolerated pixels yellow
Image diff_image(const Image& actual, const Image& expected, int channel_tolerance);

}  // namespace talus::check
