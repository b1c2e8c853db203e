// PNG and video decoding for `talus check` (see image.h).
#include "check/image.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>

#include <png.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libswscale/swscale.h>
}

#include "io/errors.h"

namespace talus::check {
namespace fs = std::filesystem;

// --- PNG ----------------------------------------------------------------------
Image read_png(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MissingInputError(path.string() + ": cannot open image");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw MissingInputError(path.string() + ": cannot read image");

  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size())) {
    std::string why = img.message;
    png_image_free(&img);
    throw ConfigError(path.string() + ": not a readable PNG (" + why + ")");
  }
  img.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.pixels.resize(static_cast<size_t>(PNG_IMAGE_SIZE(img)));
  if (!png_image_finish_read(&img, nullptr, out.pixels.data(), 0, nullptr)) {
    std::string why = img.message;
    png_image_free(&img);
    throw ConfigError(path.string() + ": corrupt PNG (" + why + ")");
  }
  return out;
}

std::string encode_png(const Image& image) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(image.width);
  img.height = static_cast<png_uint_32>(image.height);
  img.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&img, nullptr, &size, 0, image.pixels.data(), 0, nullptr))
    throw Error(std::string("PNG encoding failed: ") + img.message);
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&img, out.data(), &size, 0, image.pixels.data(), 0, nullptr))
    throw Error(std::string("PNG encoding failed: ") + img.message);
  out.resize(size);
  return out;
}

// --- video --------------------------------------------------------------------
namespace {
struct FormatCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct CodecFreer {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameFreer {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFreer {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsFreer {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

std::string av_message(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

// Walks every decoded frame of the first video stream, calling on_frame(index, frame);
// on_frame returns false to stop early. Returns the number of frames seen.
template <class F>
int decode_frames(const fs::path& path, F&& on_frame) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw MissingInputError(path.string() + ": cannot open video");
  AVFormatContext* raw = nullptr;
  int err = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (err < 0) throw ConfigError(path.string() + ": cannot open video (" + av_message(err) + ")");
  std::unique_ptr<AVFormatContext, FormatCloser> fmt(raw);
  if ((err = avformat_find_stream_info(fmt.get(), nullptr)) < 0)
    throw ConfigError(path.string() + ": no stream information (" + av_message(err) + ")");
  const AVCodec* codec = nullptr;
  int stream = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (stream < 0 || codec == nullptr) throw ConfigError(path.string() + ": no decodable video stream");
  std::unique_ptr<AVCodecContext, CodecFreer> dec(avcodec_alloc_context3(codec));
  if (!dec) throw Error("out of memory decoding " + path.string());
  avcodec_parameters_to_context(dec.get(), fmt->streams[stream]->codecpar);
  dec->thread_count = 1;  // the same frames whatever the machine
  if ((err = avcodec_open2(dec.get(), codec, nullptr)) < 0)
    throw ConfigError(path.string() + ": cannot open decoder (" + av_message(err) + ")");
  std::unique_ptr<AVFrame, FrameFreer> frame(av_frame_alloc());
  std::unique_ptr<AVPacket, PacketFreer> pkt(av_packet_alloc());
  int index = 0;
  bool stop = false;
  auto drain = [&]() {
    while (!stop) {
      int r = avcodec_receive_frame(dec.get(), frame.get());
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) throw ConfigError(path.string() + ": frame " + std::to_string(index) + " does not decode (" + av_message(r) + ")");
      if (!on_frame(index, frame.get())) stop = true;
      ++index;
      av_frame_unref(frame.get());
    }
  };
  while (!stop && av_read_frame(fmt.get(), pkt.get()) >= 0) {
    if (pkt->stream_index == stream) {
      int r = avcodec_send_packet(dec.get(), pkt.get());
      if (r < 0 && r != AVERROR(EAGAIN))
        throw ConfigError(path.string() + ": corrupt packet near frame " + std::to_string(index) + " (" + av_message(r) + ")");
      drain();
    }
    av_packet_unref(pkt.get());
  }
  if (!stop) {
    avcodec_send_packet(dec.get(), nullptr);
    drain();
  }
  return index;
}

Image to_rgba(const AVFrame* f, const fs::path& path) {
  Image out;
  out.width = f->width;
  out.height = f->height;
  out.pixels.assign(static_cast<size_t>(f->width) * f->height * 4, 255);
  std::unique_ptr<SwsContext, SwsFreer> sws(
      sws_getContext(f->width, f->height, static_cast<AVPixelFormat>(f->format), f->width, f->height,
                     AV_PIX_FMT_RGBA, SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr));
  if (!sws) throw ConfigError(path.string() + ": unsupported pixel format in video");
  uint8_t* dst[4] = {out.pixels.data(), nullptr, nullptr, nullptr};
  int dst_stride[4] = {f->width * 4, 0, 0, 0};
  sws_scale(sws.get(), f->data, f->linesize, 0, f->height, dst, dst_stride);
  return out;
}
}  // namespace

int count_video_frames(const fs::path& path) {
  return decode_frames(path, [](int, const AVFrame*) { return true; });
}

std::vector<Image> decode_video_frames(const fs::path& path, const std::vector<int>& indices) {
  std::vector<Image> out;
  if (indices.empty()) return out;
  size_t next = 0;
  decode_frames(path, [&](int index, const AVFrame* f) {
    while (next < indices.size() && indices[next] == index) {
      out.push_back(to_rgba(f, path));
      ++next;
    }
    return next < indices.size();
  });
  return out;
}

VideoSample sample_video(const fs::path& path, int n) {
  // demux only: the packet count of the video stream
  int packets = 0;
  {
    AVFormatContext* raw = nullptr;
    int err = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
    if (err < 0) {
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) throw MissingInputError(path.string() + ": cannot open video");
      throw ConfigError(path.string() + ": cannot open video (" + av_message(err) + ")");
    }
    std::unique_ptr<AVFormatContext, FormatCloser> fmt(raw);
    if ((err = avformat_find_stream_info(fmt.get(), nullptr)) < 0)
      throw ConfigError(path.string() + ": no stream information (" + av_message(err) + ")");
    int stream = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (stream < 0) throw ConfigError(path.string() + ": no video stream");
    std::unique_ptr<AVPacket, PacketFreer> pkt(av_packet_alloc());
    while (av_read_frame(fmt.get(), pkt.get()) >= 0) {
      if (pkt->stream_index == stream) ++packets;
      av_packet_unref(pkt.get());
    }
  }
  VideoSample s;
  const std::vector<int> wanted = sample_indices(packets, n);
  size_t next = 0;
  s.frame_count = decode_frames(path, [&](int index, const AVFrame* f) {
    while (next < wanted.size() && wanted[next] == index) {
      s.frames.push_back(to_rgba(f, path));
      s.indices.push_back(index);
      ++next;
    }
    return true;  // to the end: the frame count
  });
  return s;
}

std::vector<int> sample_indices(int count, int n) {
  std::vector<int> out;
  if (count <= 0 || n <= 0) return out;
  if (count <= n) {
    for (int i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  if (n == 1) return {0};
  for (int k = 0; k < n; ++k) {
    // integer rounding of k*(count-1)/(n-1): exact and machine independent
    long long num = static_cast<long long>(k) * (count - 1);
    out.push_back(static_cast<int>((2 * num + (n - 1)) / (2LL * (n - 1))));
  }
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// --- comparison -------------------------------------------------------------------
PixelStats compare_pixels(const Image& actual, const Image& expected, int channel_tolerance) {
  PixelStats s;
  s.total = static_cast<long long>(expected.width) * expected.height;
  s.same_size = actual.width == expected.width && actual.height == expected.height;
  if (!s.same_size) {
    s.bad = std::max<long long>(s.total, 1);
    s.max_channel_diff = 255;
    return s;
  }
  const size_t n = static_cast<size_t>(s.total);
  for (size_t p = 0; p < n; ++p) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      int d = std::abs(static_cast<int>(actual.pixels[4 * p + c]) - static_cast<int>(expected.pixels[4 * p + c]));
      worst = std::max(worst, d);
    }
    s.max_channel_diff = std::max(s.max_channel_diff, worst);
    if (worst > channel_tolerance) ++s.bad;
  }
  return s;
}

Image diff_image(const Image& actual, const Image& expected, int channel_tolerance) {
  Image out;
  out.width = expected.width;
  out.height = expected.height;
  out.pixels.resize(expected.pixels.size());
  const bool same = actual.width == expected.width && actual.height == expected.height;
  const size_t n = static_cast<size_t>(expected.width) * expected.height;
  for (size_t p = 0; p < n; ++p) {
    const uint8_t* e = &expected.pixels[4 * p];
    int worst = 255;
    if (same) {
      worst = 0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(actual.pixels[4 * p + c]) - int(e[c])));
    }
    uint8_t* o = &out.pixels[4 * p];
    if (worst > channel_tolerance) {
      o[0] = 255, o[1] = 0, o[2] = 0;
    } else if (worst > 0) {
      o[0] = 255, o[1] = 210, o[2] = 0;
    } else {
      int grey = (299 * e[0] + 587 * e[1] + 114 * e[2]) / 1000;
      uint8_t g = static_cast<uint8_t>(64 + grey / 4);
      o[0] = o[1] = o[2] = g;
    }
    o[3] = 255;
  }
  return out;
}

}  // namespace talus::check
