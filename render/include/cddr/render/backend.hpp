// Part (b) of the frame pipeline: a Backend draws a Scene into an RGBA frame.
//  - OSMesa: off-screen OpenGL (Mesa), lines as thin triangle quads and
//    circles as triangle fans, each with a one-pixel alpha feather for
//    antialiasing (OSMesa has no multisampling); pixels read back and flipped
//    to top-down rows.
//  - NoOp: a blank (background-coloured) frame, no GL, so the whole pipeline
//    runs in tests and on machines without Mesa.
#pragma once

#include "cddr/render/scene.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cddr::render {

/// An RGBA8 image, rows top-down, 4 bytes per pixel, no padding.
struct Frame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  void resize(int w, int h) { width = w; height = h; rgba.assign(std::size_t(w) * h * 4, 0); }
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(std::size_t(y) * width + x) * 4]; }
  std::uint8_t* pixel(int x, int y) { return &rgba[(std::size_t(y) * width + x) * 4]; }
};

/// The frame background (light grey-white), shared by every backend.
constexpr std::uint8_t kBackgroundRGB[3] = {250, 250, 247};

class Backend {
 public:
  virtual ~Backend() = default;
  /// Draw `scene` into `frame` (resized to the backend's size).
  virtual void draw(const Scene& scene, Frame& frame) = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual std::string name() const = 0;
};

enum class BackendKind { OSMesa, NoOp };

/// Throws std::runtime_error if the OSMesa context cannot be created.
std::unique_ptr<Backend> makeBackend(BackendKind kind, int width_px, int height_px);
std::unique_ptr<Backend> makeOSMesaBackend(int width_px, int height_px);
std::unique_ptr<Backend> makeNoOpBackend(int width_px, int height_px);

}  // namespace cddr::render
