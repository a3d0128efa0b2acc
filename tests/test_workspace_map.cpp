// The workspace map a user writes with `cddr workspace`: CSV and PNG from a
// scenario's robot, and the companion paper's claim that the whole base
// polygon of a regular CDDR is in its statics workspace when tensions are
// unbounded above.
#include "workspace_file.hpp"
#include "workspace_map.hpp"

#include <cddr/render/plots.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cddr {
namespace {

namespace fs = std::filesystem;

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

scenario::Model paper(int cables, const std::vector<std::string>& overrides = {}) {
  return scenario::load(sourceDir() + "/scenarios/paper/" + (cables == 3 ? "three" : "four") +
                                    "_cable_feedforward.yaml",
                                overrides);
}

TEST(WorkspaceMap, WholeBasePolygonIsFeasibleWithUnboundedTensions) {
  for (int n : {3, 4}) {
    const fs::path dir = fs::temp_directory_path() / ("cddr_ws_" + std::to_string(n) + "_" + std::to_string(::getpid()));
    runner::WorkspaceRequest req;
    req.grid = 41;
    req.force_N = 50;
    const auto r = runner::writeWorkspaceMap(paper(n), req, dir.string());
    EXPECT_GT(r.inside, 100) << n << " cables";
    EXPECT_EQ(r.feasible, r.inside) << n << " cables: every inside point, fraction " << r.fraction;
    std::ifstream csv(r.csv_path);
    std::string line;
    int rows = -1;
    while (std::getline(csv, line)) ++rows;
    EXPECT_EQ(rows, 41 * 41);
    const auto png = render::writeWorkspacePlots(dir.string()).at(0);
    EXPECT_GT(fs::file_size(png), 1000u);
    fs::remove_all(dir);
  }
}

TEST(WorkspaceMap, AFiniteTensionLimitShrinksTheFeasibleRegion) {
  // 10 N in 8 directions with T_max = 20 N: near the edges a cable would need
  // far more than 20 N, so part of the polygon drops out; with 200 N less does.
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_lim_" + std::to_string(::getpid()));
  runner::WorkspaceRequest req;
  req.grid = 41;
  const auto tight = runner::writeWorkspaceMap(paper(3, {"allocator.max_tension=20"}), req, dir.string());
  const auto loose = runner::writeWorkspaceMap(paper(3, {"allocator.max_tension=200"}), req, dir.string());
  EXPECT_LT(tight.fraction, loose.fraction);
  EXPECT_LT(tight.fraction, 0.9);
  EXPECT_GT(tight.fraction, 0.0);
  fs::remove_all(dir);
}

TEST(WorkspaceMap, TheMapHoldsTheWeightOfAVerticalRobot) {
  // The same robot and request at 0, 2 and 20 kg with g = -9.81 m/s^2 and
  // T_max = 100 N: every wrench of the map includes -m g, so the feasible
  // fraction must fall as the mass grows (it did not: 74.6 % at all three).
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_mass_" + std::to_string(::getpid()));
  runner::WorkspaceRequest req;
  req.grid = 41;
  double previous = 2.0;
  for (const char* mass : {"0.001", "2", "20"}) {
    const auto r = runner::writeWorkspaceMap(
        paper(3, {"allocator.max_tension=100", "robot.gravity=[0, -9.81]", std::string("robot.mass=") + mass}), req,
        dir.string());
    EXPECT_LT(r.fraction, previous) << "mass " << mass << " kg: " << r.fraction << " feasible";
    previous = r.fraction;
  }
  fs::remove_all(dir);
}

TEST(WorkspaceMap, BadRequestNamesTheOption) {
  runner::WorkspaceRequest req;
  req.grid = 1;
  try {
    runner::writeWorkspaceMap(paper(3), req, "/tmp/unused");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--grid"), std::string::npos) << e.what();
  }
}


// ------------------------------------------------------------ rigid platform

scenario::Model platformScenario(const std::vector<std::string>& overrides = {}) {
  return scenario::load(sourceDir() + "/scenarios/platform/rectangle_parallel.yaml", overrides);
}

/// A small, quick platform request: 15 x 15 grid, the range in 3-degree
/// steps up to 45 degrees.
runner::WorkspaceRequest smallPlatformRequest() {
  runner::WorkspaceRequest req;
  req.grid = 15;
  req.theta_max_deg = 45;
  req.theta_step_deg = 3;
  return req;
}

std::vector<std::string> csvRows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

TEST(WorkspaceMap, APlatformGetsBothTensionCasesWithTheirOrientationRanges) {
  // The parallel pattern with T in [5, 60] N: a "bounded" map (the
  // scenario's box) and an "unbounded" one (T >= 5 N); files named by case,
  // the range columns present, and the unbounded map at least as large as
  // the bounded one at every point (its tension set contains the box).
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_platform_" + std::to_string(::getpid()));
  const auto s = platformScenario({"allocator.max_tension=60"});
  const auto r = runner::writeWorkspaceMap(s, smallPlatformRequest(), dir.string());
  ASSERT_TRUE(r.platform);
  ASSERT_EQ(r.maps.size(), 2u);
  EXPECT_EQ(r.maps[0].tensions, "bounded");
  EXPECT_EQ(r.maps[0].max_tension_N, 60.0);
  EXPECT_EQ(r.maps[1].tensions, "unbounded");
  EXPECT_TRUE(std::isinf(r.maps[1].max_tension_N));
  EXPECT_EQ(r.wrenches, 16);  // 8 directions, each with +-M
  EXPECT_EQ(r.moment_Nm, runner::kDefaultTestMoment_Nm);
  EXPECT_EQ(fs::path(r.maps[0].csv_path).filename(), "workspace_bounded.csv");
  EXPECT_EQ(fs::path(r.maps[1].csv_path).filename(), "workspace_unbounded.csv");
  EXPECT_TRUE(fs::is_regular_file(dir / "workspace_summary.json"));
  EXPECT_FALSE(fs::exists(dir / "workspace.csv")) << "the point-mass file is not written for a platform";
  const auto bounded = csvRows(r.maps[0].csv_path), unbounded = csvRows(r.maps[1].csv_path);
  ASSERT_EQ(bounded.size(), 15u * 15u + 1);
  ASSERT_EQ(unbounded.size(), bounded.size());
  EXPECT_EQ(bounded[0], "x_m,y_m,inside,pose_inside,feasible,wrenches_feasible,range_deg,range_pos_deg,range_neg_deg");
  // Each row: x, y, inside, pose_inside, feasible, wrenches_feasible, range, +, -.
  auto fields = [](const std::string& row) {
    std::vector<double> v;
    std::stringstream ss(row);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    return v;
  };
  // Ranges are known to one bisection interval, 3 / 2^7 deg.
  const double tol_deg = 3.0 / (1 << runner::kOrientationBisections);
  int rangesDefined = 0;
  for (size_t k = 1; k < bounded.size(); ++k) {
    const auto b = fields(bounded[k]), u = fields(unbounded[k]);
    ASSERT_EQ(b.size(), 9u) << bounded[k];
    EXPECT_LE(b[4], u[4]) << "feasible at " << b[0] << ", " << b[1];
    EXPECT_LE(b[6], u[6] + tol_deg) << "range at " << b[0] << ", " << b[1];
    EXPECT_LE(b[4], b[3]) << "feasible needs the pose inside";
    EXPECT_EQ(b[6], std::min(b[7], b[8])) << "the symmetric range is the smaller side";
    if (b[6] >= 0) ++rangesDefined;
  }
  EXPECT_EQ(rangesDefined, r.maps[0].range_defined);
  EXPECT_GT(r.maps[0].range_defined, 0);
  EXPECT_LT(r.maps[0].fraction, r.maps[1].fraction) << "premise: T_max = 60 N matters";
  EXPECT_LE(r.maps[0].range_mean_deg, r.maps[1].range_mean_deg + tol_deg);

  const auto pngs = render::writeWorkspacePlots(dir.string());
  ASSERT_EQ(pngs.size(), 4u);
  EXPECT_EQ(fs::path(pngs[0]).filename(), "workspace_bounded.png");
  EXPECT_EQ(fs::path(pngs[1]).filename(), "orientation_range_bounded.png");
  EXPECT_EQ(fs::path(pngs[3]).filename(), "orientation_range_unbounded.png");
  for (const auto& png : pngs) EXPECT_GT(fs::file_size(png), 1000u) << png;
  fs::remove_all(dir);
}

TEST(WorkspaceMap, APlatformWithUnboundedTensionsGetsOneMap) {
  // The shipped scenario has no max_tension: the box is the unbounded case,
  // written once, as "unbounded".
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_platform_inf_" + std::to_string(::getpid()));
  const auto r = runner::writeWorkspaceMap(platformScenario(), smallPlatformRequest(), dir.string());
  ASSERT_EQ(r.maps.size(), 1u);
  EXPECT_EQ(r.maps[0].tensions, "unbounded");
  EXPECT_FALSE(fs::exists(dir / "workspace_bounded.csv"));
  fs::remove_all(dir);
}

/// The message of the std::invalid_argument that writeWorkspaceMap throws.
std::string rejection(const scenario::Model& s, const runner::WorkspaceRequest& req) {
  try {
    runner::writeWorkspaceMap(s, req, (fs::temp_directory_path() / "cddr_ws_unused").string());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(WorkspaceMap, BadPlatformOptionsAreRejectedByName) {
  const auto s = platformScenario({"allocator.max_tension=60"});
  struct Case {
    const char* expected;
    runner::WorkspaceRequest req;
  };
  std::vector<Case> cases;
  auto add = [&](const char* expected, auto&& set) {
    runner::WorkspaceRequest req = smallPlatformRequest();
    set(req);
    cases.push_back({expected, req});
  };
  add("--theta = 200 deg must be finite and in [-180, 180]", [](auto& r) { r.theta_deg = 200; });
  add("--theta = nan", [](auto& r) { r.theta_deg = std::nan(""); });
  add("--moment = -1 N m must be finite and >= 0", [](auto& r) { r.moment_Nm = -1; });
  add("--theta-max = 0 deg must be finite and in (0, 180]", [](auto& r) { r.theta_max_deg = 0; });
  add("--theta-max = 270 deg", [](auto& r) { r.theta_max_deg = 270; });
  add("--theta-step = 0 deg must be finite and in [0.01, 45]", [](auto& r) { r.theta_step_deg = 0; });
  add("--theta-step = 50 deg must be finite and in [0.01, 45]", [](auto& r) { r.theta_step_deg = 50; });
  add("--grid = 1", [](auto& r) { r.grid = 1; });
  for (const Case& c : cases) {
    const std::string m = rejection(s, c.req);
    EXPECT_NE(m.find(c.expected), std::string::npos) << "expected: " << c.expected << "\nfound: " << m;
  }
}

TEST(WorkspaceMap, PlatformOptionsAreRefusedForAPointMass) {
  // The point-mass map is today's; an orientation option there is a mistake
  // worth saying, not something to ignore.
  for (const char* option : {"--theta", "--moment", "--theta-max", "--theta-step"}) {
    runner::WorkspaceRequest req;
    req.grid = 5;
    const std::string o = option;
    if (o == "--theta") req.theta_deg = 10;
    if (o == "--moment") req.moment_Nm = 1;
    if (o == "--theta-max") req.theta_max_deg = 30;
    if (o == "--theta-step") req.theta_step_deg = 2;
    const std::string m = rejection(paper(3), req);
    EXPECT_NE(m.find(o + " applies to a rigid platform"), std::string::npos) << m;
    EXPECT_NE(m.find("point mass"), std::string::npos) << m;
  }
  // Without them a point mass writes its map and the summary the renderer
  // draws it from, and no platform file.
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_point_" + std::to_string(::getpid()));
  runner::WorkspaceRequest req;
  req.grid = 5;
  const auto r = runner::writeWorkspaceMap(paper(3), req, dir.string());
  EXPECT_FALSE(r.platform);
  EXPECT_TRUE(r.maps.empty());
  EXPECT_EQ(csvRows(r.csv_path).front(), "x_m,y_m,inside,feasible,forces_feasible");
  const auto summary = runfiles::loadWorkspace((dir / runfiles::kWorkspaceSummary).string());
  EXPECT_FALSE(summary.platform);
  ASSERT_EQ(summary.maps.size(), 1u);
  EXPECT_EQ(summary.maps[0].csv, "workspace.csv");
  EXPECT_EQ(summary.maps[0].feasible, r.feasible);
  EXPECT_FALSE(fs::exists(dir / "workspace_unbounded.csv"));
  fs::remove_all(dir);
  // A platform whose attachments are all at its centre exerts no moment.
  const std::string m = rejection(platformScenario({"robot.platform.attachments=[[0,0],[0,0],[0,0],[0,0]]"}),
                                  [] {
                                    runner::WorkspaceRequest r;
                                    r.grid = 5;
                                    r.moment_Nm = 1;
                                    return r;
                                  }());
  EXPECT_NE(m.find("--moment applies to a rigid platform"), std::string::npos) << m;
}

// ------------------------------------------------------ torque limits, path

TEST(WorkspaceMap, ATorqueLimitShrinksTheMapAndTheSummarySaysWhatItHonoured) {
  // The paper's triangle with unbounded tensions is feasible everywhere
  // (wrench closure); controller.tau_max = 1.5 N m on r = 0.05 m drums caps
  // every cable at 30 N at rest, so part of the polygon must drop out. The
  // summary records tau_max and the ceilings, and says which map is closure
  // only.
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_tau_" + std::to_string(::getpid()));
  runner::WorkspaceRequest req;
  req.grid = 41;
  req.force_N = 10;  // in 8 directions; 30 N per cable holds them near the centre only
  const auto open = runner::writeWorkspaceMap(paper(3), req, (dir / "open").string());
  const auto capped = runner::writeWorkspaceMap(paper(3, {"controller.tau_max=1.5"}), req, (dir / "capped").string());
  EXPECT_EQ(open.feasible, open.inside);
  EXPECT_LT(capped.fraction, 0.9 * open.fraction) << "with the torque limit: " << capped.fraction;
  EXPECT_GT(capped.feasible, 0);
  const auto a = runfiles::loadWorkspace(open.summary_path);
  const auto b = runfiles::loadWorkspace(capped.summary_path);
  EXPECT_TRUE(a.maps.at(0).closure_only);
  EXPECT_TRUE(std::isinf(a.tau_max_Nm));
  EXPECT_TRUE(a.torque_ceilings_N.empty());
  EXPECT_FALSE(b.maps.at(0).closure_only);
  EXPECT_EQ(b.tau_max_Nm, 1.5);
  ASSERT_EQ(b.torque_ceilings_N.size(), 3u);
  for (double c : b.torque_ceilings_N) EXPECT_NEAR(c, 30.0, 1e-12) << "1.5 N m / 0.05 m";
  EXPECT_GT(fs::file_size(render::writeWorkspacePlots((dir / "capped").string()).at(0)), 1000u);
  fs::remove_all(dir);
}

TEST(WorkspaceMap, TheSummaryHoldsTheScenariosPathForTheMaps) {
  // The paper's circle (radius 0.2165 m about the origin, 1 s), sampled over
  // the run: every point on the circle (to round-off of cos/sin, 1e-12 m).
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_path_" + std::to_string(::getpid()));
  runner::WorkspaceRequest req;
  req.grid = 11;
  const auto m = paper(3);
  const auto r = runner::writeWorkspaceMap(m, req, dir.string());
  const auto w = runfiles::loadWorkspace(r.summary_path);
  ASSERT_GE(w.path_m.size(), 100u);
  const Vec2 start = m.trajectory->at(0).X;
  EXPECT_NEAR(w.path_m.front()[0], start.x(), 1e-12);
  EXPECT_NEAR(w.path_m.front()[1], start.y(), 1e-12);
  for (const auto& p : w.path_m) EXPECT_NEAR(std::hypot(p[0], p[1]), 0.2165, 1e-12);
  fs::remove_all(dir);
}

TEST(WorkspaceMap, APlatformWithOnlyATorqueLimitGetsABoundedMap) {
  // T_max infinite but tau_max finite: the torque limit alone bounds the
  // cables, so the bounded map exists and is no larger than the unbounded.
  const fs::path dir = fs::temp_directory_path() / ("cddr_ws_ptau_" + std::to_string(::getpid()));
  const auto r = runner::writeWorkspaceMap(platformScenario({"allocator.max_tension=.inf", "controller.tau_max=2"}),
                                           smallPlatformRequest(), dir.string());
  ASSERT_EQ(r.maps.size(), 2u);
  EXPECT_EQ(r.maps[0].tensions, "bounded");
  EXPECT_LE(r.maps[0].feasible, r.maps[1].feasible);
  EXPECT_FALSE(r.written.maps.at(0).closure_only);
  EXPECT_TRUE(r.written.maps.at(1).closure_only);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cddr
