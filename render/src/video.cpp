// H.264 MP4 through libavcodec/libavformat. Timestamps: codec time base
// 1/fps (rational from av_d2q for non-integer rates), pts = frame index.
// libx264 leaves packet durations at 0, which makes the muxer drop the last
// frame's duration (and players the last frame), so every packet gets
// duration = one frame, rescaled to the stream time base.
#include "cddr/render/video.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace cddr::render {
namespace {
std::string averr(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}
}  // namespace

struct VideoWriter::Impl {
  std::string path;
  VideoSettings settings;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  AVFrame* yuv = nullptr;
  AVPacket* pkt = nullptr;
  SwsContext* sws = nullptr;
  int frames_in = 0, packets_out = 0;
  bool header_written = false, finished = false;

  // Encoding runs on a worker thread so the next frame is drawn while this
  // one is encoded (the 2-core budget of the benchmark). A small bounded
  // queue of RGBA frames; an exception on the worker is rethrown by the next
  // write() or by finish().
  static constexpr std::size_t kQueueDepth = 3;
  std::thread worker;
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<Frame> queue;
  std::vector<Frame> spare;   // recycled buffers
  bool closing = false;
  std::exception_ptr error;

  void encodeOne(const Frame& frame) {
    int r = av_frame_make_writable(yuv);
    if (r < 0) fail("av_frame_make_writable", r);
    const std::uint8_t* src[1] = {frame.rgba.data()};
    const int stride[1] = {frame.width * 4};
    sws_scale(sws, src, stride, 0, frame.height, yuv->data, yuv->linesize);
    yuv->pts = packets_pts++;
    r = avcodec_send_frame(enc, yuv);
    if (r < 0) fail("avcodec_send_frame", r);
    drain(false);
  }
  std::int64_t packets_pts = 0;

  void run() {
    for (;;) {
      Frame f;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) return;
        f = std::move(queue.front());
        queue.pop_front();
      }
      cv.notify_all();
      try {
        if (!error) encodeOne(f);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      spare.push_back(std::move(f));
    }
  }

  void stopWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    cv.notify_all();
    if (worker.joinable()) worker.join();
  }

  void fail(const std::string& what, int code) const {
    throw std::runtime_error("video '" + path + "': " + what + ": " + averr(code));
  }

  void drain(bool flushing) {
    for (;;) {
      int r = avcodec_receive_packet(enc, pkt);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) fail("avcodec_receive_packet", r);
      pkt->duration = 1;   // one frame in the codec time base (see top)
      av_packet_rescale_ts(pkt, enc->time_base, stream->time_base);
      pkt->stream_index = stream->index;
      ++packets_out;
      r = av_interleaved_write_frame(fmt, pkt);
      if (r < 0) fail("av_interleaved_write_frame", r);
      (void)flushing;
    }
  }

  ~Impl() {
    stopWorker();
    if (sws) sws_freeContext(sws);
    if (yuv) av_frame_free(&yuv);
    if (pkt) av_packet_free(&pkt);
    if (enc) avcodec_free_context(&enc);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
  }
};

VideoWriter::VideoWriter(const std::string& path, const VideoSettings& s) : m_impl(std::make_unique<Impl>()) {
  Impl& m = *m_impl;
  m.path = path;
  m.settings = s;
  if (s.width_px <= 0 || s.height_px <= 0 || s.width_px % 2 || s.height_px % 2)
    throw std::runtime_error("video '" + path + "': width and height must be even and > 0, got " +
                             std::to_string(s.width_px) + "x" + std::to_string(s.height_px));
  if (!(s.fps > 0 && s.fps <= 1000))
    throw std::runtime_error("video '" + path + "': fps must be in (0, 1000], got " + std::to_string(s.fps));

  // libx264 prints its statistics at info level; keep the console quiet
  // (process-wide libav setting) unless something goes wrong.
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  int r = avformat_alloc_output_context2(&m.fmt, nullptr, "mp4", path.c_str());
  if (r < 0 || !m.fmt) m.fail("avformat_alloc_output_context2", r);
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw std::runtime_error("video '" + path + "': encoder libx264 not available in libavcodec");
  m.stream = avformat_new_stream(m.fmt, nullptr);
  m.enc = avcodec_alloc_context3(codec);
  m.pkt = av_packet_alloc();
  m.yuv = av_frame_alloc();
  if (!m.stream || !m.enc || !m.pkt || !m.yuv) throw std::runtime_error("video '" + path + "': out of memory");

  const AVRational rate = av_d2q(s.fps, 100000);
  m.enc->width = s.width_px;
  m.enc->height = s.height_px;
  m.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  m.enc->time_base = av_inv_q(rate);
  m.enc->framerate = rate;
  m.enc->gop_size = std::max(1, int(s.fps * 2));
  m.enc->thread_count = s.threads;
  if (m.fmt->oformat->flags & AVFMT_GLOBALHEADER) m.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(m.enc->priv_data, "preset", s.preset.c_str(), 0);
  av_opt_set(m.enc->priv_data, "crf", std::to_string(s.crf).c_str(), 0);
  // Synthetic frames with flat colours: "animation" keeps edges crisp.
  av_opt_set(m.enc->priv_data, "tune", "animation", 0);
  r = avcodec_open2(m.enc, codec, nullptr);
  if (r < 0) m.fail("avcodec_open2(libx264)", r);
  r = avcodec_parameters_from_context(m.stream->codecpar, m.enc);
  if (r < 0) m.fail("avcodec_parameters_from_context", r);
  m.stream->time_base = m.enc->time_base;
  m.stream->avg_frame_rate = rate;
  m.stream->r_frame_rate = rate;

  m.yuv->format = AV_PIX_FMT_YUV420P;
  m.yuv->width = s.width_px;
  m.yuv->height = s.height_px;
  r = av_frame_get_buffer(m.yuv, 0);
  if (r < 0) m.fail("av_frame_get_buffer", r);
  m.sws = sws_getContext(s.width_px, s.height_px, AV_PIX_FMT_RGBA, s.width_px, s.height_px,
                         AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!m.sws) throw std::runtime_error("video '" + path + "': sws_getContext(RGBA -> YUV420P) failed");

  r = avio_open(&m.fmt->pb, path.c_str(), AVIO_FLAG_WRITE);
  if (r < 0) m.fail("avio_open", r);
  r = avformat_write_header(m.fmt, nullptr);
  if (r < 0) m.fail("avformat_write_header", r);
  m.header_written = true;
  m.worker = std::thread([&m] { m.run(); });
}

VideoWriter::~VideoWriter() {
  if (m_impl && m_impl->header_written && !m_impl->finished) {
    try { finish(); } catch (...) {}
  }
}

void VideoWriter::write(const Frame& frame) {
  Impl& m = *m_impl;
  if (m.finished) throw std::runtime_error("video '" + m.path + "': write after finish");
  if (frame.width != m.settings.width_px || frame.height != m.settings.height_px)
    throw std::runtime_error("video '" + m.path + "': frame is " + std::to_string(frame.width) + "x" +
                             std::to_string(frame.height) + ", expected " + std::to_string(m.settings.width_px) +
                             "x" + std::to_string(m.settings.height_px));
  std::unique_lock<std::mutex> lock(m.mutex);
  m.cv.wait(lock, [&] { return m.queue.size() < Impl::kQueueDepth || m.error; });
  if (m.error) std::rethrow_exception(m.error);
  Frame copy;
  if (!m.spare.empty()) {
    copy = std::move(m.spare.back());
    m.spare.pop_back();
  }
  copy.width = frame.width;
  copy.height = frame.height;
  copy.rgba.assign(frame.rgba.begin(), frame.rgba.end());
  m.queue.push_back(std::move(copy));
  ++m.frames_in;
  lock.unlock();
  m.cv.notify_all();
}

int VideoWriter::finish() {
  Impl& m = *m_impl;
  if (m.finished) return m.packets_out;
  m.finished = true;
  m.stopWorker();
  if (m.error) std::rethrow_exception(m.error);
  int r = avcodec_send_frame(m.enc, nullptr);
  if (r < 0) m.fail("avcodec_send_frame(flush)", r);
  m.drain(true);
  r = av_write_trailer(m.fmt);
  if (r < 0) m.fail("av_write_trailer", r);
  r = avio_closep(&m.fmt->pb);
  if (r < 0) m.fail("avio_closep", r);
  if (m.packets_out != m.frames_in)
    throw std::runtime_error("video '" + m.path + "': encoded " + std::to_string(m.packets_out) +
                             " packets for " + std::to_string(m.frames_in) + " frames");
  return m.packets_out;
}

int VideoWriter::framesWritten() const { return m_impl->frames_in; }

}  // namespace cddr::render
