// The text-and-bars overlay composited onto a frame on the CPU: time,
// tracking error |e| (mm, the quantity of Figs. 8-11a), and one bar per cable
// tension t_i with its value (Figs. 9c/11c), plus anchor labels; for a rigid
// platform also theta and its error e_theta in degrees, under the position
// error, and the platform's legend entries. Text is rendered with FreeType
// (DejaVu Sans).
#pragma once

#include "cddr/render/backend.hpp"
#include "cddr/render/scene.hpp"

#include <memory>
#include <string>

namespace cddr::render {

/// A FreeType face with a glyph cache per pixel size.
class TextRenderer {
 public:
  /// Throws std::runtime_error naming the font file if it cannot be loaded.
  explicit TextRenderer(const std::string& font_path = defaultFontPath());
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  /// Draw UTF-8 `text` with its baseline-left at (x_px, y_px), alpha-blended.
  /// Returns the advance width in pixels.
  int draw(Frame& frame, const std::string& text, int x_px, int y_px, int size_px,
           const Color& color);
  /// Width in pixels `text` would take.
  int measure(const std::string& text, int size_px);

  static std::string defaultFontPath();

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// Alpha-blend a filled rectangle (clipped to the frame).
void fillRect(Frame& frame, int x0, int y0, int x1, int y1, const Color& color);

/// Composite the overlay for `scene` onto `frame` (same size as the viewport).
void drawOverlay(Frame& frame, const Scene& scene, TextRenderer& text);

}  // namespace cddr::render
