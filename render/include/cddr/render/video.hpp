// H.264 MP4 writer (libavcodec + libavformat, encoder libx264, yuv420p,
// RGBA -> YUV with sws_scale).
#pragma once

#include "cddr/render/backend.hpp"

#include <memory>
#include <string>

namespace cddr::render {

struct VideoSettings {
  int width_px = 1280, height_px = 720;   ///< even
  double fps = 60;                        ///< frames per second of video
  std::string preset = "ultrafast";       ///< x264 preset (ultrafast: the 1 s budget)
  int crf = 20;                           ///< x264 constant rate factor
  int threads = 0;                        ///< 0 = x264 decides
};

class VideoWriter {
 public:
  /// Opens `path` for writing. Throws std::runtime_error naming the file and
  /// the failing libav call.
  VideoWriter(const std::string& path, const VideoSettings& settings);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Encode one frame (must be width x height).
  void write(const Frame& frame);
  /// Flush the encoder, write the trailer. Returns the number of packets
  /// (= frames) muxed; throws if it differs from the frames written.
  int finish();
  int framesWritten() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace cddr::render
