// Test helper (see video_writer.h).
#include "video_writer.h"

#include <stdexcept>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace talus::check::testing {

void write_mp4(const std::filesystem::path& path, const std::vector<Image>& frames, int fps) {
  if (frames.empty()) throw std::runtime_error("write_mp4: no frames");
  const int w = frames[0].width, h = frames[0].height;
  AVFormatContext* fmt = nullptr;
  if (avformat_alloc_output_context2(&fmt, nullptr, "mp4", path.c_str()) < 0) throw std::runtime_error("mp4 muxer");
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  if (!codec) throw std::runtime_error("no mpeg4 encoder");
  AVStream* st = avformat_new_stream(fmt, nullptr);
  AVCodecContext* c = avcodec_alloc_context3(codec);
  c->width = w;
  c->height = h;
  c->time_base = AVRational{1, fps};
  c->framerate = AVRational{fps, 1};
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->gop_size = 5;
  c->max_b_frames = 0;
  c->thread_count = 1;
  c->flags |= AV_CODEC_FLAG_QSCALE;
  c->global_quality = FF_QP2LAMBDA * 2;
  if (fmt->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (avcodec_open2(c, codec, nullptr) < 0) throw std::runtime_error("open mpeg4 encoder");
  avcodec_parameters_from_context(st->codecpar, c);
  st->time_base = c->time_base;
  if (avio_open(&fmt->pb, path.c_str(), AVIO_FLAG_WRITE) < 0) throw std::runtime_error("open " + path.string());
  if (avformat_write_header(fmt, nullptr) < 0) throw std::runtime_error("mp4 header");
  SwsContext* sws = sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, AV_PIX_FMT_YUV420P, SWS_BILINEAR | SWS_ACCURATE_RND,
                                   nullptr, nullptr, nullptr);
  AVFrame* f = av_frame_alloc();
  f->format = c->pix_fmt;
  f->width = w;
  f->height = h;
  av_frame_get_buffer(f, 0);
  AVPacket* pkt = av_packet_alloc();
  auto drain = [&]() {
    while (avcodec_receive_packet(c, pkt) == 0) {
      if (pkt->duration == 0) pkt->duration = 1;  // else mp4 edit lists drop the last frame
      av_packet_rescale_ts(pkt, c->time_base, st->time_base);
      pkt->stream_index = st->index;
      av_interleaved_write_frame(fmt, pkt);
    }
  };
  for (size_t i = 0; i < frames.size(); ++i) {
    av_frame_make_writable(f);
    const uint8_t* src[4] = {frames[i].pixels.data(), nullptr, nullptr, nullptr};
    int src_stride[4] = {w * 4, 0, 0, 0};
    sws_scale(sws, src, src_stride, 0, h, f->data, f->linesize);
    f->pts = static_cast<int64_t>(i);
    f->quality = c->global_quality;
    avcodec_send_frame(c, f);
    drain();
  }
  avcodec_send_frame(c, nullptr);
  drain();
  av_write_trailer(fmt);
  avio_closep(&fmt->pb);
  av_packet_free(&pkt);
  av_frame_free(&f);
  sws_freeContext(sws);
  avcodec_free_context(&c);
  avformat_free_context(fmt);
}

}  // namespace talus::check::testing
