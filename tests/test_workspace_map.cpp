// The workspace map a user writes with `cddr workspace`: CSV and PNG from a
// scenario's robot, and the companion paper's claim that the whole base
// polygon of a regular CDDR is in its statics workspace when tensions are
// unbounded above.
#include "workspace_map.hpp"

#include <cddr/render/plots.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace cddr {
namespace {

namespace fs = std::filesystem;

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

scenario::Scenario paper(int cables, const std::vector<std::string>& overrides = {}) {
  return scenario::loadScenario(sourceDir() + "/scenarios/paper/" + (cables == 3 ? "three" : "four") +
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
    const auto png = render::writeWorkspacePlot(dir.string(), scenario::anchorPositions(paper(n).robot), "test");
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

}  // namespace
}  // namespace cddr
