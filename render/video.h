// Videos encoded in process with libavcodec/libavformat: WebM (VP9) or MP4 (H.264, libx264).
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "render/gl_renderer.h"

namespace talus::render {

class VideoWriter {
 public:
  // format: "webm" | "mp4"; writes to path + ".part" and renames on finish()
  VideoWriter(const std::filesystem::path& path, const std::string& format, int width, int height, int fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void add(const Image& frame);  // frames of the writer's size, in order
  void finish();
  int frames() const { return frames_; }

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::filesystem::path path_, part_;
  int frames_ = 0;
  bool finished_ = false;
};

struct VideoInfo {
  std::string codec;
  int frames = 0;  // decoded frames
  int width = 0, height = 0;
  double fps = 0, duration_s = 0;
};
VideoInfo probe_video(const std::filesystem::path& path);  // decodes every frame; Error naming the path

}  // namespace talus::render
