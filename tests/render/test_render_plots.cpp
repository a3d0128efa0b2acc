// The run plots (render/src/plots.cpp), judged on the gnuplot script and
// data they generate (gnuplot itself is run, and every PNG must exist):
// waypoint markers in the path plot, the reference-against-limits plot of
// the types timed from the limits, and the pre-flight shading.
#include "synthetic_run.hpp"

#include <cddr/render/plots.hpp>
#include <cddr/render/timeseries.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace cddr::render;
namespace t = cddr::render::test;

namespace {

struct Plotted {
  std::vector<std::string> pngs;
  std::string script;   ///< plots.gp
  fs::path dir;         ///< the plots folder
};

/// Make a synthetic run with `p`, then plot it as renderRun does: scene.json
/// and summary.json through the run-output contract.
Plotted plot(const std::string& name, const t::SyntheticRun& p, bool with_summary = true) {
  const auto run = t::makeRun(t::scratchDir(name), p);
  const auto sc = cddr::runfiles::loadScene(run + "/" + cddr::runfiles::kScene);
  const auto ts = TimeSeries::load(run + "/" + cddr::runfiles::kTimeSeries);
  const auto sum = loadSummary(run + "/" + cddr::runfiles::kSummary);
  Plotted out;
  out.dir = fs::path(run) / cddr::runfiles::kPlots;
  out.pngs = writeRunPlots(out.dir.string(), sc, ts, with_summary ? &sum : nullptr);
  std::ifstream in(out.dir / "plots.gp");
  std::stringstream ss;
  ss << in.rdbuf();
  out.script = ss.str();
  return out;
}

/// The part of the script that draws `png`: from its `set output` to the next.
std::string block(const std::string& script, const std::string& png) {
  const std::size_t a = script.find("set output '" + png + "'");
  if (a == std::string::npos) return "";
  const std::size_t b = script.find("set output '", a + 1);
  return script.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

bool hasPng(const Plotted& p, const std::string& file) {
  for (const auto& png : p.pngs)
    if (fs::path(png).filename() == file) return fs::file_size(png) > 100;
  return false;
}

t::SyntheticRun lines(const std::string& profile) {
  t::SyntheticRun p;
  p.overrides = {"trajectory.type=lines", "trajectory.points=[[0, 0], [0.1, 0], [0.1, 0.1]]",
                 "trajectory.speed_profile=" + profile, "trajectory.max_speed=0.35",
                 "trajectory.max_acceleration=2.5", "trajectory.max_jerk=40"};
  return p;
}

}  // namespace

TEST(PlotsLimits, LinesSCurveHasSpeedAccelerationAndJerkAgainstTheScenariosLimits) {
  const Plotted p = plot("plots_lines_s", lines("s_curve"));
  ASSERT_TRUE(hasPng(p, "reference_limits.png"));
  EXPECT_EQ(fs::path(p.pngs.back()).filename(), "reference_limits.png") << "listed last, after path.png";
  const std::string b = block(p.script, "reference_limits.png");
  // Each limit is a constant line at the scenario's value, named in the key.
  EXPECT_TRUE(contains(b, ", 0.35 w l ")) << b;
  EXPECT_TRUE(contains(b, "limit max\\\\_speed = 0.35 m/s")) << b;
  EXPECT_TRUE(contains(b, ", 2.5 w l ")) << b;
  EXPECT_TRUE(contains(b, "limit max\\\\_acceleration = 2.5 m/s^2")) << b;
  EXPECT_TRUE(contains(b, ", 40 w l ")) << b;
  EXPECT_TRUE(contains(b, "limit max\\\\_jerk = 40 m/s^3")) << b;
  EXPECT_TRUE(contains(b, "finite difference of \u1E8C_R between rows")) << "the jerk's title says how it is made";
  EXPECT_TRUE(contains(b, "from the vxr, vyr columns")) << "the speed is the reference velocity column's";
}

TEST(PlotsLimits, TrapezoidalAndWaypointsHaveNoJerkLimit) {
  for (const auto& [name, run] :
       {std::pair{"plots_lines_trap", lines("trapezoidal")},
        std::pair{"plots_waypoints_untimed", [] {
                    t::SyntheticRun w;
                    w.overrides = {"trajectory.type=waypoints", "trajectory.points=[[0, 0], [0.1, 0], [0.1, 0.1]]",
                                   "trajectory.max_speed=0.35", "trajectory.max_acceleration=2.5"};
                    return w;
                  }()}}) {
    const Plotted p = plot(name, run);
    ASSERT_TRUE(hasPng(p, "reference_limits.png")) << name;
    const std::string b = block(p.script, "reference_limits.png");
    EXPECT_TRUE(contains(b, "limit max\\\\_speed = 0.35 m/s")) << name;
    EXPECT_TRUE(contains(b, "limit max\\\\_acceleration = 2.5 m/s^2")) << name;
    EXPECT_FALSE(contains(b, "max\\\\_jerk")) << name << ": the jerk limit applies to s_curve only";
    EXPECT_TRUE(contains(b, "no jerk limit")) << name;
  }
}

TEST(PlotsLimits, OnlyTheTypesTimedFromTheLimitsHaveTheLimitsPlot) {
  t::SyntheticRun timed;
  timed.overrides = {"trajectory.type=waypoints", "trajectory.points=[[0, 0], [0.1, 0], [0.1, 0.1]]",
                     "trajectory.times=[0, 0.2, 0.5]"};
  t::SyntheticRun lissajous;
  lissajous.overrides = {"trajectory.type=lissajous", "trajectory.amplitude=[0.1, 0.05]"};
  for (const auto& [name, run] : {std::pair{"plots_waypoints_timed", timed}, std::pair{"plots_circle", t::SyntheticRun{}},
                                  std::pair{"plots_lissajous", lissajous}}) {
    const Plotted p = plot(name, run);
    EXPECT_EQ(p.pngs.size(), 7u) << name;
    EXPECT_FALSE(hasPng(p, "reference_limits.png")) << name;
    EXPECT_FALSE(fs::exists(p.dir / "reference_limits.png")) << name;
  }
}

TEST(PlotsLimits, DataAreTheReferenceSpeedAccelerationAndFiniteDifferenceJerk) {
  // The synthetic reference goes round a circle of radius r = 0.2 m at
  // w = 2 pi / 0.5 s: |V_R| = w r, |Xdd_R| = w^2 r, and the finite
  // difference of Xdd_R over dt is the chord 2 sin(w dt / 2) / dt w^2 r,
  // exact here, at the rows' midpoint.
  const t::SyntheticRun run = lines("s_curve");
  const Plotted p = plot("plots_limits_data", run);
  const double r = 0.2, w = 2 * M_PI / run.duration_s, dt = 1 / run.sample_hz;
  const double speed = w * r, accel = w * w * r, jerk = 2 * std::sin(w * dt / 2) / dt * w * w * r;
  // plots.dat holds 7 significant digits (%.7g), and the CSV the synthetic
  // run writes 10: 1e-6 relative covers both (the jerk's difference of two
  // accelerations loses w dt ~ 1e-2 of them, so 1e-4 there).
  constexpr double kDataRelTol = 1e-6, kJerkRelTol = 1e-4;
  std::ifstream in(p.dir / "plots.dat");
  std::string line;
  std::getline(in, line);
  ASSERT_TRUE(contains(line, "speed_r_mps accel_r_mps2 t_mid_s jerk_r_fd_mps3")) << line;
  const int n = run.cables, c_speed = 12 + 3 * n;   // 1-based gnuplot columns
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::vector<std::string> row;
    for (std::string c; cells >> c;) row.push_back(c);
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), std::size_t(std::lround(run.duration_s * run.sample_hz)) + 1);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(int(rows[k].size()), c_speed + 3);
    EXPECT_NEAR(std::stod(rows[k][c_speed - 1]), speed, kDataRelTol * speed) << "row " << k;
    EXPECT_NEAR(std::stod(rows[k][c_speed]), accel, kDataRelTol * accel) << "row " << k;
    if (k + 1 < rows.size()) {
      EXPECT_NEAR(std::stod(rows[k][c_speed + 1]), (k + 0.5) * dt, kDataRelTol) << "row " << k;
      EXPECT_NEAR(std::stod(rows[k][c_speed + 2]), jerk, kJerkRelTol * jerk) << "row " << k;
    } else {
      EXPECT_TRUE(std::isnan(std::stod(rows[k][c_speed + 2]))) << "no next row, no difference";
    }
  }
}

TEST(PlotsPreflight, FailedPreflightShadesItsIntervalsInTheTimePlots) {
  t::SyntheticRun run = lines("s_curve");
  run.preflight = "failed";
  run.preflight_failure = "wrench at t = 0.123 s, X_R = (0.1, 0.2) m";
  run.preflight_failed_fraction = 0.25;
  run.preflight_first_failure_s = 0.123;
  run.preflight_intervals = {{0.123, 0.2}, {0.31, 0.31}};
  const Plotted p = plot("plots_preflight", run);
  // The stretch as summary.json has it; the single failing sample [0.31,
  // 0.31] drawn one 1 ms sample wide around it.
  const std::string wide = " rect from 0.123, graph 0 to 0.2, graph 1 fc rgb '#7f7f7f' fs transparent solid 0.2 noborder behind";
  const std::string single = " rect from 0.3095, graph 0 to 0.3105, graph 1 fc rgb '#7f7f7f' fs transparent solid 0.2 noborder behind";
  for (const char* png : {"tracking_error.png", "reference_limits.png", "reference_position.png",
                          "reference_acceleration.png", "virtual_force.png", "cable_tensions.png", "motor_torques.png"}) {
    const std::string b = block(p.script, png);
    ASSERT_FALSE(b.empty()) << png;
    EXPECT_TRUE(contains(b, wide)) << png << ":\n" << b;
    EXPECT_TRUE(contains(b, single)) << png << ":\n" << b;
    EXPECT_TRUE(contains(b, "title 'pre-flight fails'")) << png << ": a key entry for the shading";
    EXPECT_TRUE(contains(b, "unset object")) << png << ": the shading ends with its plot";
  }
  EXPECT_FALSE(contains(block(p.script, "path.png"), "fs transparent solid 0.2")) << "not in the XY plot";
  // Slack shading (cable 2, 0.10 .. 0.15 s) keeps its own object numbers.
  EXPECT_TRUE(contains(block(p.script, "tracking_error.png"), "set object 1 rect from 0.1, graph 0"));
  EXPECT_TRUE(contains(block(p.script, "tracking_error.png"), "set object 2 rect from 0.123, graph 0"));
  EXPECT_TRUE(hasPng(p, "tracking_error.png"));
}

TEST(PlotsPreflight, NoShadingWhenThePreflightPassedWasNotRunOrThereIsNoSummary) {
  t::SyntheticRun ok;
  ok.preflight = "ok";
  t::SyntheticRun old;
  old.pre_preflight_summary = true;   // summary.json from before the pre-flight check
  t::SyntheticRun failed;
  failed.preflight = "failed";
  failed.preflight_intervals = {{0.1, 0.2}};
  for (const auto& [name, run, with_summary] :
       {std::tuple{"plots_preflight_ok", ok, true}, std::tuple{"plots_preflight_old", old, true},
        std::tuple{"plots_preflight_nosummary", failed, false}}) {
    const Plotted p = plot(name, run, with_summary);
    EXPECT_FALSE(contains(p.script, "pre-flight fails")) << name;
    EXPECT_FALSE(contains(p.script, "fs transparent solid 0.2 noborder behind")) << name;
    EXPECT_EQ(p.pngs.size(), 7u) << name;
  }
}

TEST(PlotsPath, WaypointsAreMarkedAndNumberedInTheXYPlot) {
  t::SyntheticRun run;
  run.overrides = {"trajectory.type=waypoints", "trajectory.points=[[0, 0], [0.1, 0], [0.1, 0.125], [0, 0]]",
                   "trajectory.times=[0, 0.1, 0.3, 0.5]"};
  const Plotted p = plot("plots_path_waypoints", run);
  const std::string b = block(p.script, "path.png");
  EXPECT_TRUE(contains(b, "$waypoints << EOD\n0 0\n0.1 0\n0.1 0.125\n0 0\nEOD\n")) << b;
  EXPECT_TRUE(contains(b, "$waypoint_labels << EOD\n0 0 \"1, 4\"\n0.1 0 \"2\"\n0.1 0.125 \"3\"\nEOD\n")) << b;
  EXPECT_TRUE(contains(b, "$waypoints u 1:2 w p")) << b;
  EXPECT_TRUE(contains(b, "$waypoint_labels u 1:2:3 w labels")) << b;
  EXPECT_TRUE(contains(b, "'plots.dat' u 2:3 w l")) << "the reference path is still drawn whole";
  // A circle has none.
  EXPECT_FALSE(contains(plot("plots_path_circle", t::SyntheticRun{}).script, "$waypoints"));
}

// ------------------------------------------------------------ rigid platforms

namespace {
t::SyntheticRun platformRun() {
  t::SyntheticRun p;
  p.attachments = {{-0.06, -0.04}, {0.06, -0.04}, {0.0, 0.05}};
  return p;
}
/// plots.dat's rows, split into cells (header line left out).
std::vector<std::vector<std::string>> dataRows(const fs::path& dir, std::string& header_line) {
  std::ifstream in(dir / "plots.dat");
  std::getline(in, header_line);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    std::vector<std::string> row;
    for (std::string c; cells >> c;) row.push_back(c);
    rows.push_back(row);
  }
  return rows;
}
}  // namespace

TEST(PlotsPlatform, OrientationErrorAndMomentPlotsExistWithTheirSeries) {
  const Plotted p = plot("plots_platform", platformRun());
  ASSERT_EQ(p.pngs.size(), 10u) << "the 7 plots and the platform's 3";
  for (const char* png : {"orientation.png", "orientation_error.png", "moment.png"})
    EXPECT_TRUE(hasPng(p, png)) << png;
  // plots.dat: the platform's five columns after the point mass's
  // 12 + 3n + 3 (1-based gnuplot numbering, n = 3 cables).
  const int c_theta = 12 + 3 * 3 + 4;
  const std::string theta = block(p.script, "orientation.png");
  EXPECT_TRUE(contains(theta, "u 1:" + std::to_string(c_theta) + " w l")) << theta;
  EXPECT_TRUE(contains(theta, "u 1:" + std::to_string(c_theta + 1) + " w l")) << theta;
  EXPECT_TRUE(contains(theta, "t '{/Symbol q}_R'")) << theta;
  const std::string err = block(p.script, "orientation_error.png");
  EXPECT_TRUE(contains(err, "u 1:" + std::to_string(c_theta + 2) + " w l")) << err;
  EXPECT_TRUE(contains(err, "set object 1 rect from 0.1, graph 0")) << "cable 2's slack shaded: " << err;
  const std::string moment = block(p.script, "moment.png");
  EXPECT_TRUE(contains(moment, "u 1:" + std::to_string(c_theta + 3) + " w l")) << moment;
  EXPECT_TRUE(contains(moment, "u 1:" + std::to_string(c_theta + 4) + " w l")) << moment;
  EXPECT_TRUE(contains(moment, "M_V (fvm\\_Nm)")) << moment;
  EXPECT_FALSE(contains(moment, "x1y2")) << "one axis: both moments in N m under the force reading";
  // The XY plot's settings do not leak into the plots over time after it:
  // the last x label and terminal size set before them are time's and the
  // plots' own.
  const std::size_t at = p.script.find("set output 'orientation.png'");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(p.script.substr(p.script.rfind("set xlabel", at), 23), "set xlabel 'time t (s)'");
  EXPECT_EQ(p.script.substr(p.script.rfind("set terminal", at), 34), "set terminal pngcairo size 900,500");
  EXPECT_LT(p.script.rfind("set size ratio -1", at), p.script.rfind("set size noratio", at));

  std::string header_line;
  const auto rows = dataRows(p.dir, header_line);
  ASSERT_TRUE(contains(header_line, "jerk_r_fd_mps3 theta_deg thetar_deg etheta_deg fvm_Nm moment_Nm")) << header_line;
  // The synthetic series: theta_R = 0.1 sin(w t), e_theta = 0.01 cos(w t),
  // theta = theta_R - e_theta (rad), moments 0.5 sin(2 w t) N m; plots.dat
  // holds 7 significant digits (and the CSV 10): 1e-6 relative, and 1e-9
  // absolute for values near zero.
  const double w = 2 * M_PI / 0.5;
  constexpr double kDataRelTol = 1e-6, kDataAbsTol = 1e-9;
  ASSERT_EQ(rows.size(), 501u);
  for (std::size_t k = 0; k < rows.size(); k += 50) {
    ASSERT_EQ(int(rows[k].size()), c_theta + 4) << "row " << k;
    const double t_s = k / 1000.0, deg = 180 / M_PI;
    const double expect[5] = {(0.1 * std::sin(w * t_s) - 0.01 * std::cos(w * t_s)) * deg, 0.1 * std::sin(w * t_s) * deg,
                              0.01 * std::cos(w * t_s) * deg, 0.5 * std::sin(2 * w * t_s), 0.5 * std::sin(2 * w * t_s)};
    for (int j = 0; j < 5; ++j) {
      const double found = std::stod(rows[k][c_theta - 1 + j]);
      EXPECT_NEAR(found, expect[j], kDataRelTol * std::abs(expect[j]) + kDataAbsTol)
          << "row " << k << ", platform column " << j + 1 << " of plots.dat";
    }
  }
}

TEST(PlotsPlatform, TorqueReadingPutsTheVirtualMomentOnItsOwnAxis) {
  t::SyntheticRun run = platformRun();
  run.overrides = {"controller.virtual_input=torque"};
  const Plotted p = plot("plots_platform_torque", run);
  const std::string moment = block(p.script, "moment.png");
  EXPECT_TRUE(contains(moment, "axes x1y2")) << moment;
  EXPECT_TRUE(contains(moment, "M_V (fvm\\_Nm2)")) << moment;
  EXPECT_TRUE(contains(moment, "N m^2, torque reading")) << moment;
  EXPECT_TRUE(contains(moment, "unset y2tics")) << "the second axis ends with its plot";
  EXPECT_TRUE(hasPng(p, "moment.png"));
}

TEST(PlotsPlatform, PointMassPlotsAreUnchanged) {
  const Plotted p = plot("plots_point_mass", t::SyntheticRun{});
  EXPECT_EQ(p.pngs.size(), 7u);
  for (const char* png : {"orientation.png", "orientation_error.png", "moment.png"}) {
    EXPECT_FALSE(fs::exists(p.dir / png)) << png;
    EXPECT_FALSE(contains(p.script, png)) << png;
  }
  std::string header_line;
  const auto rows = dataRows(p.dir, header_line);
  EXPECT_EQ(header_line.substr(header_line.size() - 15), " jerk_r_fd_mps3") << "the point mass's last column: " << header_line;
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().size(), std::size_t(12 + 3 * 3 + 3));
}
