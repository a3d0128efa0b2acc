// The elastic cable (tension-only spring-damper, stiffness EA / L0) behind
// the same interface as the rigid cable: as EA grows, the elastic run
// converges to the rigid run. Runs through the scenario runner so the
// `robot.cable` keys are exercised too.
#include "run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace cddr {
namespace {

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

runner::RunOutput runWith(const std::vector<std::string>& extra) {
  // A slow, smooth circle on which every cable stays taut (no slack events
  // in the rigid run, checked below), so the models differ only by stretch.
  std::vector<std::string> o = {"allocator.method=exact", "trajectory.profile=smooth",
                                "trajectory.period=2.0", "simulation.duration=1.0",
                                "output.sample_hz=200", "allocator.min_tension=5"};
  o.insert(o.end(), extra.begin(), extra.end());
  return runner::runScenario(
      scenario::load(sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml", o));
}

double maxPositionDifference(const runner::RunOutput& a, const runner::RunOutput& b) {
  double worst = 0;
  const size_t n = std::min(a.result.samples.size(), b.result.samples.size());
  for (size_t k = 0; k < n; ++k)
    worst = std::max(worst, (a.result.samples[k].X - b.result.samples[k].X).norm());
  return worst;
}

TEST(ElasticCable, ConvergesToTheRigidCableAsStiffnessGrows) {
  const auto rigid = runWith({"robot.cable.model=rigid"});
  ASSERT_TRUE(rigid.summary.completed) << rigid.summary.failure;
  ASSERT_EQ(rigid.summary.slack_events, 0);
  std::vector<double> diffs;
  for (const char* EA : {"1.0e4", "1.0e5", "1.0e6"}) {
    const auto elastic = runWith({"robot.cable.model=elastic", std::string("robot.cable.stiffness_EA=") + EA,
                                  "robot.cable.damping=20"});
    ASSERT_TRUE(elastic.summary.completed) << EA << ": " << elastic.summary.failure;
    diffs.push_back(maxPositionDifference(rigid, elastic));
    std::printf("[ info     ] EA = %s N: max |X_elastic - X_rigid| = %.3g m\n", EA, diffs.back());
  }
  // Stretch is T L0 / EA: ~20 N x 0.6 m / 1e4 N = 1.2 mm at the softest. Each
  // tenfold stiffer cable must cut the difference by at least 3x (it is
  // proportional to 1/EA for a stiff spring; 3x leaves room for the
  // damper's and the controller's share), and the stiffest must be within
  // 0.1 mm of the rigid run.
  for (size_t i = 1; i < diffs.size(); ++i)
    EXPECT_LT(diffs[i], diffs[i - 1] / 3) << "EA step " << i << ": " << diffs[i - 1] << " -> " << diffs[i] << " m";
  EXPECT_LT(diffs.back(), 1e-4) << "EA = 1e6 N: " << diffs.back() << " m from the rigid run, tolerance 1e-4 m";
}

TEST(ElasticCable, StartsStretchedToTheFirstAllocatedTensions) {
  // At t = 0 an elastic cable carries the tension the controller first
  // allocates (the plant winds in delta = T l / (EA + T)), not zero: no cable
  // is slack at the start and the first row's tensions are the commanded
  // ones. The stretch is exact at rest (round-off of one division, 1e-9 N);
  // the damper adds nothing at rest.
  const auto elastic = runWith({"robot.cable.model=elastic", "robot.cable.stiffness_EA=1.0e5"});
  ASSERT_TRUE(elastic.summary.completed) << elastic.summary.failure;
  const PlantSample& first = elastic.result.samples.front();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(first.slack[i], 0) << "cable " << i + 1 << " is slack at t = 0";
    EXPECT_NEAR(first.tension_N[i], first.control.tension_cmd_N[i], 1e-9) << "cable " << i + 1;
  }
  EXPECT_EQ(elastic.summary.slack_events, 0);
}

}  // namespace
}  // namespace cddr
