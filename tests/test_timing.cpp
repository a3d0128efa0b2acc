// The timing of a run (plugin/src/run_clock.hpp), the same in both plants:
// samples on the requested grid and at the end, held torques that change only
// at the control ticks, whatever the pair of rates, and output sampling that
// does not change the physics.
#include "../plugin/src/run_clock.hpp"
#include "taut_circle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace cddr {
namespace {

Robot paperTriangle() {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
  return Robot(p);
}

std::shared_ptr<const CartesianController> tautCircleAt(double rate_hz) {
  CircleParams cp;
  cp.radius_m = 0.1;
  cp.period_s = 2.0;
  cp.profile = CircleProfile::Smooth;
  ControllerParams params;
  params.rate_hz = rate_hz;
  return std::make_shared<CartesianController>(std::make_shared<const Robot>(paperTriangle()), makeCircle(cp),
                                               makeExactAllocator(TensionLimits{5.0, 1e9}), params);
}

/// The paper's 3-cable circle with feedforward (Sec. 5, 1 s): two slack
/// events on the Simbody plant.
std::shared_ptr<const CartesianController> paperCircleAt(double rate_hz) {
  ControllerParams params;
  params.rate_hz = rate_hz;
  return std::make_shared<CartesianController>(std::make_shared<const Robot>(paperTriangle()),
                                               makeCircle(CircleParams{}),
                                               makeExactAllocator(TensionLimits{1.0, 1e9}), params);
}

// ----------------------------------------------------------------- the clock

TEST(RunClock, SamplesAreOnTheGridAndEndAtTheDuration) {
  struct Case { double duration, sample_hz; long samples; double second; };
  // {0, 1/f, 2/f, ...} strictly before the end, then the end itself.
  for (const Case c : {Case{1.0, 1000, 1001, 1e-3}, Case{1.0, 0.5, 2, 1.0}, Case{2.0, 0.7, 3, 1 / 0.7},
                       Case{1.0, 137, 138, 1 / 137.0}, Case{0.3, 10, 4, 0.1}}) {
    const detail::RunClock clock(c.duration, c.sample_hz, 0);
    EXPECT_EQ(clock.numSamples(), c.samples) << "duration " << c.duration << " s at " << c.sample_hz << " Hz";
    EXPECT_DOUBLE_EQ(clock.sampleTime(1), c.second);
    EXPECT_EQ(clock.sampleTime(clock.numSamples() - 1), c.duration);
    for (long k = 1; k < clock.numSamples(); ++k)
      EXPECT_GT(clock.sampleTime(k) - clock.sampleTime(k - 1), detail::kSameInstant_s) << "k = " << k;
  }
}

TEST(RunClock, TicksUpToAndIncludingTheEnd) {
  EXPECT_EQ(detail::RunClock(1.0, 1000, 1000).numTicks(), 1000);
  EXPECT_EQ(detail::RunClock(1.0, 1000, 333).numTicks(), 333);
  EXPECT_EQ(detail::RunClock(1.0, 1000, 0).numTicks(), 0);
  EXPECT_EQ(detail::RunClock(0.3, 1000, 10).tickTime(3), 0.3);  // 3 / 10 rounds to 0.30000000000000004
}

// ------------------------------------------------- both plants, any rates

struct Rates { double control_hz, sample_hz; };

std::string describe(const Rates& r) {
  return "control " + std::to_string(r.control_hz) + " Hz, samples " + std::to_string(r.sample_hz) + " Hz";
}

/// Every row on the clock's grid, strictly increasing; the held output was
/// computed at the last tick at or before the row (the controller output at
/// t = 0 before the first tick).
void expectOnTheGridWithHeldOutputFromTheLastTick(const SimulationResult& r, const detail::RunClock& clock,
                                                  double control_hz, const std::string& what) {
  ASSERT_TRUE(r.completed) << what << ": " << r.failure;
  ASSERT_EQ(static_cast<long>(r.samples.size()), clock.numSamples()) << what;
  for (size_t k = 0; k < r.samples.size(); ++k) {
    const double t = r.samples[k].t_s;
    EXPECT_NEAR(t, clock.sampleTime(static_cast<long>(k)), detail::kSameInstant_s) << what << ", row " << k;
    if (k > 0) {
      EXPECT_GT(t, r.samples[k - 1].t_s) << what << ", row " << k;
    }
    const double lastTick = std::floor(t * control_hz + 1e-6) / control_hz;
    EXPECT_NEAR(r.samples[k].control.t_s, lastTick, detail::kSameInstant_s)
        << what << ": the row at t = " << t << " s holds the output of t = " << r.samples[k].control.t_s
        << " s, expected the tick at " << lastTick << " s";
  }
}

TEST(Timing, BothPlantsAgreeAtEveryPairOfRatesOnATautCircle) {
  // Rates that divide 1 kHz and rates that do not, samples faster than,
  // equal to, slower than and not a multiple of the control rate.
  const Rates grid[] = {{100, 1000}, {200, 1000}, {250, 1000}, {333, 1000}, {400, 1000}, {500, 1000},
                        {1000, 1000}, {1000, 200}, {333, 137}, {250, 60}, {137, 500}};
  // The plants integrate the same held torques between the same ticks to a
  // relative accuracy of 1e-9 over 1 s; measured: 1e-13 m (1 kHz) to 3e-10 m
  // (100 Hz, where more motion happens between restarts). 1e-8 m is 30x that.
  constexpr double kAgree_m = 1e-8;
  for (const Rates& rates : grid) {
    const auto ctrl = tautCircleAt(rates.control_hz);
    SimulationOptions opt = testing::tautCircleOptions();
    opt.duration_s = 1.0;
    opt.sample_hz = rates.sample_hz;
    const auto simbody = SimbodyPlant(ctrl).simulate(opt);
    const auto reduced = ReducedPlant(ctrl).simulate(opt);
    const detail::RunClock clock(opt.duration_s, opt.sample_hz, rates.control_hz);
    expectOnTheGridWithHeldOutputFromTheLastTick(simbody, clock, rates.control_hz, "simbody, " + describe(rates));
    expectOnTheGridWithHeldOutputFromTheLastTick(reduced, clock, rates.control_hz, "reduced, " + describe(rates));
    EXPECT_TRUE(simbody.events.empty()) << describe(rates) << ": a cable went slack; the premise is broken";
    double worst = 0;
    for (size_t k = 0; k < std::min(simbody.samples.size(), reduced.samples.size()); ++k)
      worst = std::max(worst, (simbody.samples[k].X - reduced.samples[k].X).norm());
    EXPECT_LT(worst, kAgree_m) << describe(rates) << ": expected the plants within " << kAgree_m
                               << " m, found " << worst << " m";
  }
}

/// X at the instants common to two runs sampled differently.
double worstAtCommonTimes(const SimulationResult& a, const SimulationResult& b) {
  double worst = 0;
  size_t j = 0;
  for (const PlantSample& row : a.samples) {
    while (j < b.samples.size() && b.samples[j].t_s < row.t_s - detail::kSameInstant_s) ++j;
    if (j < b.samples.size() && std::abs(b.samples[j].t_s - row.t_s) <= detail::kSameInstant_s)
      worst = std::max(worst, (row.X - b.samples[j].X).norm());
  }
  return worst;
}

TEST(Timing, OutputSamplingDoesNotChangeThePhysics) {
  // The paper circle, with its slack and re-tightening events, sampled at
  // 1000, 500 and 137 Hz (common instants: every 2 ms for the first two, the
  // start and the end for all three), under continuous control and at 333 Hz.
  // Simbody steps past a sample and interpolates back, so its steps and
  // events do not depend on the samples: the same state to round-off
  // (measured 1e-15 m; 1e-12 m allowed). The reduced model stops at each
  // sample, which changes its steps: the same state to integrator accuracy
  // (1e-9 relative; measured 2e-10 m; 1e-8 m allowed).
  for (double rate : {0.0, 333.0}) {
    const auto ctrl = paperCircleAt(rate);
    for (const bool simbody : {true, false}) {
      const double kSame_m = simbody ? 1e-12 : 1e-8;
      auto run = [&](double sample_hz) {
        SimulationOptions opt;
        opt.accuracy = 1e-9;
        opt.sample_hz = sample_hz;
        return simbody ? SimbodyPlant(ctrl).simulate(opt) : ReducedPlant(ctrl).simulate(opt);
      };
      const auto r1000 = run(1000), r500 = run(500), r137 = run(137);
      const std::string what = std::string(simbody ? "simbody" : "reduced") + ", control at " + std::to_string(rate) + " Hz";
      ASSERT_TRUE(r1000.completed && r500.completed && r137.completed) << what;
      if (simbody) {
        EXPECT_FALSE(r1000.events.empty()) << what << ": the case should have slack events";
      }
      EXPECT_LT(worstAtCommonTimes(r1000, r500), kSame_m) << what << ", 1000 vs 500 Hz";
      EXPECT_LT(worstAtCommonTimes(r1000, r137), kSame_m) << what << ", 1000 vs 137 Hz";
      EXPECT_LT((r1000.samples.back().X - r137.samples.back().X).norm(), kSame_m) << what << ", at the end";
      if (simbody) {
        ASSERT_EQ(r1000.events.size(), r137.events.size()) << what;
        for (size_t e = 0; e < r1000.events.size(); ++e)
          // The witnesses localize each event within 1e-9 s on the same
          // steps; 1e-6 s leaves room for the state differing by round-off.
          EXPECT_NEAR(r1000.events[e].t_s, r137.events[e].t_s, 1e-6) << what << ", event " << e;
      }
    }
  }
}

TEST(Timing, SimbodySamplingLeavesAStiffRunBitForBitTheSame) {
  // scenarios/beyond/coulomb_friction.yaml: the paper circle with Coulomb
  // friction at the pulleys (tau_c = 0.02 N m regularised over w_s = 1e-3
  // rad/s, a stiff law), continuous control, three cable events. Its steps
  // amplify any round-off, so this sees whether the samples touch the
  // integration at all. They used to: when the integrator was asked to stop
  // at each sample (and interpolated inside Simbody), 1000 Hz and 10 Hz
  // output gave states 8.4e-9 m apart at t = 1 s. Now the integrator never
  // sees the samples, and the state at the common instants (every 0.1 s)
  // and the event times must be identical, not just close.
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01, 0.02, 1e-3});
  CircleParams circle;
  circle.radius_m = 0.2165;
  const auto ctrl = std::make_shared<CartesianController>(std::make_shared<const Robot>(Robot(p)), makeCircle(circle),
                                                          makeExactAllocator(TensionLimits{1.0, 1e9}), ControllerParams{});
  auto run = [&](double sample_hz) {
    SimulationOptions opt;
    opt.sample_hz = sample_hz;
    return SimbodyPlant(ctrl).simulate(opt);
  };
  const auto fine = run(1000), coarse = run(10);
  ASSERT_TRUE(fine.completed && coarse.completed);
  ASSERT_GE(fine.events.size(), 2u) << "the case should have cable events";
  ASSERT_EQ(coarse.samples.size(), 11u);
  size_t common = 0;
  for (const PlantSample& row : coarse.samples)
    for (const PlantSample& f : fine.samples)
      if (std::abs(f.t_s - row.t_s) <= detail::kSameInstant_s) {
        ++common;
        EXPECT_EQ(f.X.x(), row.X.x()) << "x at t = " << row.t_s << " s, 1000 vs 10 Hz output, "
                                      << (f.X - row.X).norm() << " m apart";
        EXPECT_EQ(f.X.y(), row.X.y()) << "y at t = " << row.t_s << " s, 1000 vs 10 Hz output, "
                                      << (f.X - row.X).norm() << " m apart";
        EXPECT_EQ(f.betad_radps, row.betad_radps) << "pulley rates at t = " << row.t_s << " s";
      }
  EXPECT_EQ(common, 11u);
  ASSERT_EQ(fine.events.size(), coarse.events.size());
  for (size_t e = 0; e < fine.events.size(); ++e)
    EXPECT_EQ(fine.events[e].t_s, coarse.events[e].t_s) << "event " << e;
}

TEST(Timing, RowsCarryTheReferenceAtTheirOwnTime) {
  // Under 100 Hz control the held output's reference is up to 10 ms old; the
  // row's own reference must be X_R(t_s), evaluated independently here.
  const auto ctrl = paperCircleAt(100);
  SimulationOptions opt;
  opt.sample_hz = 1000;
  const auto r = ReducedPlant(ctrl).simulate(opt);
  ASSERT_TRUE(r.completed) << r.failure;
  const auto reference = makeCircle(CircleParams{});
  double stale = 0;
  for (const PlantSample& row : r.samples) {
    EXPECT_EQ(row.ref.X, reference->at(row.t_s).X) << "t = " << row.t_s;
    EXPECT_EQ(row.ref.Xdd, reference->at(row.t_s).Xdd) << "t = " << row.t_s;
    stale = std::max(stale, (row.control.ref.X - row.ref.X).norm());
  }
  // The held reference does lag: X_R moves ~1.4 m/s at mid-circle, 10 ms old.
  EXPECT_GT(stale, 1e-3) << "the held output's reference should be older than the row";
}


TEST(FailurePolicy, IsThePlantsOwnInBothPlants) {
  // SimulationOptions' policy, applied by the run driver whatever the plant:
  // a streak of allocations that are not Optimal, leaving the polygon, and
  // the caller's stop, each ending the run at the row that decides it, with
  // that row kept.
  for (const bool simbody : {false, true}) {
    const std::string plant = simbody ? "simbody" : "reduced";
    auto run = [&](std::shared_ptr<const CartesianController> ctrl, const SimulationOptions& opt) {
      return simbody ? SimbodyPlant(ctrl).simulate(opt) : ReducedPlant(ctrl).simulate(opt);
    };
    // T_max below what the circle needs: no allocation is Optimal.
    auto tight = std::make_shared<CartesianController>(std::make_shared<const Robot>(paperTriangle()),
                                                       makeCircle(CircleParams{}),
                                                       makeExactAllocator(TensionLimits{1.0, 1.2}), ControllerParams{});
    SimulationOptions opt;
    opt.max_consecutive_allocator_failures = 5;
    auto r = run(tight, opt);
    EXPECT_FALSE(r.completed) << plant;
    EXPECT_EQ(r.failure_kind, "allocator_infeasible") << plant << ": " << r.failure;
    EXPECT_EQ(r.samples.size(), 6u) << plant << ": the run ends at the sixth row not Optimal";
    EXPECT_DOUBLE_EQ(r.failure_time_s, r.samples.back().t_s);

    // A circle too big for the triangle: the mass leaves it.
    CircleParams big;
    big.radius_m = 0.27;
    big.period_s = 0.4;
    big.start_angle_rad = -M_PI / 2;
    auto outside = std::make_shared<CartesianController>(std::make_shared<const Robot>(paperTriangle()), makeCircle(big),
                                                         makeExactAllocator(TensionLimits{1.0, 1e9}), ControllerParams{});
    SimulationOptions stop;
    stop.duration_s = 0.6;
    stop.stop_outside = true;
    r = run(outside, stop);
    EXPECT_EQ(r.failure_kind, "left_workspace") << plant << ": " << r.failure;
    ASSERT_FALSE(r.samples.empty());
    EXPECT_LT(insideDistance(paperTriangle().params().anchors_m, r.samples.back().X), 0.0) << plant;

    SimulationOptions caller;
    caller.on_sample = [](const PlantSample& row) { return row.t_s < 0.1 - 1e-12; };
    r = run(tautCircleAt(0), caller);
    EXPECT_EQ(r.failure_kind, "stopped") << plant;
    EXPECT_DOUBLE_EQ(r.samples.back().t_s, 0.1) << plant;
  }
}

}  // namespace
}  // namespace cddr
