// High-fidelity regression: the paper's four cases (scenarios/paper/), run
// through the runner on both plants, held to the paper's statements
// (Williams, Part II, section "Simulation results") and to the invariants of
// unilateral cables.
//
// The paper's cases use Ipopt; these tests use the exact allocator on the
// same problem (test_allocator holds the two to 1e-6 N of each other) to keep
// the suite fast.
#include "paper.hpp"
#include "run.hpp"

#include <cddr/robot.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

namespace cddr {
namespace {

using runner::RunOutput;

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

/// One of the paper's cases: cables 3 or 4, with or without feedforward, on
/// the simbody or reduced plant. Runs are cached within one test process.
const RunOutput& paperRun(int cables, bool feedforward, const std::string& plant) {
  static std::map<std::string, RunOutput> cache;
  const std::string name = std::string(cables == 3 ? "three" : "four") + "_cable_" +
                           (feedforward ? "feedforward" : "no_feedforward");
  const std::string key = name + "/" + plant;
  auto it = cache.find(key);
  if (it == cache.end()) {
    const auto s = scenario::load(sourceDir() + "/scenarios/paper/" + name + ".yaml",
                                          {"simulation.model=" + plant, "allocator.method=exact"});
    it = cache.emplace(key, runner::runScenario(s)).first;
    EXPECT_TRUE(it->second.summary.completed) << key << ": " << it->second.summary.failure;
  }
  return it->second;
}

const char* kPlants[] = {"reduced", "simbody"};

// "The feedforward term has cut the tracking error nearly in half" (3 and 4
// cables). Asserted as a ratio of peak errors of at least 1.5: "nearly half"
// read generously, still far from the ratio 1 of no effect. Measured: 3.3
// (3 cables) and 2.5 (4 cables) on both plants.
TEST(Paper, FeedforwardCutsThePeakError) {
  const double kMinRatio = runfiles::paperData().feedforward_ratio_min;  // paper.json: 1.5
  for (const char* plant : kPlants)
    for (int n : {3, 4}) {
      const double with = paperRun(n, true, plant).summary.peak_error_m;
      const double without = paperRun(n, false, plant).summary.peak_error_m;
      EXPECT_GE(without / with, kMinRatio)
          << n << " cables, " << plant << ": peak error " << without * 1e3 << " mm without, "
          << with * 1e3 << " mm with feedforward";
    }
}

// "The tracking errors for the 4-cable CDDR (without and with the feedforward
// term) are worse than those of the 3-cable CDDR." Strictly larger peak and
// RMS error; measured margins are 10 % (no feedforward) to 40 % (feedforward).
TEST(Paper, FourCablesTrackWorseThanThree) {
  for (const char* plant : kPlants)
    for (bool ff : {false, true}) {
      const auto& three = paperRun(3, ff, plant).summary;
      const auto& four = paperRun(4, ff, plant).summary;
      EXPECT_GT(four.peak_error_m, three.peak_error_m)
          << plant << (ff ? ", feedforward" : ", no feedforward");
      EXPECT_GT(four.rms_error_m, three.rms_error_m)
          << plant << (ff ? ", feedforward" : ", no feedforward");
    }
}

// "For both cases, the peak errors occurred after the halfway point in the
// circle, when the velocity is the greatest": t_peak > T/2 = 0.5 s.
TEST(Paper, PeakErrorComesAfterTheHalfwayPoint) {
  for (const char* plant : kPlants)
    for (int n : {3, 4})
      for (bool ff : {false, true}) {
        const auto& s = paperRun(n, ff, plant).summary;
        EXPECT_GT(s.t_peak_s, 0.5) << n << " cables, " << plant << ", ff " << ff;
      }
}

// "Without feedforward the peak errors were approximately +-4 cm" (3 cables,
// Fig. 8): the larger per-axis peak within the band of paper.json (the
// comparison report's criterion), 29.8 mm against [28, 52] mm. The
// magnitude |e| peaks at 40.5 mm: e_x and e_y peak at different times.
// (With feedforward the paper reads ~2 cm; this model gives 9 mm per axis,
// 12 mm in |e|: the README's reproduction table says so, and the report
// shows that statement as differing.)
TEST(Paper, ThreeCablePeakErrorWithoutFeedforwardIsAboutFourCentimetres) {
  const runfiles::PaperData& paper = runfiles::paperData();
  const runfiles::PaperCase* c = paper.find(3, false);
  ASSERT_NE(c, nullptr);
  const auto& s = paperRun(3, false, "reduced").summary;
  const double peak = std::max(s.peak_error_x_m, s.peak_error_y_m);
  EXPECT_NEAR(peak, c->peak_error_m, paper.peak_error_band * c->peak_error_m)
      << "larger per-axis peak " << peak << " m; paper " << c->peak_error_m << " m, band +-"
      << 100 * paper.peak_error_band << " %";
}

// "All three cable tensions dip below zero in Fig. 9c ... Note that all
// simulated actuator torques remain positive" (and the same for 4 cables,
// Figs. 11c-d). In the reduced model (the paper's), tensions from eq. (4)
// go negative while tau stays >= r T_min > 0.
TEST(Paper, ReducedTensionsDipBelowZeroWhileTorquesStayPositive) {
  for (int n : {3, 4}) {
    const RunOutput& run = paperRun(n, true, "reduced");
    EXPECT_LT(run.summary.min_tension_N, 0.0) << n << " cables";
    EXPECT_GT(run.summary.min_torque_Nm, 0.0) << n << " cables";
    // Which cables dip: the paper says all three (3 cables, Fig. 9c); here
    // cables 2 and 3 dip (to -2.2 N) and cable 1 bottoms out at 0.96 N, so
    // the assertion is "more than one cable", and the README says so. For 4
    // cables the paper says "some cable tensions dip below zero" (Fig. 11c):
    // here cable 3 does (-1.6 N).
    Eigen::VectorXd lowest = Eigen::VectorXd::Constant(n, 1e9);
    for (const auto& row : run.result.samples) lowest = lowest.cwiseMin(row.tension_N);
    EXPECT_GE((lowest.array() < 0).count(), n == 3 ? 2 : 1) << n << " cables, lowest tensions "
                                                << lowest.transpose() << " N";
  }
}

// In the Simbody plant the same negative tensions cannot happen: the cables
// go slack instead (an event), and tighten again with an impact.
TEST(Paper, SimbodyCablesGoSlackWhereThePaperTensionsGoNegative) {
  for (int n : {3, 4}) {
    const RunOutput& run = paperRun(n, true, "simbody");
    EXPECT_GT(run.summary.slack_events, 0) << n << " cables";
    int slack = 0, taut = 0;
    for (const auto& e : run.result.events) (e.kind == CableEventKind::Slack ? slack : taut)++;
    EXPECT_EQ(slack, run.summary.slack_events);
    // Every cable that went slack before the end tightened again (the
    // circle ends at rest with the controller pulling every cable).
    EXPECT_EQ(taut, slack) << n << " cables";
  }
}

// Unilateral cable invariants over every sample of the Simbody paper runs:
//  - a taut cable's tension (the constraint multiplier) is >= 0, to the
//    resolver's round-off threshold (1e-9 N) plus the witness localization
//    slop (1e-6 N);
//  - a slack cable is not stretched: its free length L0 - d >= 0, to the
//    constraint tolerance 1e-10 m times 100 for the integrator's drift
//    between projections;
//  - a taut cable satisfies the constraint |X - A| + r beta = L0 to that
//    tolerance.
TEST(Paper, SimbodyCableInvariantsHoldAtEverySample) {
  constexpr double kTensionTol_N = 1e-6;
  constexpr double kLengthTol_m = 1e-8;
  for (int n : {3, 4})
    for (bool ff : {false, true}) {
      const RunOutput& run = paperRun(n, ff, "simbody");
      const Robot robot(run.scenario.robot);
      for (const auto& row : run.result.samples) {
        const VecN d = robot.cableLengths(robot.pose(row.X)) + robot.radii().cwiseProduct(row.beta_rad);
        for (int i = 0; i < n; ++i) {
          const double gap = robot.initialLengths()[i] - d[i];
          if (row.slack[i]) {
            ASSERT_GE(gap, -kLengthTol_m) << "slack cable " << i + 1 << " stretched at t = "
                                          << row.t_s << " s (n = " << n << ")";
            ASSERT_EQ(row.tension_N[i], 0.0);
          } else {
            ASSERT_GE(row.tension_N[i], -kTensionTol_N)
                << "taut cable " << i + 1 << " pushes at t = " << row.t_s << " s";
            ASSERT_NEAR(gap, 0.0, kLengthTol_m) << "cable " << i + 1 << " at t = " << row.t_s;
          }
        }
      }
    }
}

// Until the first cable goes slack the two plants solve the same equations
// (eq. 11 with the same controller), so they agree. Tolerance: both
// integrate at accuracy 1e-7 relative; over 0.66 s of a 1 m/s motion with a
// stiff PD loop (Kp/M_eq ~ 1e3 s^-2), the observed difference is ~1e-6 m;
// 2e-5 m is 1/500 of the 1 cm tracking error being compared.
TEST(Paper, SimbodyAgreesWithReducedUntilTheFirstSlackEvent) {
  constexpr double kAgree_m = 2e-5;
  for (int n : {3, 4}) {
    const RunOutput& sim = paperRun(n, true, "simbody");
    const RunOutput& red = paperRun(n, true, "reduced");
    ASSERT_FALSE(sim.result.events.empty());
    const double tSlack = sim.result.events.front().t_s;
    ASSERT_EQ(sim.result.samples.size(), red.result.samples.size());
    double worst = 0, tWorst = 0;
    for (size_t k = 0; k < sim.result.samples.size(); ++k) {
      if (sim.result.samples[k].t_s >= tSlack) break;
      const double d = (sim.result.samples[k].X - red.result.samples[k].X).norm();
      if (d > worst) { worst = d; tWorst = sim.result.samples[k].t_s; }
    }
    EXPECT_LE(worst, kAgree_m) << n << " cables: |X_simbody - X_reduced| = " << worst
                               << " m at t = " << tWorst << " s (first slack at " << tSlack
                               << " s), tolerance " << kAgree_m << " m";
  }
}

// Feedforward "nearly zero" final error versus "small" without (3 cables).
TEST(Paper, FeedforwardEndsCloserToTheTarget) {
  for (const char* plant : kPlants) {
    const auto& with = paperRun(3, true, plant).summary;
    const auto& without = paperRun(3, false, plant).summary;
    EXPECT_LT(with.final_error_m, without.final_error_m) << plant;
  }
}

// "The virtual Cartesian force inputs, cable tensions, and actuator torques
// for the control with feedforward are significantly less than for the same
// variables in the non-feedforward case" (3 cables, Figs. 9b-d).
TEST(Paper, FeedforwardNeedsLessTensionAndTorque) {
  const auto& with = paperRun(3, true, "reduced").summary;
  const auto& without = paperRun(3, false, "reduced").summary;
  EXPECT_LT(with.max_cmd_tension_N, without.max_cmd_tension_N);
  EXPECT_LT(with.max_torque_Nm, without.max_torque_Nm);
}

}  // namespace
}  // namespace cddr
