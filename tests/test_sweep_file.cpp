// The sweep file (scenarios/loader/sweep_file.hpp): its bad inputs and their
// messages, the expansion of grid, zip and random axes, the validation of
// every case before anything runs.
#include "sweep_file.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace cddr::sweep {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// A folder with a small base scenario (base.yaml) that sweep texts name.
class SweepFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cddr_test_sweep_file_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "base.yaml") << "robot: {cables: 3, side: 1.0, mass: 1.5, pulley: {inertia: 0.0008}}\n"
                                         "controller: {kp: 2000, kd: 10}\n"
                                         "simulation: {model: reduced, duration: 0.2}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  SweepFile parse(const std::string& text) { return parseSweepFile(text, (dir_ / "s.yaml").string()); }

  /// The message of a rejected sweep text ("" when accepted).
  std::string error(const std::string& text) {
    try {
      parse(text);
    } catch (const SweepError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(SweepFileTest, UnknownKeysAreNamedWithTheirLineAndASuggestion) {
  EXPECT_THAT(error("base: base.yaml\naxes: {grid: {controller.kp: [1, 2]}}\nrendr: all\n"),
              HasSubstr("s.yaml:3: unknown key `rendr` (did you mean `render`?)"));
  EXPECT_THAT(error("base: base.yaml\naxes:\n  grd: {controller.kp: [1, 2]}\n"),
              HasSubstr("s.yaml:3: unknown key `axes.grd` (did you mean `grid`?)"));
}

TEST_F(SweepFileTest, AnAxisMustBeAValidSetPath) {
  // The same check, and message, as `cddr run --set controller.kpp=...`.
  EXPECT_THAT(error("base: base.yaml\naxes:\n  grid:\n    controller.kpp: [1, 2]\n"),
              HasSubstr("s.yaml:4: axis `controller.kpp`: unknown key `controller.kpp` (did you mean `controller.kp`?)"));
  EXPECT_THAT(error("base: base.yaml\naxes:\n  grid:\n    robot.mass.x: [1, 2]\n"),
              HasSubstr("`robot.mass` is a value, not a section"));
}

TEST_F(SweepFileTest, BadTypesAndRangesAreRejected) {
  EXPECT_THAT(error("base: base.yaml\naxes: {grid: {controller.kp: 5}}\n"),
              HasSubstr("s.yaml:2: axes.grid.controller.kp: expected a list of values, {linspace: [a, b, n]}"));
  EXPECT_THAT(error("base: base.yaml\naxes: {grid: {controller.kp: {linspace: [1, 2, 2.5]}}}\n"),
              HasSubstr("linspace count n must be a whole number (found `2.5`)"));
  EXPECT_THAT(error("base: base.yaml\naxes: {grid: {controller.kp: {logspace: [0, 2, 3]}}}\n"),
              HasSubstr("logspace needs a > 0 and b > 0"));
  EXPECT_THAT(error("base: base.yaml\naxes: {random: {samples: 0, robot.mass: {relative: 10}}}\n"),
              HasSubstr("samples must be in 1..100000 (found `0`)"));
  EXPECT_THAT(error("base: base.yaml\naxes: {random: {samples: 3, robot.mass: {relative: 150}}}\n"),
              HasSubstr("relative is a percentage in (0, 100)"));
  EXPECT_THAT(error("base: base.yaml\naxes: {random: {samples: 3, robot.mass: {uniform: [2, 1]}}}\n"),
              HasSubstr("uniform [a, b] needs a < b"));
  EXPECT_THAT(error("base: base.yaml\naxes: {random: {samples: 3, robot.cables: {uniform: [3, 4]}}}\n"),
              HasSubstr("a random axis needs a key holding one real number"));
  EXPECT_THAT(error("base: base.yaml\naxes: {grid: {controller.kp: [1]}}\nrender: {best: 2, by: peak_eror_m}\n"),
              HasSubstr("s.yaml:3: render.by: unknown summary figure `peak_eror_m` (did you mean `peak_error_m`?)"));
  EXPECT_THAT(error("axes: {grid: {controller.kp: [1]}}\n"), HasSubstr("base: missing"));
  EXPECT_THAT(error("base: base.yaml\naxes: {grid: {controller.kp: [1]}}\nscatter: [[peak_error_m]]\n"),
              HasSubstr("s.yaml:3: scatter: expected [x, y]: two summary figures, found a list of 1"));
  EXPECT_THAT(error("base: base.yaml\naxes: {grid: {controller.kp: [1]}}\nplots: [max_torq_Nm]\n"),
              HasSubstr("unknown summary figure `max_torq_Nm` (did you mean `max_torque_Nm`?)"));
}

TEST_F(SweepFileTest, ZipAxesMustHaveOneLength) {
  EXPECT_THAT(error("base: base.yaml\naxes:\n  zip:\n    robot.mass: [1, 2]\n    controller.kp: [1, 2, 3]\n"),
              HasSubstr("s.yaml:5: axes.zip.controller.kp: the zip axes vary together, so they need the same number "
                        "of values: `robot.mass` has 2, this one 3"));
}

TEST_F(SweepFileTest, AKeyIsSweptOnce) {
  EXPECT_THAT(error("base: base.yaml\naxes:\n  grid: {robot.mass: [1, 2]}\n  zip: {robot.mass: [1, 2]}\n"),
              HasSubstr("axis `robot.mass` is swept twice"));
}

TEST_F(SweepFileTest, GridTimesZipTimesRandomInDocumentedOrder) {
  const SweepFile s = parse(
      "base: base.yaml\nset: {simulation.duration: 0.1}\naxes:\n"
      "  grid:\n    controller.kp: [100, 200]\n    controller.kd: {linspace: [1, 3, 3]}\n"
      "  zip:\n    robot.mass: [1, 2]\n    robot.pulley.inertia: [0.001, 0.002]\n"
      "  random:\n    samples: 2\n    seed: 7\n    robot.pulley.damping: {uniform: [0.01, 0.02]}\n");
  const std::vector<Case> cases = expand(s);
  ASSERT_EQ(cases.size(), 2u * 3u * 2u * 2u);
  // index = ((g * Z) + z) * S + s, the last grid axis fastest.
  const Case& c = cases[((1 * 3 + 2) * 2 + 1) * 2 + 0];  // kp 200, kd 3, zip 1, sample 0
  EXPECT_EQ(c.values[0], "200");
  EXPECT_EQ(c.values[1], "3");
  EXPECT_EQ(c.values[2], "2");
  EXPECT_EQ(c.values[3], "0.002");
  EXPECT_EQ(c.overrides.front(), "simulation.duration=0.1");
  EXPECT_EQ(c.overrides[1], "controller.kp=200");
  EXPECT_EQ(cases[1].id, "0001");
  // Random sample s draws the same values in every grid/zip combination.
  EXPECT_EQ(cases[0].values[4], cases[2].values[4]);
  EXPECT_EQ(cases[1].values[4], cases[23].values[4]);
  EXPECT_NE(cases[0].values[4], cases[1].values[4]);
}

TEST_F(SweepFileTest, LinspaceAndLogspaceGiveRoundValues) {
  const auto cases = expand(parse("base: base.yaml\naxes:\n  grid:\n    controller.kp: {logspace: [250, 8000, 6]}\n"
                                  "    controller.kd: {linspace: [0.1, 0.5, 5]}\n"));
  ASSERT_EQ(cases.size(), 30u);
  std::vector<std::string> kp, kd;
  for (std::size_t i = 0; i < 6; ++i) kp.push_back(cases[i * 5].values[0]);
  for (std::size_t j = 0; j < 5; ++j) kd.push_back(cases[j].values[1]);
  EXPECT_EQ(kp, (std::vector<std::string>{"250", "500", "1000", "2000", "4000", "8000"}));
  EXPECT_EQ(kd, (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5"}));
}

TEST_F(SweepFileTest, RandomDrawsAreReproducibleFromTheSeed) {
  const std::string text = "base: base.yaml\naxes:\n  random:\n    samples: 50\n    seed: 3\n"
                           "    robot.mass: {relative: 20}\n    controller.kd: {normal: {mean: 10, std: 2}}\n";
  const auto a = expand(parse(text)), b = expand(parse(text));
  ASSERT_EQ(a.size(), 50u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].values, b[i].values) << "case " << i;
  std::string other = text;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  EXPECT_NE(expand(parse(other))[0].values, a[0].values);
}

TEST_F(SweepFileTest, RelativeDrawsLieAroundTheBaseValue) {
  // base.yaml's robot.mass is 1.5 kg: +-20 % is [1.2, 1.8]. 2000 uniform
  // draws: all inside, and their mean within 0.01 kg of 1.5 (the standard
  // error of the mean is 0.6 / sqrt(12 * 2000) = 0.0039 kg, so 0.01 is
  // 2.6 of them: a wrong centre (e.g. the default mass of 1 kg) fails it).
  const auto cases = expand(parse("base: base.yaml\naxes:\n  random:\n    samples: 2000\n    seed: 11\n"
                                  "    robot.mass: {relative: 20}\n"));
  double sum = 0, lo = 1e9, hi = -1e9;
  for (const Case& c : cases) {
    const double v = std::stod(c.values[0]);
    sum += v, lo = std::min(lo, v), hi = std::max(hi, v);
  }
  EXPECT_GE(lo, 1.2);
  EXPECT_LE(hi, 1.8);
  EXPECT_NEAR(sum / cases.size(), 1.5, 0.01) << "expected 1.5 +- 0.01, found " << sum / cases.size();
  // ... and they spread over the interval: the extremes within 2 % of its
  // ends (a draw further than 0.012 kg from 1.2 in 2000 has p = 0.96^2000).
  EXPECT_LT(lo, 1.212);
  EXPECT_GT(hi, 1.788);
}

TEST_F(SweepFileTest, ACaseTheScenarioRejectsIsNamedWithItsIndexAndOverrides) {
  const SweepFile s = parse("base: base.yaml\naxes:\n  grid:\n    controller.kp: [100, -5, 300]\n");
  const auto cases = expand(s);
  try {
    validateCases(s, cases);
    FAIL() << "a case with kp = -5 was accepted";
  } catch (const SweepError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("1 of 3 cases are rejected, so nothing was run"));
    EXPECT_THAT(m, HasSubstr("case 1 (controller.kp=-5): --set controller.kp=-5: controller.kp:"));
    EXPECT_THAT(m, ::testing::Not(HasSubstr("case 0"))) << m;
  }
}

TEST(ShippedSweeps, EveryShippedSweepLoadsAndEveryCaseValidates) {
  const char* source = std::getenv("CDDR_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "CDDR_SOURCE_DIR (set by ctest) names the source tree";
  int found = 0;
  for (const auto& e : fs::directory_iterator(fs::path(source) / "scenarios" / "sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    ++found;
    try {
      const SweepFile s = loadSweepFile(e.path().string());
      const auto cases = expand(s);
      EXPECT_FALSE(cases.empty()) << e.path();
      validateCases(s, cases);
    } catch (const std::exception& x) {
      ADD_FAILURE() << e.path() << ": " << x.what();
    }
  }
  EXPECT_EQ(found, 5) << "scenarios/sweeps/ ships five sweeps: kp_kd_grid, monte_carlo_mass_inertia, drivetrain_sizing, "
                         "stress_rigid and stress_beyond";
}

TEST_F(SweepFileTest, NumberTextReadsBackExactly) {
  EXPECT_EQ(numberText(100.0), "100");
  EXPECT_EQ(numberText(0.0008), "0.0008");
  EXPECT_EQ(numberText(1.0 / 3.0), "0.3333333333333333");
}

}  // namespace
}  // namespace cddr::sweep
