#include "cddr/render/overlay.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

namespace cddr::render {
namespace {

/// Decode UTF-8 into code points (invalid bytes become '?').
std::vector<std::uint32_t> utf8(const std::string& s) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + len > s.size()) { out.push_back('?'); ++i; continue; }
    std::uint32_t cp = len == 1 ? c : c & (0x7f >> len);
    for (int k = 1; k < len; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3f);
    out.push_back(cp);
    i += len;
  }
  return out;
}

std::uint8_t blend(std::uint8_t dst, float src, float a) {
  return std::uint8_t(dst + (src * 255.f - dst) * a + 0.5f);
}

void blendPixel(Frame& f, int x, int y, const Color& c, float a) {
  if (x < 0 || y < 0 || x >= f.width || y >= f.height || a <= 0) return;
  std::uint8_t* p = f.pixel(x, y);
  p[0] = blend(p[0], c.r, a);
  p[1] = blend(p[1], c.g, a);
  p[2] = blend(p[2], c.b, a);
  p[3] = 255;
}

}  // namespace

struct TextRenderer::Impl {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  struct Glyph {
    int w = 0, h = 0, left = 0, top = 0, advance = 0;
    std::vector<std::uint8_t> coverage;
  };
  std::map<std::pair<int, std::uint32_t>, Glyph> cache;

  const Glyph& glyph(int size_px, std::uint32_t cp) {
    auto key = std::make_pair(size_px, cp);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    Glyph g;
    FT_Set_Pixel_Sizes(face, 0, FT_UInt(size_px));
    if (FT_Load_Char(face, cp, FT_LOAD_RENDER) == 0) {
      const FT_GlyphSlot s = face->glyph;
      g.w = int(s->bitmap.width);
      g.h = int(s->bitmap.rows);
      g.left = s->bitmap_left;
      g.top = s->bitmap_top;
      g.advance = int(s->advance.x >> 6);
      g.coverage.resize(std::size_t(g.w) * g.h);
      for (int y = 0; y < g.h; ++y)
        for (int x = 0; x < g.w; ++x)
          g.coverage[std::size_t(y) * g.w + x] = s->bitmap.buffer[y * s->bitmap.pitch + x];
    }
    return cache.emplace(key, std::move(g)).first->second;
  }
};

TextRenderer::TextRenderer(const std::string& font_path) : m_impl(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&m_impl->lib) != 0) throw std::runtime_error("FreeType: FT_Init_FreeType failed");
  if (FT_New_Face(m_impl->lib, font_path.c_str(), 0, &m_impl->face) != 0) {
    FT_Done_FreeType(m_impl->lib);
    throw std::runtime_error("FreeType: cannot load font '" + font_path +
                             "' (Debian package fonts-dejavu-core)");
  }
}

TextRenderer::~TextRenderer() {
  if (m_impl->face) FT_Done_Face(m_impl->face);
  if (m_impl->lib) FT_Done_FreeType(m_impl->lib);
}

std::string TextRenderer::defaultFontPath() { return CDDR_DEFAULT_FONT; }

int TextRenderer::measure(const std::string& text, int size_px) {
  int w = 0;
  for (std::uint32_t cp : utf8(text)) w += m_impl->glyph(size_px, cp).advance;
  return w;
}

int TextRenderer::draw(Frame& f, const std::string& text, int x0, int y0, int size_px, const Color& c) {
  int x = x0;
  for (std::uint32_t cp : utf8(text)) {
    const auto& g = m_impl->glyph(size_px, cp);
    for (int gy = 0; gy < g.h; ++gy)
      for (int gx = 0; gx < g.w; ++gx) {
        const std::uint8_t cov = g.coverage[std::size_t(gy) * g.w + gx];
        if (cov) blendPixel(f, x + g.left + gx, y0 - g.top + gy, c, c.a * cov / 255.f);
      }
    x += g.advance;
  }
  return x - x0;
}

void fillRect(Frame& f, int x0, int y0, int x1, int y1, const Color& c) {
  x0 = std::max(x0, 0); y0 = std::max(y0, 0);
  x1 = std::min(x1, f.width); y1 = std::min(y1, f.height);
  if (c.a >= 1.f) {   // opaque: plain stores (the panel is most of the overlay)
    const std::uint8_t px[4] = {std::uint8_t(c.r * 255.f + 0.5f), std::uint8_t(c.g * 255.f + 0.5f),
                                std::uint8_t(c.b * 255.f + 0.5f), 255};
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) std::memcpy(f.pixel(x, y), px, 4);
    return;
  }
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) blendPixel(f, x, y, c, c.a);
}

namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

constexpr Color kInk{0.13f, 0.13f, 0.15f, 1};
constexpr Color kMuted{0.42f, 0.42f, 0.45f, 1};
constexpr Color kPanel{0.94f, 0.94f, 0.92f, 1};
constexpr Color kRule{0.78f, 0.78f, 0.76f, 1};
constexpr Color kSlackGrey{0.55f, 0.55f, 0.55f, 1};

}  // namespace

void drawOverlay(Frame& f, const Scene& s, TextRenderer& text) {
  const Viewport vp = fitViewport(s, f.width, f.height);
  const double u = f.height / 720.0;
  auto px = [&](double v) { return std::max(1, int(std::lround(v * u))); };
  auto font = [&](double size) { return std::max(8, int(std::lround(size * u))); };

  // Anchor labels A_i, pushed outward from the base centroid (Figs. 1, 2).
  Vec2 centroid{0, 0};
  for (const auto& a : s.base_polygon_m) { centroid[0] += a[0]; centroid[1] += a[1]; }
  if (!s.base_polygon_m.empty()) {
    centroid[0] /= double(s.base_polygon_m.size());
    centroid[1] /= double(s.base_polygon_m.size());
  }
  for (std::size_t i = 0; i < s.pulleys.size(); ++i) {
    const auto& p = s.pulleys[i];
    double dx = p.center_m[0] - centroid[0], dy = p.center_m[1] - centroid[1];
    const double d = std::max(1e-9, std::hypot(dx, dy));
    const double out_m = p.radius_m + 22.0 * u / vp.scale_px_per_m;
    const auto q = vp.toPixel({p.center_m[0] + dx / d * out_m, p.center_m[1] + dy / d * out_m});
    const std::string label = "A" + std::to_string(i + 1);
    const int size = font(17);
    text.draw(f, label, int(q[0]) - text.measure(label, size) / 2, int(q[1]) + size / 3, size, kMuted);
  }

  // Waypoint numbers, up and right of each marker (the backend draws the
  // markers, 8 px in radius at 720 px). Points that coincide on screen (a
  // waypoint path that comes back) share one label, "1, 4".
  for (const auto& l : waypointLabels(s.waypoints_m, 1.0 / vp.scale_px_per_m)) {
    const auto q = vp.toPixel(l.at_m);
    text.draw(f, l.text, int(std::lround(q[0] + 9 * u)), int(std::lround(q[1] - 9 * u)), font(15), kWaypointColor);
  }

  // Scale bar, 10 cm, bottom-left of the drawing area.
  {
    const int len = int(std::lround(0.1 * vp.scale_px_per_m));
    const int x0 = px(24), y0 = f.height - px(26);
    fillRect(f, x0, y0, x0 + len, y0 + px(3), kInk);
    fillRect(f, x0, y0 - px(5), x0 + px(2), y0 + px(3), kInk);
    fillRect(f, x0 + len - px(2), y0 - px(5), x0 + len, y0 + px(3), kInk);
    text.draw(f, "10 cm", x0 + len + px(8), y0 + px(5), font(15), kInk);
  }

  // The right-hand panel (landscape frames) or a top-left block (others).
  const bool panel = vp.area_width_px < f.width;
  const int x0 = panel ? vp.area_width_px : 0;
  if (panel) {
    fillRect(f, x0, 0, f.width, f.height, kPanel);
    fillRect(f, x0, 0, x0 + px(1), f.height, kRule);
  }
  const int left = x0 + px(24);
  const int right = f.width - px(24);
  int y = px(40);

  if (!s.title.empty() && panel) {
    text.draw(f, s.title, left, y, font(18), kMuted);
    y += px(44);
  }
  text.draw(f, "t = " + fmt("%.3f", s.time_s) + " s", left, y, font(34), kInk);
  y += px(48);
  const double e_mm = 1000.0 * std::hypot(s.error_m[0], s.error_m[1]);
  text.draw(f, "tracking error |e| = " + fmt("%.1f", e_mm) + " mm", left, y, font(20), kInk);
  y += px(28);
  text.draw(f, "e_x = " + fmt("%+.1f", 1000 * s.error_m[0]) + " mm    e_y = " +
                   fmt("%+.1f", 1000 * s.error_m[1]) + " mm",
            left, y, font(16), kMuted);
  if (s.platform) {
    // A platform's orientation and its error e_theta = theta_R - theta (the
    // etheta_rad column), in degrees.
    y += px(24);
    text.draw(f, "\xCE\xB8 = " + fmt("%+.2f", s.platform->theta_rad * 180 / M_PI) + "\xC2\xB0    e_\xCE\xB8 = " +
                     fmt("%+.3f", s.etheta_rad * 180 / M_PI) + "\xC2\xB0",
              left, y, font(16), kMuted);
  }
  if (!panel) return;   // small/portrait frames: time and error only
  y += px(46);

  // Tension bars (Figs. 9c, 11c): zero at 12% of the bar so negative
  // tensions (reduced plant) show to its left.
  text.draw(f, "cable tensions (N)", left, y, font(18), kInk);
  y += px(14);
  const int label_w = px(34), value_w = px(112);
  const int bar_x0 = left + label_w, bar_x1 = right - value_w;
  const int bar_w = bar_x1 - bar_x0;
  const int zero_x = bar_x0 + int(0.12 * bar_w);
  const double scale_N = std::max(1e-9, s.tension_scale_N);
  const double px_per_N = (bar_x1 - zero_x) / scale_N;
  const int bar_h = px(20), pitch = px(32);
  for (std::size_t i = 0; i < s.cables.size(); ++i) {
    const auto& c = s.cables[i];
    const int top = y + px(8) + int(i) * pitch;
    text.draw(f, "t" + std::to_string(i + 1), left, top + bar_h - px(4), font(17), kInk);
    fillRect(f, bar_x0, top, bar_x1, top + bar_h, Color{0.86f, 0.86f, 0.84f, 1});
    const int end_x = zero_x + int(std::lround(std::clamp(c.tension_N, -0.12 * scale_N / 0.88, scale_N) * px_per_N));
    const Color bar = c.slack ? kSlackGrey : c.color;
    fillRect(f, std::min(zero_x, end_x), top, std::max(zero_x, end_x), top + bar_h, bar);
    // Commanded tension: a thin dark tick.
    const int cmd_x = zero_x + int(std::lround(std::clamp(c.commanded_N, 0.0, scale_N) * px_per_N));
    fillRect(f, cmd_x - px(1), top - px(3), cmd_x + px(1), top + bar_h + px(3), kInk);
    const std::string shown = fmt("%.1f", c.tension_N) + (c.slack ? " slack" : "");
    const int size = font(17);
    text.draw(f, shown, right - text.measure(shown, size), top + bar_h - px(4), size, c.slack ? kMuted : kInk);
  }
  fillRect(f, zero_x, y + px(4), zero_x + px(1), y + px(4) + int(s.cables.size()) * pitch, kInk);
  y += px(20) + int(s.cables.size()) * pitch;
  text.draw(f, "bar: actual t_i    tick: commanded", left, y, font(14), kMuted);
  y += px(44);

  // Legend of the drawing.
  struct Item { Color c; const char* label; bool dashed; };
  std::vector<Item> items = {
      {Color{0.35f, 0.45f, 0.70f, 1}, "reference path X_R", true},
      {Color{0.60f, 0.10f, 0.55f, 1}, "path traced X", false},
      {Color{0.95f, 0.45f, 0.05f, 1}, "reference point X_R(t) (cross)", false},
      {kSlackGrey, "slack cable (dashed)", true},
      {Color{0.75f, 0.10f, 0.10f, 1}, "pulley angle \xCE\xB2_i mark", false},
  };
  if (!s.waypoints_m.empty()) items.push_back({kWaypointColor, "waypoint i (numbered ring)", false});
  if (s.platform) {
    items.push_back({kInk, "platform x axis (\xCE\xB8 arrow), dots: P_i", false});
    items.push_back({Color{0.95f, 0.45f, 0.05f, 0.6f}, "reference pose X_R, \xCE\xB8_R", true});
  }
  for (const auto& it : items) {
    if (it.dashed)
      for (int k = 0; k < 3; ++k) fillRect(f, left + k * px(11), y - px(6), left + k * px(11) + px(7), y - px(3), it.c);
    else
      fillRect(f, left, y - px(7), left + px(29), y - px(3), it.c);
    text.draw(f, it.label, left + px(40), y, font(15), kMuted);
    y += px(24);
  }
  // Colour map strip.
  y += px(10);
  const int strip_x0 = left, strip_x1 = right;
  for (int x = strip_x0; x < strip_x1; ++x) {
    const double t = scale_N * (x - strip_x0) / double(strip_x1 - strip_x0 - 1);
    fillRect(f, x, y, x + 1, y + px(12), tensionColor(t, scale_N));
  }
  y += px(30);
  text.draw(f, "0 N", strip_x0, y, font(14), kMuted);
  const std::string top = fmt("%.0f N", scale_N);
  text.draw(f, top, strip_x1 - text.measure(top, font(14)), y, font(14), kMuted);
}

}  // namespace cddr::render
