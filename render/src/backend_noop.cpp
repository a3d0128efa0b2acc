// NoOp backend: a background-coloured frame, no GL. Lets the whole pipeline
// (overlay, video, plots, report) run in tests without Mesa.
#include "cddr/render/backend.hpp"

#include <stdexcept>

namespace cddr::render {
namespace {

class NoOpBackend final : public Backend {
 public:
  NoOpBackend(int w, int h) : m_w(w), m_h(h) {
    if (w <= 0 || h <= 0) throw std::runtime_error("NoOp backend: bad frame size");
  }
  void draw(const Scene&, Frame& frame) override {
    if (frame.width != m_w || frame.height != m_h) frame.resize(m_w, m_h);
    for (std::size_t i = 0; i < frame.rgba.size(); i += 4) {
      frame.rgba[i] = kBackgroundRGB[0];
      frame.rgba[i + 1] = kBackgroundRGB[1];
      frame.rgba[i + 2] = kBackgroundRGB[2];
      frame.rgba[i + 3] = 255;
    }
  }
  int width() const override { return m_w; }
  int height() const override { return m_h; }
  std::string name() const override { return "noop"; }

 private:
  int m_w, m_h;
};

}  // namespace

std::unique_ptr<Backend> makeNoOpBackend(int w, int h) { return std::make_unique<NoOpBackend>(w, h); }

}  // namespace cddr::render
