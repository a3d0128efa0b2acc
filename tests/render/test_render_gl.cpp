// The OSMesa backend, judged on its pixels: cables where the state puts
// them, slack cables drawn differently, the mass at its position (which also
// pins the bottom-up -> top-down row flip), and a tiny golden image.
#include <cddr/render/backend.hpp>
#include <cddr/render/png_io.hpp>
#include <cddr/render/scene.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <utility>

using namespace cddr::render;

namespace {

constexpr Color kRed{0.90f, 0.10f, 0.10f, 1};
constexpr Color kGreen{0.10f, 0.65f, 0.20f, 1};
constexpr Color kGrey{0.55f, 0.55f, 0.55f, 1};

/// A known scene: triangle base, cable 1 taut red, cable 2 slack grey,
/// cable 3 taut green, mass at (0.2, -0.1), the reference point far off
/// the cables, no paths (so nothing else crosses the cables).
Scene knownScene() {
  Scene s;
  s.view_m = {-1, -1, 1, 1};
  s.base_polygon_m = {{-0.8, -0.7}, {0.8, -0.7}, {0.0, 0.8}};
  s.mass_m = {0.2, -0.1};
  s.reference_m = {-0.45, 0.35};
  const Color colors[3] = {kRed, kGrey, kGreen};
  for (int i = 0; i < 3; ++i) {
    s.pulleys.push_back({s.base_polygon_m[i], 0.05, 0.3 * i});
    SceneCable c;
    c.anchor_m = s.base_polygon_m[i];
    c.end_m = s.mass_m;
    c.tension_N = i == 1 ? -1 : 5;
    c.slack = i == 1;
    c.color = colors[i];
    s.cables.push_back(c);
  }
  return s;
}

int channelDistance(const std::uint8_t* p, const Color& c) {
  return std::max({std::abs(p[0] - int(c.r * 255)), std::abs(p[1] - int(c.g * 255)), std::abs(p[2] - int(c.b * 255))});
}

std::string rgb(const std::uint8_t* p) {
  return "(" + std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + ")";
}

// 720x720 frame: the backend's line widths are specified at 720 px height,
// so a taut cable is 4 px wide with a 3 px opaque core.
constexpr int kSize = 720;

// A pixel on the core of an opaque line has exactly the line colour up to
// 8-bit quantisation of the float colour (<= 1) and llvmpipe's rounding (1).
constexpr int kCoreColourTol = 3;

// "Not far from it": beyond 8 px from the axis (2 px feathered half-width +
// margin) the cable's colour must be gone; anything within this distance of
// the colour counts as "cable coloured".
constexpr int kLikeColourTol = 40;
constexpr double kAwayFromLine_px = 8;

struct Sampler {
  const Frame& f;
  Viewport vp;
  const std::uint8_t* at(double x, double y) const {
    return f.pixel(std::clamp(int(std::floor(x)), 0, f.width - 1), std::clamp(int(std::floor(y)), 0, f.height - 1));
  }
};

}  // namespace

class OSMesaFrame : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    backend_ = makeOSMesaBackend(kSize, kSize).release();
    scene_ = new Scene(knownScene());
    frame_ = new Frame;
    backend_->draw(*scene_, *frame_);
  }
  static void TearDownTestSuite() {
    delete backend_;
    delete scene_;
    delete frame_;
  }
  static Backend* backend_;
  static Scene* scene_;
  static Frame* frame_;
};
Backend* OSMesaFrame::backend_ = nullptr;
Scene* OSMesaFrame::scene_ = nullptr;
Frame* OSMesaFrame::frame_ = nullptr;

TEST_F(OSMesaFrame, FrameHasRequestedSizeAndBackground) {
  ASSERT_EQ(frame_->width, kSize);
  ASSERT_EQ(frame_->height, kSize);
  const std::uint8_t* corner = frame_->pixel(2, 2);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(corner[c], kBackgroundRGB[c]) << "corner " << rgb(corner);
}

TEST_F(OSMesaFrame, TautCableColourIsOnItsSegmentAndNowhereNear) {
  const Viewport vp = fitViewport(*scene_, kSize, kSize);
  const Sampler s{*frame_, vp};
  for (int idx : {0, 2}) {
    const auto& cab = scene_->cables[idx];
    const auto a = vp.toPixel(cab.anchor_m), b = vp.toPixel(cab.end_m);
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    const double nx = -(b[1] - a[1]) / len, ny = (b[0] - a[0]) / len;
    // Between the pulley rim and the mass disc: fractions 0.2 .. 0.8.
    for (double u = 0.2; u <= 0.8; u += 0.05) {
      const double x = a[0] + u * (b[0] - a[0]), y = a[1] + u * (b[1] - a[1]);
      const auto* on = s.at(x, y);
      EXPECT_LE(channelDistance(on, cab.color), kCoreColourTol)
          << "cable " << idx + 1 << " at fraction " << u << " pixel (" << x << ", " << y << "): found " << rgb(on)
          << ", expected the cable colour within " << kCoreColourTol;
      for (double side : {-1.0, 1.0}) {
        const auto* off = s.at(x + side * kAwayFromLine_px * nx, y + side * kAwayFromLine_px * ny);
        EXPECT_GT(channelDistance(off, cab.color), kLikeColourTol)
            << "cable " << idx + 1 << " colour found " << kAwayFromLine_px << " px off its axis: " << rgb(off);
      }
    }
  }
}

TEST_F(OSMesaFrame, SlackCableIsDashedGreyNotSolid) {
  const Viewport vp = fitViewport(*scene_, kSize, kSize);
  const Sampler s{*frame_, vp};
  auto coverage = [&](const SceneCable& cab) {
    const auto a = vp.toPixel(cab.anchor_m), b = vp.toPixel(cab.end_m);
    int hits = 0, total = 0;
    for (double u = 0.2; u <= 0.8; u += 0.002, ++total)
      if (channelDistance(s.at(a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])), cab.color) <= kLikeColourTol) ++hits;
    return double(hits) / total;
  };
  const double taut = coverage(scene_->cables[0]), slack = coverage(scene_->cables[1]);
  // Taut: solid, every sample on the core. Slack: dashes 9 px on, 6 px off
  // = 60% nominal; the feathered dash ends blur it, so accept 35% .. 85%.
  EXPECT_GT(taut, 0.99) << "taut cable coverage " << taut;
  EXPECT_GT(slack, 0.35) << "slack cable coverage " << slack << " (expected dashed, ~0.6)";
  EXPECT_LT(slack, 0.85) << "slack cable coverage " << slack << " (expected dashed, ~0.6, not solid)";
}

TEST_F(OSMesaFrame, MassIsWhereTheStatePutsIt) {
  const Viewport vp = fitViewport(*scene_, kSize, kSize);
  const auto expect = vp.toPixel(scene_->mass_m);
  // Centroid of the mass's dark pixels (R, G, B < 60; nothing else is that
  // dark except the pulley hubs, far away, excluded by a 40 px window).
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = int(expect[1]) - 40; y < int(expect[1]) + 40; ++y)
    for (int x = int(expect[0]) - 40; x < int(expect[0]) + 40; ++x) {
      const auto* p = frame_->pixel(x, y);
      if (p[0] < 60 && p[1] < 60 && p[2] < 60) { sx += x + 0.5; sy += y + 0.5; ++n; }
    }
  ASSERT_GT(n, 50) << "no dark mass disc near pixel (" << expect[0] << ", " << expect[1] << ")";
  // The disc is symmetric; its centroid is its centre to within half a pixel
  // of rasterisation, plus the orange cross-hair covering none of it here.
  const double kCentroidTol_px = 1.0;
  EXPECT_NEAR(sx / n, expect[0], kCentroidTol_px);
  EXPECT_NEAR(sy / n, expect[1], kCentroidTol_px) << "a wrong row flip would put it at y = " << kSize - expect[1];
  // And y up in the world is up in the frame: the top anchor is in the top half.
  EXPECT_LT(vp.toPixel(scene_->base_polygon_m[2])[1], kSize / 2);
}

TEST(OSMesaWaypoints, MarkersAreTealRingsWithACentreDotAtEachPoint) {
  // The known scene plus two waypoints away from the cables, the mass and
  // the reference point (knownScene keeps the golden image unchanged).
  Scene scene = knownScene();
  scene.waypoints_m = {{-0.30, 0.10}, {0.50, 0.20}};
  auto backend = makeOSMesaBackend(kSize, kSize);
  Frame f;
  backend->draw(scene, f);
  Frame without;
  backend->draw(knownScene(), without);
  const Viewport vp = fitViewport(scene, kSize, kSize);
  const Sampler s{f, vp};
  // At 720 px the marker is a ring of radius 6 px and width 2.5 px (opaque
  // core 5.25 .. 6.75 px from the centre), a dot of radius 1.8 px (core
  // 1.3 px), on a white disc of radius 8 px. A pixel at offset d from the
  // centre is read from the pixel whose centre lies within 0.5 px of d
  // (Sampler floors): the ring at |d| = 6 (5.5 .. 6.5 px), the dot at 0, the
  // white gap at 3.3 (2.8 .. 3.8 px, beyond the dot's feather at 2.3 px and
  // inside the ring's at 4.25 px).
  for (const Vec2& w : scene.waypoints_m) {
    const auto o = vp.toPixel(w);
    for (const auto& [dx, dy] : {std::pair{6.0, 0.0}, std::pair{-6.0, 0.0}, std::pair{0.0, 6.0}, std::pair{0.0, -6.0}}) {
      const auto* ring = s.at(o[0] + dx, o[1] + dy);
      EXPECT_LE(channelDistance(ring, kWaypointColor), kCoreColourTol)
          << "ring of the waypoint (" << w[0] << ", " << w[1] << ") at offset (" << dx << ", " << dy << "): " << rgb(ring);
    }
    const auto* dot = s.at(o[0], o[1]);
    EXPECT_LE(channelDistance(dot, kWaypointColor), kCoreColourTol) << "centre dot: " << rgb(dot);
    const auto* gap = s.at(o[0] + 3.3, o[1]);
    EXPECT_LE(channelDistance(gap, Color{1, 1, 1, 1}), kCoreColourTol) << "white inside the ring: " << rgb(gap);
    const auto* before = Sampler{without, vp}.at(o[0] + 6.0, o[1]);
    EXPECT_GT(channelDistance(before, kWaypointColor), kLikeColourTol) << "no marker without waypoints";
  }
}

TEST(OSMesaGolden, TinyFrameMatchesGolden) {
  // 64x48 frame of the known scene. Tolerance: llvmpipe is deterministic for
  // one Mesa build, but another Mesa version or SIMD width may round blended
  // feather pixels differently. Following drake's render tests, 99% of
  // channels must be within 2 levels, and none may be off by more than 48
  // (a moved feather pixel changes by at most its edge contrast share).
  constexpr int kChannelTol = 2;
  constexpr double kFractionWithinTol = 0.99;
  constexpr int kMaxChannelDiff = 48;
  auto backend = makeOSMesaBackend(64, 48);
  Frame f;
  backend->draw(knownScene(), f);
  const char* src = std::getenv("CDDR_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "CDDR_SOURCE_DIR is set by ctest";
  const auto golden_path = std::filesystem::path(src) / "tests/render/golden/known_scene_64x48.png";
  if (std::getenv("CDDR_UPDATE_GOLDEN")) {
    writePng(golden_path.string(), f);
    GTEST_SKIP() << "wrote " << golden_path;
  }
  const Frame g = readPng(golden_path.string());
  ASSERT_EQ(g.width, f.width);
  ASSERT_EQ(g.height, f.height);
  int within = 0, total = 0, worst = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      for (int c = 0; c < 3; ++c, ++total) {
        const int d = std::abs(f.pixel(x, y)[c] - g.pixel(x, y)[c]);
        within += d <= kChannelTol;
        worst = std::max(worst, d);
      }
  EXPECT_GE(double(within) / total, kFractionWithinTol)
      << within << " of " << total << " channels within " << kChannelTol << " of " << golden_path;
  EXPECT_LE(worst, kMaxChannelDiff) << "largest channel difference vs " << golden_path;
}

namespace {
/// The known scene with a platform in place of the mass: a 0.3 x 0.2 m
/// rectangle at X = (0.2, -0.1) turned by 30 degrees, the cables to its two
/// lower corners and the middle of its upper side (cable i to the point
/// facing anchor i, so none crosses it), and the reference pose at
/// X_R = (-0.3, 0.3), theta_R = 0.
Scene platformScene() {
  Scene s = knownScene();
  SceneContext c;
  c.attachments_b_m = {{-0.15, -0.1}, {0.15, -0.1}, {0.0, 0.1}};
  c.platform_outline_b_m = {{-0.15, -0.1}, {0.15, -0.1}, {0.15, 0.1}, {-0.15, 0.1}};
  c.axis_mark_m = 0.15;
  s.platform = placePlatform(c, s.mass_m, M_PI / 6);
  s.reference_m = {-0.3, 0.3};
  s.reference_platform = placePlatform(c, s.reference_m, 0);
  for (std::size_t i = 0; i < s.cables.size(); ++i) s.cables[i].end_m = s.platform->attachments_m[i];
  return s;
}
}  // namespace

TEST(OSMesaPlatform, CablesReachTheAttachmentPointsAndTheBodyAndThetaMarkAreDrawn) {
  const Scene scene = platformScene();
  auto backend = makeOSMesaBackend(kSize, kSize);
  Frame f;
  backend->draw(scene, f);
  const Viewport vp = fitViewport(scene, kSize, kSize);
  const Sampler s{f, vp};
  // Taut cables 1 and 3 are solid in their colour up to near P_i (fraction
  // 0.9 of A_i -> P_i, clear of the pulley and of the 4.5 px attachment
  // dot), and not where a cable to the centre X would run (fraction 0.9 of
  // A_i -> X, which lies 8 px or more off the cable to P_i here).
  for (int idx : {0, 2}) {
    const auto& cab = scene.cables[idx];
    const auto a = vp.toPixel(cab.anchor_m), p = vp.toPixel(cab.end_m), x = vp.toPixel(scene.mass_m);
    const auto* near_end = s.at(a[0] + 0.9 * (p[0] - a[0]), a[1] + 0.9 * (p[1] - a[1]));
    EXPECT_LE(channelDistance(near_end, cab.color), kCoreColourTol) << "cable " << idx + 1 << " near P_i: " << rgb(near_end);
    const double gx = a[0] + 0.9 * (x[0] - a[0]), gy = a[1] + 0.9 * (x[1] - a[1]);
    const double ux = p[0] - a[0], uy = p[1] - a[1], len = std::hypot(ux, uy);
    const double off_px = std::abs((gx - a[0]) * uy - (gy - a[1]) * ux) / len;   // distance from the cable's axis
    ASSERT_GT(off_px, kAwayFromLine_px) << "the test's geometry: the centre-bound cable must be off the drawn one";
    EXPECT_GT(channelDistance(s.at(gx, gy), cab.color), kLikeColourTol)
        << "cable " << idx + 1 << " colour where a cable to the centre would be: " << rgb(s.at(gx, gy));
  }
  // Each attachment point: a dark dot (the mass's colour, R, G, B < 60).
  for (const auto& P : scene.platform->attachments_m) {
    const auto o = vp.toPixel(P);
    const auto* dot = s.at(o[0], o[1]);
    EXPECT_TRUE(dot[0] < 60 && dot[1] < 60 && dot[2] < 60) << "attachment dot at " << o[0] << ", " << o[1] << ": " << rgb(dot);
  }
  // The theta mark: dark (the mass's near-black, R, G, B < 60) halfway
  // from X to its end, and the body's light fill beside it, off the mark
  // (10 px along the platform's y axis), bluish-grey, not the background.
  const auto o = vp.toPixel(scene.platform->center_m), e = vp.toPixel(scene.platform->axis_end_m);
  const auto* mark = s.at(0.5 * (o[0] + e[0]), 0.5 * (o[1] + e[1]));
  EXPECT_TRUE(mark[0] < 60 && mark[1] < 60 && mark[2] < 60) << "theta mark colour " << rgb(mark);
  const double th = scene.platform->theta_rad;
  const auto* fill = s.at(0.5 * (o[0] + e[0]) - 10 * std::sin(th), 0.5 * (o[1] + e[1]) - 10 * std::cos(th));
  EXPECT_GT(fill[2], fill[0] + 10) << "platform fill " << rgb(fill);
  EXPECT_GT(std::abs(fill[0] - kBackgroundRGB[0]), 20) << "platform fill is not the background: " << rgb(fill);
  // No point-mass disc: the mass's disc would be dark out to 0.014 m (5 px
  // here); the platform's centre dot is 2.8 px in a 4 px white rim, so
  // 4.5 px from X, away from the mark (along -x of the platform), is not
  // dark.
  const auto* beside = s.at(o[0] - 4.5 * std::cos(th), o[1] + 4.5 * std::sin(th));
  EXPECT_FALSE(beside[0] < 60 && beside[1] < 60 && beside[2] < 60) << "a mass disc drawn under the platform: " << rgb(beside);
  // The reference pose: its faint outline is drawn somewhere on its edge
  // from vertex 1 to 2 (dashed: look along the edge for a pixel redder than
  // the background and than it is blue).
  const auto r0 = vp.toPixel(scene.reference_platform->outline_m[0]), r1 = vp.toPixel(scene.reference_platform->outline_m[1]);
  int orange = 0;
  for (double u = 0.1; u <= 0.9; u += 0.01) {
    const auto* p = s.at(r0[0] + u * (r1[0] - r0[0]), r0[1] + u * (r1[1] - r0[1]));
    orange += p[0] - p[2] > 40;
  }
  EXPECT_GT(orange, 20) << "the reference outline's dashes along its first edge (81 samples)";
}
