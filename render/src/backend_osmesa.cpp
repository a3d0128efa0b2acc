// OSMesa backend: the Scene is tessellated on the CPU into coloured triangles
// in pixel coordinates (lines as thin quads, circles as fans), each edge with
// a one-pixel alpha feather so lines look antialiased without multisampling
// (which OSMesa lacks). One glDrawArrays per frame, then glReadPixels and a
// row flip (GL rows are bottom-up; Frame rows are top-down).
#include "cddr/render/backend.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace cddr::render {
namespace {

struct Vertex {
  float x, y, r, g, b, a;
};

/// Triangle-list builder in pixel coordinates.
class Mesh {
 public:
  std::vector<Vertex> v;

  void tri(const Vertex& a, const Vertex& b, const Vertex& c) {
    v.push_back(a); v.push_back(b); v.push_back(c);
  }
  void quad(const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& d) {
    tri(a, b, c); tri(a, c, d);
  }
  static Vertex at(double x, double y, const Color& c, float alpha) {
    return {float(x), float(y), c.r, c.g, c.b, c.a * alpha};
  }

  /// Segment of full width `width_px`: an opaque core and 1 px feathers.
  void line(std::array<double, 2> p, std::array<double, 2> q, double width_px, const Color& c) {
    double dx = q[0] - p[0], dy = q[1] - p[1];
    const double len = std::hypot(dx, dy);
    if (len < 1e-9) return;
    dx /= len; dy /= len;
    const double nx = -dy, ny = dx;
    // Lines thinner than 1 px keep a 1 px core at reduced alpha (coverage).
    const float core_alpha = float(std::min(1.0, width_px));
    const double h_in = std::max(0.0, 0.5 * width_px - 0.5);
    const double h_out = std::max(0.5 * width_px, 0.5) + 0.5;
    const double ext = 0.5;   // extend the ends by half a pixel of feather
    const double px = p[0] - dx * ext, py = p[1] - dy * ext;
    const double qx = q[0] + dx * ext, qy = q[1] + dy * ext;
    auto V = [&](double x, double y, double off, float a) {
      return at(x + nx * off, y + ny * off, c, a);
    };
    quad(V(px, py, -h_in, core_alpha), V(qx, qy, -h_in, core_alpha),
         V(qx, qy, h_in, core_alpha), V(px, py, h_in, core_alpha));
    quad(V(px, py, h_in, core_alpha), V(qx, qy, h_in, core_alpha),
         V(qx, qy, h_out, 0), V(px, py, h_out, 0));
    quad(V(px, py, -h_out, 0), V(qx, qy, -h_out, 0),
         V(qx, qy, -h_in, core_alpha), V(px, py, -h_in, core_alpha));
  }

  void dashed(std::array<double, 2> p, std::array<double, 2> q, double width_px, double dash_px,
              double gap_px, const Color& c) {
    const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
    if (len < 1e-9) return;
    const double ux = (q[0] - p[0]) / len, uy = (q[1] - p[1]) / len;
    for (double s = 0; s < len; s += dash_px + gap_px) {
      const double e = std::min(len, s + dash_px);
      line({p[0] + ux * s, p[1] + uy * s}, {p[0] + ux * e, p[1] + uy * e}, width_px, c);
    }
  }

  /// Filled disc with a feathered rim.
  void disc(std::array<double, 2> o, double r_px, const Color& c) {
    const int n = std::clamp(int(r_px * 1.5), 16, 96);
    const double r_in = std::max(0.0, r_px - 0.5), r_out = r_px + 0.5;
    for (int k = 0; k < n; ++k) {
      const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
      const double c0 = std::cos(a0), s0 = std::sin(a0), c1 = std::cos(a1), s1 = std::sin(a1);
      tri(at(o[0], o[1], c, 1), at(o[0] + r_in * c0, o[1] + r_in * s0, c, 1),
          at(o[0] + r_in * c1, o[1] + r_in * s1, c, 1));
      quad(at(o[0] + r_in * c0, o[1] + r_in * s0, c, 1), at(o[0] + r_out * c0, o[1] + r_out * s0, c, 0),
           at(o[0] + r_out * c1, o[1] + r_out * s1, c, 0), at(o[0] + r_in * c1, o[1] + r_in * s1, c, 1));
    }
  }

  /// Circle outline of width `width_px` (feathered both sides).
  void ring(std::array<double, 2> o, double r_px, double width_px, const Color& c) {
    const int n = std::clamp(int(r_px * 1.5), 16, 128);
    const double h = 0.5 * width_px;
    const double radii[4] = {r_px - h - 0.5, std::max(0.0, r_px - h + 0.5), r_px + h - 0.5, r_px + h + 0.5};
    const float alpha[4] = {0, 1, 1, 0};
    for (int k = 0; k < n; ++k) {
      const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
      const double c0 = std::cos(a0), s0 = std::sin(a0), c1 = std::cos(a1), s1 = std::sin(a1);
      for (int j = 0; j < 3; ++j) {
        const double ri = std::max(0.0, radii[j]), ro = std::max(0.0, radii[j + 1]);
        quad(at(o[0] + ri * c0, o[1] + ri * s0, c, alpha[j]), at(o[0] + ro * c0, o[1] + ro * s0, c, alpha[j + 1]),
             at(o[0] + ro * c1, o[1] + ro * s1, c, alpha[j + 1]), at(o[0] + ri * c1, o[1] + ri * s1, c, alpha[j]));
      }
    }
  }

  /// Convex polygon fill (no feather; its outline is drawn with lines).
  void convex(const std::vector<std::array<double, 2>>& pts, const Color& c) {
    for (std::size_t i = 1; i + 1 < pts.size(); ++i)
      tri(at(pts[0][0], pts[0][1], c, 1), at(pts[i][0], pts[i][1], c, 1),
          at(pts[i + 1][0], pts[i + 1][1], c, 1));
  }

  /// Polyline dashed by arc length (pattern continues across vertices).
  void dashedPolyline(const std::vector<std::array<double, 2>>& pts, double width_px, double dash_px,
                      double gap_px, const Color& c) {
    const double period = dash_px + gap_px;
    double s0 = 0;   // arc length at the start of the current segment
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const auto& p = pts[i - 1];
      const auto& q = pts[i];
      const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
      if (len < 1e-9) continue;
      const double ux = (q[0] - p[0]) / len, uy = (q[1] - p[1]) / len;
      // Walk the dash windows [k period, k period + dash) that meet this segment.
      for (double k = std::floor(s0 / period); k * period < s0 + len; k += 1) {
        const double a = std::max(s0, k * period) - s0, b = std::min(s0 + len, k * period + dash_px) - s0;
        if (b > a) line({p[0] + ux * a, p[1] + uy * a}, {p[0] + ux * b, p[1] + uy * b}, width_px, c);
      }
      s0 += len;
    }
  }

  void polyline(const std::vector<std::array<double, 2>>& pts, double width_px, const Color& c) {
    for (std::size_t i = 1; i < pts.size(); ++i) line(pts[i - 1], pts[i], width_px, c);
  }
};

constexpr Color kBaseFill{0.93f, 0.92f, 0.88f, 1};
constexpr Color kBaseEdge{0.45f, 0.45f, 0.45f, 1};
constexpr Color kReferencePath{0.35f, 0.45f, 0.70f, 0.9f};
constexpr Color kTracedPath{0.60f, 0.10f, 0.55f, 0.9f};
constexpr Color kReferencePoint{0.95f, 0.45f, 0.05f, 1};
constexpr Color kMass{0.12f, 0.12f, 0.14f, 1};
constexpr Color kWhite{1, 1, 1, 1};
constexpr Color kPulleyFill{0.80f, 0.81f, 0.84f, 1};
constexpr Color kPulleyRim{0.25f, 0.27f, 0.32f, 1};
constexpr Color kPulleyMark{0.75f, 0.10f, 0.10f, 1};
constexpr Color kWaypoint = kWaypointColor;
// A rigid platform: a light body outlined like the mass, its x axis (the
// theta mark) in the mass's near-black (the tension colours start at dark
// blue); the reference pose a faint orange outline, in the reference
// point's colour.
constexpr Color kPlatformFill{0.74f, 0.78f, 0.86f, 0.92f};
constexpr Color kPlatformAxis = kMass;
constexpr Color kReferencePose{0.95f, 0.45f, 0.05f, 0.55f};

}  // namespace

/// Polyline in pixels, dropping points closer than `min_px` to the last kept
/// one (a 1 kHz path has ~1000 points; at 720p most are sub-pixel apart, and
/// each kept segment costs 6 triangles).
static std::vector<std::array<double, 2>> toPixels(const std::vector<Vec2>& pts, const Viewport& vp,
                                                   double min_px) {
  std::vector<std::array<double, 2>> out;
  out.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto p = vp.toPixel(pts[i]);
    if (!out.empty() && i + 1 < pts.size() &&
        std::hypot(p[0] - out.back()[0], p[1] - out.back()[1]) < min_px)
      continue;
    out.push_back(p);
  }
  return out;
}

/// Tessellate a scene into pixel-space triangles (shared with the tests via
/// the backend; exposed here only).
static Mesh tessellate(const Scene& s, const Viewport& vp) {
  Mesh m;
  m.v.reserve(20000);
  const double k = vp.scale_px_per_m;
  // Thicknesses scale with the frame so a 64 px test frame is not all lines.
  const double u = std::clamp(vp.height_px / 720.0, 0.25, 4.0);
  std::vector<std::array<double, 2>> base;
  for (const auto& a : s.base_polygon_m) base.push_back(vp.toPixel(a));
  if (base.size() >= 3) {
    m.convex(base, kBaseFill);
    auto closed = base;
    closed.push_back(base[0]);
    m.polyline(closed, 1.5 * u, kBaseEdge);
  }
  // Reference path X_R (Figs. 5, 6), dashed.
  m.dashedPolyline(toPixels(s.reference_path_m, vp, 2.0), 1.5 * u, 8 * u, 6 * u, kReferencePath);
  // Path traced so far.
  m.polyline(toPixels(s.traced_path_m, vp, 2.0), 2.0 * u, kTracedPath);
  // A platform's body, under its cables so that they show up to the
  // attachment points; on it the reference pose (X_R, theta_R) as a faint
  // dashed outline and x axis, so that it shows where the two overlap.
  auto outline = [&](const ScenePlatform& p) {
    std::vector<std::array<double, 2>> px;
    for (const auto& v : p.outline_m) px.push_back(vp.toPixel(v));
    return px;
  };
  if (s.platform) {
    auto body = outline(*s.platform);
    m.convex(body, kPlatformFill);
    body.push_back(body[0]);
    m.polyline(body, 2.0 * u, kMass);
  }
  if (s.reference_platform) {
    auto ref = outline(*s.reference_platform);
    ref.push_back(ref[0]);
    m.dashedPolyline(ref, 1.5 * u, 7 * u, 5 * u, kReferencePose);
    m.dashed(vp.toPixel(s.reference_platform->center_m), vp.toPixel(s.reference_platform->axis_end_m), 1.5 * u,
             7 * u, 5 * u, kReferencePose);
  }
  // Cables: tension-coloured when taut, thin grey dashes when slack.
  for (const auto& c : s.cables) {
    const auto a = vp.toPixel(c.anchor_m), e = vp.toPixel(c.end_m);
    if (c.slack) m.dashed(a, e, 1.5 * u, 9 * u, 6 * u, c.color);
    else m.line(a, e, 4.0 * u, c.color);
  }
  // Pulleys with a radial mark at beta_i (Fig. 3). Screen y is down, so a
  // counter-clockwise world angle is drawn as (cos b, -sin b).
  for (const auto& p : s.pulleys) {
    const auto o = vp.toPixel(p.center_m);
    const double r = p.radius_m * k;
    m.disc(o, r, kPulleyFill);
    m.ring(o, r, 2.0 * u, kPulleyRim);
    m.line(o, {o[0] + 0.92 * r * std::cos(p.angle_rad), o[1] - 0.92 * r * std::sin(p.angle_rad)},
           2.5 * u, kPulleyMark);
    m.disc(o, 3.0 * u, kPulleyRim);
  }
  // Waypoints (trajectory.points of `waypoints` and `lines`): a teal ring
  // with a centre dot on a white disc, hollow so that it does not read as
  // the mass; under the mass and the reference point, which pass over them.
  for (const auto& w : s.waypoints_m) {
    const auto o = vp.toPixel(w);
    m.disc(o, 8.0 * u, kWhite);
    m.ring(o, 6.0 * u, 2.5 * u, kWaypoint);
    m.disc(o, 1.8 * u, kWaypoint);
  }
  if (s.platform) {
    // The platform's marks on top of its cables: the attachment points P_i
    // (dark dots with a white rim, where the cables end), the theta mark (a
    // line from X along the platform's x axis, with an arrowhead) and X.
    for (const auto& a : s.platform->attachments_m) {
      const auto o = vp.toPixel(a);
      m.disc(o, 4.5 * u, kWhite);
      m.disc(o, 3.0 * u, kMass);
    }
    const auto o = vp.toPixel(s.platform->center_m), e = vp.toPixel(s.platform->axis_end_m);
    const double len = std::hypot(e[0] - o[0], e[1] - o[1]);
    if (len > 1e-9) {
      const double ux = (e[0] - o[0]) / len, uy = (e[1] - o[1]) / len, head = std::min(0.4 * len, 12.0 * u);
      m.line(o, {e[0] - ux * head * 0.5, e[1] - uy * head * 0.5}, 2.5 * u, kPlatformAxis);
      m.convex({e, {e[0] - ux * head - uy * head * 0.45, e[1] - uy * head + ux * head * 0.45},
                {e[0] - ux * head + uy * head * 0.45, e[1] - uy * head - ux * head * 0.45}},
               kPlatformAxis);
    }
    m.disc(o, 4.0 * u, kWhite);
    m.disc(o, 2.8 * u, kPlatformAxis);
  } else {
    // The point mass X(t): dark disc with a white rim.
    const auto mp = vp.toPixel(s.mass_m);
    const double mr = std::max(3.0, s.mass_radius_m * k);
    m.disc(mp, mr + 1.5 * u, kWhite);
    m.disc(mp, mr, kMass);
  }
  // Reference point X_R(t): an orange cross-hair on top, so the tracking
  // error (Figs. 8-11a) shows as its offset from the mass.
  const auto rp = vp.toPixel(s.reference_m);
  const double arm = 14 * u, gap = 0;
  m.line({rp[0] - arm, rp[1]}, {rp[0] - gap, rp[1]}, 2.2 * u, kReferencePoint);
  m.line({rp[0] + gap, rp[1]}, {rp[0] + arm, rp[1]}, 2.2 * u, kReferencePoint);
  m.line({rp[0], rp[1] - arm}, {rp[0], rp[1] - gap}, 2.2 * u, kReferencePoint);
  m.line({rp[0], rp[1] + gap}, {rp[0], rp[1] + arm}, 2.2 * u, kReferencePoint);
  return m;
}

class OSMesaBackend final : public Backend {
 public:
  OSMesaBackend(int w, int h) : m_w(w), m_h(h) {
    if (w <= 0 || h <= 0 || w > 8192 || h > 8192)
      throw std::runtime_error("OSMesa backend: bad frame size " + std::to_string(w) + "x" + std::to_string(h));
    m_ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!m_ctx) throw std::runtime_error("OSMesaCreateContextExt(OSMESA_RGBA, depth 24) failed");
    m_buffer.assign(std::size_t(w) * h * 4, 0);
    makeCurrent();
  }
  ~OSMesaBackend() override {
    if (m_ctx) OSMesaDestroyContext(m_ctx);
  }
  int width() const override { return m_w; }
  int height() const override { return m_h; }
  std::string name() const override { return "osmesa"; }

  void draw(const Scene& scene, Frame& frame) override {
    makeCurrent();
    const Viewport vp = fitViewport(scene, m_w, m_h);
    const Mesh mesh = tessellate(scene, vp);

    glViewport(0, 0, m_w, m_h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, m_w, m_h, 0, -1, 1);   // pixel coordinates, y down
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glClearColor(kBackgroundRGB[0] / 255.f, kBackgroundRGB[1] / 255.f, kBackgroundRGB[2] / 255.f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (!mesh.v.empty()) {
      glEnableClientState(GL_VERTEX_ARRAY);
      glEnableClientState(GL_COLOR_ARRAY);
      glVertexPointer(2, GL_FLOAT, sizeof(Vertex), &mesh.v[0].x);
      glColorPointer(4, GL_FLOAT, sizeof(Vertex), &mesh.v[0].r);
      glDrawArrays(GL_TRIANGLES, 0, GLsizei(mesh.v.size()));
      glDisableClientState(GL_COLOR_ARRAY);
      glDisableClientState(GL_VERTEX_ARRAY);
    }
    glFinish();
    m_readback.resize(m_buffer.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, m_w, m_h, GL_RGBA, GL_UNSIGNED_BYTE, m_readback.data());
    if (GLenum err = glGetError(); err != GL_NO_ERROR)
      throw std::runtime_error("OpenGL error " + std::to_string(err) + " while drawing a frame");
    // GL row 0 is the bottom; Frame row 0 is the top. Opaque alpha.
    if (frame.width != m_w || frame.height != m_h || frame.rgba.size() != m_readback.size())
      frame.resize(m_w, m_h);
    const std::size_t row = std::size_t(m_w) * 4;
    for (int y = 0; y < m_h; ++y) {
      std::uint8_t* dst = frame.rgba.data() + std::size_t(y) * row;
      std::memcpy(dst, m_readback.data() + std::size_t(m_h - 1 - y) * row, row);
      for (int x = 0; x < m_w; ++x) dst[4 * x + 3] = 255;
    }
  }

 private:
  void makeCurrent() {
    if (!OSMesaMakeCurrent(m_ctx, m_buffer.data(), GL_UNSIGNED_BYTE, m_w, m_h))
      throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(m_w) + "x" +
                               std::to_string(m_h) + " buffer");
  }
  int m_w, m_h;
  OSMesaContext m_ctx = nullptr;
  std::vector<std::uint8_t> m_buffer, m_readback;
};

std::unique_ptr<Backend> makeOSMesaBackend(int w, int h) { return std::make_unique<OSMesaBackend>(w, h); }

std::unique_ptr<Backend> makeBackend(BackendKind kind, int w, int h) {
  return kind == BackendKind::OSMesa ? makeOSMesaBackend(w, h) : makeNoOpBackend(w, h);
}

}  // namespace cddr::render
