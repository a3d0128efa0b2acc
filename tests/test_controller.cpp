// The controller beyond the paper: dynamic (slack-free) tension allocation,
// computed torque, motor torque limits, encoder quantisation and noise.
// Every run is the paper's 3-cable case (Sec. 5): L_B = 1 m, m = 1 kg,
// J = 0.0008 kg m^2, c = 0.01 N m s, r = 0.05 m, K_P = 2000, K_D = 10, the
// bang-bang circle of radius 0.2165 m in 1 s, T_min = 1 N.
#include "cddr/controller.hpp"
#include "cddr/reduced_plant.hpp"
#include "cddr/simbody_plant.hpp"

#include "../plugin/src/dense_qp.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace cddr {
namespace {

std::shared_ptr<const Robot> triangle(Vec2 external = Vec2::Zero()) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
  p.external_force_N = external;
  return std::make_shared<const Robot>(p);
}

std::shared_ptr<const CartesianController> paperController(ControllerParams cp = {},
                                                           std::shared_ptr<const Robot> robot = triangle()) {
  return std::make_shared<CartesianController>(robot, makeCircle(CircleParams{}),
                                               makeExactAllocator(TensionLimits{1.0, 1e9}), cp);
}

struct Metrics {
  double peak_error_m = 0, rms_error_m = 0;
  double min_tension_N = 1e300;      ///< the plant's tensions (eq. 4 or Simbody multipliers)
  double min_cmd_tension_N = 1e300;  ///< the allocator's T
  double max_cmd_tension_N = -1e300;
  double max_abs_tau_Nm = 0, min_tau_Nm = 1e300, max_tau_Nm = -1e300;
  int saturated_samples = 0;
  int limited_samples = 0;           ///< dynamic: acceleration cut back to what the limits allow
  int not_optimal_samples = 0;       ///< allocation status other than Optimal
  int slack_events = 0;
  bool completed = false;
};

Metrics run(const Plant& plant, double sample_hz = 1000) {
  SimulationOptions opt;
  opt.sample_hz = sample_hz;
  opt.accuracy = 1e-9;
  const SimulationResult r = plant.simulate(opt);
  Metrics m;
  m.completed = r.completed;
  double sum2 = 0;
  for (const PlantSample& s : r.samples) {
    const double e = (s.ref.X - s.X).norm();  // true error: X_R at the sample's own time
    m.peak_error_m = std::max(m.peak_error_m, e);
    sum2 += e * e;
    m.min_tension_N = std::min(m.min_tension_N, s.tension_N.minCoeff());
    m.min_cmd_tension_N = std::min(m.min_cmd_tension_N, s.control.tension_cmd_N.minCoeff());
    m.max_cmd_tension_N = std::max(m.max_cmd_tension_N, s.control.tension_cmd_N.maxCoeff());
    m.max_abs_tau_Nm = std::max(m.max_abs_tau_Nm, s.control.tau_Nm.cwiseAbs().maxCoeff());
    m.min_tau_Nm = std::min(m.min_tau_Nm, s.control.tau_Nm.minCoeff());
    m.max_tau_Nm = std::max(m.max_tau_Nm, s.control.tau_Nm.maxCoeff());
    if (s.control.saturated) ++m.saturated_samples;
    if (s.control.acceleration_shortfall_mps2 > 0) ++m.limited_samples;
    if (s.control.status != AllocationStatus::Optimal) ++m.not_optimal_samples;
  }
  m.rms_error_m = std::sqrt(sum2 / std::max<size_t>(1, r.samples.size()));
  for (const CableEvent& ev : r.events)
    if (ev.kind == CableEventKind::Slack) ++m.slack_events;
  return m;
}

void print(const char* label, const Metrics& m) {
  std::printf("[ metrics  ] %-34s peak %.6f m  rms %.6f m  min T %.4f N  min T_cmd %.4f N  tau [%.4f, %.4f] N m  "
              "saturated %d  limited %d  not optimal %d  slack events %d\n",
              label, m.peak_error_m, m.rms_error_m, m.min_tension_N, m.min_cmd_tension_N, m.min_tau_Nm,
              m.max_tau_Nm, m.saturated_samples, m.limited_samples, m.not_optimal_samples, m.slack_events);
}

ControllerParams dynamicParams() {
  ControllerParams cp;
  cp.allocation = Allocation::Dynamic;
  return cp;
}

TEST(Controller, DefaultsAreEquation14WithStaticAllocationBitForBit) {
  // The default parameters must reproduce the paper's controller exactly:
  // F_V = M(X_R) Xdd_R + K_P e + K_D edot, S T = F_V, tau = r T (==, not near).
  auto ctrl = paperController();
  const Robot& robot = ctrl->robot();
  auto alloc = makeExactAllocator(TensionLimits{1.0, 1e9});
  const Vec2 X(0.05, -0.03), Xd(0.4, 0.2);
  const VecN beta = robot.pulleyAngles(robot.pose(X)), betad = robot.dBetadq(robot.pose(X)) * Xd;
  for (double t : {0.0, 0.3, 0.77}) {
    const ControlOutput out = ctrl->compute(t, beta, betad);
    const Vec2 Xh = robot.estimatePose(robot.lengthsFromAngles(beta), robot.pose(Vec2::Zero())).q;
    const Vec2 Xdh = robot.velocityFromRates(robot.pose(Xh), betad);
    const Reference ref = ctrl->trajectory().at(t);
    Vec2 F_V = 2000.0 * (ref.X - Xh) + 10.0 * (ref.Xd - Xdh);
    F_V += robot.massMatrix(robot.pose(ref.X)) * ref.Xdd;
    const AllocationResult a = alloc->allocate(Mat2N(robot.structureMatrix(robot.pose(Xh))), F_V);
    EXPECT_TRUE((out.F_V.array() == F_V.array()).all());
    EXPECT_TRUE((out.tau_Nm.array() == robot.radii().cwiseProduct(a.tensions_N).array()).all());
    EXPECT_FALSE(out.saturated);
    EXPECT_TRUE((out.beta_measured_rad.array() == beta.array()).all());
  }
}

TEST(Controller, DynamicAllocationKeepsTheReducedPlantsTensionsAtOrAboveTmin) {
  // Static allocation (the paper, Fig. 9c): the tensions of eq. (4) dip below
  // zero. Dynamic allocation compensates the pulley inertia and damping, so
  // the cables carry exactly the allocated T >= T_min = 1 N. Tolerance
  // kTensionTol_N = 1e-6 N: analytically T(eq. 4) = T_cmd (Xdd = Xdd_cmd);
  // what is left is round-off in M^-1 and FK (~1e-12 N).
  // The commanded acceleration is the one the static law produces on the
  // same plant, so the tracking is the same up to the integrator's error
  // (accuracy 1e-9 over 1 s: kSameTrackingTol_m = 1e-6 m).
  constexpr double kTensionTol_N = 1e-6;
  constexpr double kSameTrackingTol_m = 1e-6;
  const Metrics st = run(ReducedPlant(paperController()));
  const Metrics dy = run(ReducedPlant(paperController(dynamicParams())));
  print("reduced, PD+FF, static", st);
  print("reduced, PD+FF, dynamic", dy);
  ASSERT_TRUE(st.completed && dy.completed);
  EXPECT_LT(st.min_tension_N, 0.0) << "the paper's slack problem should be reproduced";
  EXPECT_GE(dy.min_tension_N, 1.0 - kTensionTol_N);
  EXPECT_LE(dy.peak_error_m, st.peak_error_m + kSameTrackingTol_m);
  EXPECT_NEAR(dy.rms_error_m, st.rms_error_m, kSameTrackingTol_m);
}

TEST(Controller, DynamicAllocationHasNoSlackEventsInSimbody) {
  // The unilateral Simbody cables: static allocation goes slack (the paper's
  // tensions dip below zero), dynamic allocation never does, and its
  // constraint tensions stay >= T_min up to the integrator's error
  // (kTensionTol_N = 1e-3 N at accuracy 1e-9 on tensions of ~10-60 N).
  // Taut rigid cables make Simbody the reduced model, so dynamic allocation
  // tracks in Simbody as in the reduced plant (kSamePlant_m = 1e-5 m:
  // two integrators at accuracy 1e-9 plus the constraint projection).
  constexpr double kTensionTol_N = 1e-3;
  constexpr double kSamePlant_m = 1e-5;
  const Metrics st = run(SimbodyPlant(paperController()));
  const Metrics dy = run(SimbodyPlant(paperController(dynamicParams())));
  print("simbody, PD+FF, static", st);
  print("simbody, PD+FF, dynamic", dy);
  ASSERT_TRUE(st.completed && dy.completed);
  EXPECT_GT(st.slack_events, 0);
  EXPECT_EQ(dy.slack_events, 0);
  EXPECT_GE(dy.min_tension_N, 1.0 - kTensionTol_N);
  const Metrics red = run(ReducedPlant(paperController(dynamicParams())));
  EXPECT_NEAR(dy.peak_error_m, red.peak_error_m, kSamePlant_m);
  EXPECT_NEAR(dy.rms_error_m, red.rms_error_m, kSamePlant_m);
}

TEST(Controller, ComputedTorqueTracksTheCircleFarBetterThanPdFeedforward) {
  // With exact feedback, the exact model and X(0) = X_R(0) at rest, computed
  // torque gives e'' + K_D/m e' + K_P/m e = 0 with e(0) = e'(0) = 0: e = 0.
  // The residual is integrator error (accuracy 1e-9): kComputedTorquePeak_m
  // = 1e-5 m, three orders below the paper's ~2 cm of PD+FF.
  constexpr double kComputedTorquePeak_m = 1e-5;
  ControllerParams ct;
  ct.law = ControlLaw::ComputedTorque;
  const Metrics pd = run(ReducedPlant(paperController()));
  const Metrics c = run(ReducedPlant(paperController(ct)));
  ct.allocation = Allocation::Dynamic;
  const Metrics cd = run(ReducedPlant(paperController(ct)));
  print("reduced, PD+FF, static", pd);
  print("reduced, computed torque, static", c);
  print("reduced, computed torque, dynamic", cd);
  EXPECT_LT(c.peak_error_m, kComputedTorquePeak_m);
  EXPECT_LT(c.rms_error_m, pd.rms_error_m);
  EXPECT_LT(c.peak_error_m, pd.peak_error_m);
  EXPECT_LT(cd.peak_error_m, kComputedTorquePeak_m);
  EXPECT_GE(cd.min_tension_N, 1.0 - 1e-6);
  // Sampled at 1 kHz (zero-order hold) computed torque still wins.
  ct.rate_hz = 1000;
  ct.allocation = Allocation::Static;
  ControllerParams pds;
  pds.rate_hz = 1000;
  const Metrics pd_s = run(ReducedPlant(paperController(pds)));
  const Metrics c_s = run(ReducedPlant(paperController(ct)));
  print("reduced 1 kHz, PD+FF, static", pd_s);
  print("reduced 1 kHz, computed torque", c_s);
  EXPECT_LT(c_s.peak_error_m, pd_s.peak_error_m);
}

TEST(Controller, StaticTorqueLimitsClipAndAreCounted) {
  // Limits set inside the unlimited run's torque range: every applied torque
  // is within [tau_min, tau_max] (exactly: the clip is the last operation),
  // and the clipped samples are flagged.
  const Metrics free_run = run(ReducedPlant(paperController()));
  ControllerParams cp;
  cp.tau_min_Nm = 0.05;  // 1 N of tension at r = 0.05 m
  cp.tau_max_Nm = 0.8 * free_run.max_tau_Nm;
  const Metrics lim = run(ReducedPlant(paperController(cp)));
  print("reduced, static, tau limited", lim);
  ASSERT_TRUE(lim.completed);
  EXPECT_GE(lim.min_tau_Nm, cp.tau_min_Nm);
  EXPECT_LE(lim.max_tau_Nm, cp.tau_max_Nm);
  EXPECT_GT(lim.saturated_samples, 0);
  EXPECT_EQ(free_run.saturated_samples, 0);
}

TEST(Controller, DynamicAllocationRespectsTorqueLimitsAsConstraints) {
  // Torque limits become tension bounds of the allocation; tau is within
  // them to round-off (kTorqueTol_Nm = 1e-9 N m, then clipped exactly).
  const Metrics free_run = run(ReducedPlant(paperController(dynamicParams())));
  ControllerParams cp = dynamicParams();
  cp.tau_min_Nm = 0.0;
  cp.tau_max_Nm = 0.8 * free_run.max_tau_Nm;
  const Metrics lim = run(ReducedPlant(paperController(cp)));
  print("reduced, dynamic, tau unlimited", free_run);
  print("reduced, dynamic, tau limited", lim);
  ASSERT_TRUE(lim.completed);
  EXPECT_GE(lim.min_tau_Nm, cp.tau_min_Nm);
  EXPECT_LE(lim.max_tau_Nm, cp.tau_max_Nm);
  EXPECT_GT(lim.saturated_samples, 0);
  // A limit that is never reached changes nothing.
  cp.tau_max_Nm = 10 * free_run.max_tau_Nm;
  cp.tau_min_Nm = -10 * free_run.max_tau_Nm;
  const Metrics loose = run(ReducedPlant(paperController(cp)));
  EXPECT_EQ(loose.saturated_samples, 0);
  EXPECT_NEAR(loose.peak_error_m, free_run.peak_error_m, 1e-12);
}

/// A dynamic-allocation run at binding limits: the limits did bind, every
/// allocation was Optimal, the plant's tensions stayed >= min_tension_N and
/// every torque within [tau_min, tau_max].
void expectLimitedWithinLimits(const Metrics& m, const ControllerParams& cp, double min_tension_N) {
  EXPECT_GT(m.limited_samples, 0) << "premise: the limits must bind";
  EXPECT_EQ(m.not_optimal_samples, 0);
  EXPECT_GE(m.min_tension_N, min_tension_N);
  EXPECT_GE(m.min_tau_Nm, cp.tau_min_Nm);
  EXPECT_LE(m.max_tau_Nm, cp.tau_max_Nm);
}

TEST(Controller, DynamicAllocationAtTightTorqueLimitsKeepsCablesTautInSimbody) {
  // tau in [0.05, 1.8] N m, below the 2.27 N m the paper's run needs: the
  // law's acceleration is then out of reach for part of the circle. Dynamic
  // allocation delivers the closest acceleration the limits allow, so the
  // Simbody cables stay taut at T >= T_min (kTensionTol_N = 1e-3 N, the
  // integrator's error as in DynamicAllocationHasNoSlackEventsInSimbody)
  // with every motor inside its limits and every allocation Optimal, where
  // clipping the static allocation slackens cables.
  constexpr double kTensionTol_N = 1e-3;
  ControllerParams cp = dynamicParams();
  cp.tau_min_Nm = 0.05;
  cp.tau_max_Nm = 1.8;
  ControllerParams clip;
  clip.tau_min_Nm = cp.tau_min_Nm;
  clip.tau_max_Nm = cp.tau_max_Nm;
  const Metrics dy = run(SimbodyPlant(paperController(cp)));
  const Metrics st = run(SimbodyPlant(paperController(clip)));
  print("simbody, dynamic, tau in [0.05, 1.8]", dy);
  print("simbody, static clipped, same limits", st);
  ASSERT_TRUE(dy.completed && st.completed);
  EXPECT_GT(st.slack_events, 0) << "premise: clipped static torques slacken a cable";
  EXPECT_EQ(dy.slack_events, 0);
  expectLimitedWithinLimits(dy, cp, 1.0 - kTensionTol_N);
}

TEST(Controller, DynamicAllocationWithTensionAndTorqueLimitsTogether) {
  // T_max = 25 N and tau in [0.05, 1.8] N m: at speed the motors cannot
  // brake a pulley paying out cable (tau >= 0.05) and the cable may not pull
  // harder (T <= 25 N), so even zero acceleration is out of reach at times;
  // the allocation then starts from the tensions of least limit violation
  // (none is needed here) and still delivers the closest acceleration. Every
  // sample stays Optimal with the cables in [T_min, T_max] (kTensionTol_N =
  // 1e-6 N: the reduced plant's tensions equal the allocated ones to
  // round-off) and the torques in their limits. The circle is then out of
  // the robot's reach: the error grows to ~0.1 m, which is not asserted.
  constexpr double kTensionTol_N = 1e-6;
  ControllerParams cp = dynamicParams();
  cp.tau_min_Nm = 0.05;
  cp.tau_max_Nm = 1.8;
  auto ctrl = std::make_shared<CartesianController>(triangle(), makeCircle(CircleParams{}),
                                                    makeExactAllocator(TensionLimits{1.0, 25.0}), cp);
  const Metrics m = run(ReducedPlant(ctrl));
  print("reduced, dynamic, T <= 25 N, tau in [0.05, 1.8]", m);
  ASSERT_TRUE(m.completed);
  expectLimitedWithinLimits(m, cp, 1.0 - kTensionTol_N);
  EXPECT_LE(m.max_cmd_tension_N, 25.0 + kTensionTol_N);
}

TEST(Controller, WhenNoTensionsMeetTheLimitsTheyAreRelaxedConsistently) {
  // tau_max = 0.04 N m < r T_min = 0.05 N m: no tensions in [T_min, T_max]
  // are reachable at all. The allocation says so (Infeasible) and relaxes the
  // tension limits as little as the torque limit allows: every cable below
  // T_min but still pulling, every torque within its limit, and the torques
  // the model's for those tensions (kModelTol_Nm = 1e-9 N m of round-off),
  // so the plant's cables carry what was allocated.
  constexpr double kModelTol_Nm = 1e-9;
  ControllerParams cp = dynamicParams();
  cp.tau_max_Nm = 0.04;
  auto ctrl = paperController(cp);
  const Robot& robot = ctrl->robot();
  const Vec2 X(0.01, 0.02);
  const VecN beta = robot.pulleyAngles(robot.pose(X)), betad = VecN::Zero(3);
  const ControlOutput out = ctrl->compute(0.0, beta, betad);
  EXPECT_EQ(out.status, AllocationStatus::Infeasible);
  EXPECT_LE(out.tau_Nm.maxCoeff(), cp.tau_max_Nm + kModelTol_Nm);
  EXPECT_GT(out.tension_cmd_N.minCoeff(), 0.0);
  EXPECT_LT(out.tension_cmd_N.minCoeff(), 1.0);
  const Mat2N S = robot.structureMatrix(robot.pose(X));
  const Vec2 a = S * out.tension_cmd_N / robot.params().mass_kg;
  const VecN model = robot.radii().cwiseProduct(out.tension_cmd_N) +
                     robot.inertias().cwiseProduct(robot.dBetadq(robot.pose(X)) * a);  // betad = 0
  EXPECT_LE((model - out.tau_Nm).cwiseAbs().maxCoeff(), kModelTol_Nm)
      << "expected " << model.transpose() << ", found " << out.tau_Nm.transpose();
}

TEST(Controller, LimitedAccelerationIsTheClosestTheLimitsAllow) {
  // At one instant where the limits bind, perturbing the delivered tensions
  // along any feasible direction cannot bring S T closer to the law's cable
  // force. Checked by sampling: 2000 random tension vectors near the answer,
  // kept when they satisfy every limit (with the torques recomputed from the
  // model), none has a smaller wrench error (beyond 1e-9 N of round-off).
  ControllerParams cp = dynamicParams();
  cp.tau_min_Nm = 0.05;
  cp.tau_max_Nm = 1.8;
  auto ctrl = paperController(cp);
  ControllerParams free_cp = dynamicParams();
  auto free_ctrl = paperController(free_cp);
  const Robot& robot = ctrl->robot();
  // The reference at t = 0.42 s (2.2 m/s along the circle) missed by 2 cm:
  // K_P e = 40 N more than the limits can give.
  const Reference ref = ctrl->trajectory().at(0.42);
  const Vec2 X = ref.X + Vec2(0.02, 0.0);
  const VecN beta = robot.pulleyAngles(robot.pose(X)), betad = robot.dBetadq(robot.pose(X)) * ref.Xd;
  const ControlOutput out = ctrl->compute(0.42, beta, betad);
  const ControlOutput law = free_ctrl->compute(0.42, beta, betad);
  ASSERT_GT(out.acceleration_shortfall_mps2, 0.0) << "premise: the limits must bind here";
  ASSERT_EQ(out.status, AllocationStatus::Optimal);
  EXPECT_NEAR(out.acceleration_shortfall_mps2, (out.Xdd_cmd - law.Xdd_cmd).norm(), 1e-12);
  const Mat2N S = robot.structureMatrix(robot.pose(X));
  const double m = robot.params().mass_kg;
  const Vec2 W_law = m * law.Xdd_cmd;
  auto torques = [&](const VecN& T) {  // tau = R T + J betadd(a(T)) + C betad, a(T) = S T / m
    const Vec2 a = S * T / m;
    return VecN(robot.radii().cwiseProduct(T) +
                robot.inertias().cwiseProduct(robot.dBetadq(robot.pose(X)) * a +
                                              robot.dBetadqDot(robot.pose(X), robot.dofVector(ref.Xd)) * ref.Xd) +
                robot.dampings().cwiseProduct(betad));
  };
  const VecN tau = torques(out.tension_cmd_N);
  EXPECT_LE((tau - out.tau_Nm).cwiseAbs().maxCoeff(), 1e-9) << "tau does not follow from T and the model";
  EXPECT_GE(out.tension_cmd_N.minCoeff(), 1.0 - 1e-9);
  const double best = (S * out.tension_cmd_N - W_law).norm();
  std::mt19937 rng(11);
  std::normal_distribution<double> z(0.0, 1.0);
  int feasible = 0, better = 0;
  for (int k = 0; k < 2000; ++k) {
    VecN T = out.tension_cmd_N;
    for (int i = 0; i < 3; ++i) T[i] += 0.05 * z(rng);  // N
    const VecN t = torques(T);
    if (T.minCoeff() < 1.0 || t.minCoeff() < cp.tau_min_Nm || t.maxCoeff() > cp.tau_max_Nm) continue;
    ++feasible;
    if ((S * T - W_law).norm() < best - 1e-9) ++better;
  }
  std::printf("[ metrics  ] shortfall %.4f m/s^2, wrench error %.4f N, %d feasible perturbations, %d better\n",
              out.acceleration_shortfall_mps2, best, feasible, better);
  EXPECT_GT(feasible, 50) << "too few feasible samples to say anything";
  EXPECT_EQ(better, 0);
}

TEST(Controller, DynamicAllocationAtLimitsAlwaysFindsItsAnswer) {
  // Random states (inside the polygon, speeds up to 3 m/s, random times on
  // the circle) of 3- to 6-cable robots with tau in [0.05, 1.8] N m, where
  // tau_min = r T_min makes a cable's T_min row and torque row active
  // together and leaves the QP's H = S^T S + eps I ill-conditioned on the
  // working set: every allocation must end Optimal or (no tensions meet the
  // limits) Infeasible, never SolverFailed, and the limited ones must meet
  // the torque limits: the states where an active-set iteration can stall
  // on its working set.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int limited = 0, failed = 0, outside = 0;
  for (int n = 3; n <= 6; ++n) {
    RobotParams p;
    p.anchors_m = regularPolygonAnchors(n, 1.0);
    p.pulleys.assign(n, Pulley{0.05, 0.0008, 0.01});
    const auto robot = std::make_shared<const Robot>(p);
    ControllerParams cp = dynamicParams();
    cp.tau_min_Nm = 0.05;
    cp.tau_max_Nm = 1.8;
    auto ctrl = paperController(cp, robot);
    for (int k = 0; k < 2500; ++k) {
      const Vec2 X(0.3 * u(rng), 0.3 * u(rng)), Xd(3.0 * u(rng), 3.0 * u(rng));
      if (!robot->isInside(X, 0.05)) continue;
      const ControlOutput out =
          ctrl->compute(0.5 + 0.5 * u(rng), robot->pulleyAngles(robot->pose(X)), robot->dBetadq(robot->pose(X)) * Xd);
      if (out.status == AllocationStatus::SolverFailed) ++failed;
      if (out.acceleration_shortfall_mps2 > 0) {
        ++limited;
        if (out.tau_Nm.maxCoeff() > cp.tau_max_Nm + 1e-9 || out.tau_Nm.minCoeff() < cp.tau_min_Nm - 1e-9) ++outside;
      }
    }
  }
  std::printf("[ metrics  ] random states: %d limited, %d solver failures, %d outside the torque limits\n", limited,
              failed, outside);
  EXPECT_GT(limited, 1000) << "premise: the limits must bind often";
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(outside, 0);
}

TEST(DenseQp, MatchesEnumerationOfActiveSets) {
  // Strictly convex QPs with 3-4 variables and up to 10 inequality rows,
  // feasible start x0: the optimum is the unique KKT point, found here by
  // trying every working set of size <= n (equality QP, then primal
  // feasibility and multipliers >= 0). kSameX = 1e-9: both are exact up to
  // the round-off of well-conditioned 7x7 solves.
  constexpr double kSameX = 1e-9;
  std::mt19937 rng(5);
  std::normal_distribution<double> z(0.0, 1.0);
  double worst = 0;
  int with_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 2, m = 4 + trial % 7;
    Eigen::MatrixXd L(n, n), A(m, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) L(i, j) = z(rng);
    const Eigen::MatrixXd H = L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd g(n), x0(n), b(m);
    for (int i = 0; i < n; ++i) g[i] = 3 * z(rng), x0[i] = z(rng);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) A(i, j) = z(rng);
      b[i] = A.row(i).dot(x0) - std::abs(z(rng));  // x0 strictly feasible
    }
    const detail::DenseQpResult r = detail::solveDenseQp(H, g, A, b, x0);
    ASSERT_TRUE(r.optimal) << "trial " << trial;
    ASSERT_GE((A * r.x - b).minCoeff(), -1e-12) << "trial " << trial << ": infeasible";
    // Enumeration.
    Eigen::VectorXd best;
    for (unsigned mask = 0; mask < (1u << m); ++mask) {
      const int k = __builtin_popcount(mask);
      if (k > n) continue;
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + k);
      K.topLeftCorner(n, n) = H;
      rhs.head(n) = -g;
      int a = 0;
      for (int i = 0; i < m; ++i) {
        if (!(mask & (1u << i))) continue;
        K.block(0, n + a, n, 1) = -A.row(i).transpose();
        K.block(n + a, 0, 1, n) = A.row(i);
        rhs[n + a] = b[i];
        ++a;
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
      if (lu.rank() < n + k) continue;
      const Eigen::VectorXd sol = lu.solve(rhs);
      const Eigen::VectorXd x = sol.head(n);
      if ((A * x - b).minCoeff() < -1e-10) continue;
      if (k > 0 && sol.tail(k).minCoeff() < -1e-10) continue;
      best = x;
      break;
    }
    ASSERT_EQ(best.size(), n) << "trial " << trial << ": enumeration found no KKT point";
    worst = std::max(worst, (best - r.x).norm());
    if (!r.active.empty()) ++with_active;
  }
  std::printf("[ metrics  ] 300 QPs: worst |x - x_enum| %.3e, %d with active constraints\n", worst, with_active);
  EXPECT_LE(worst, kSameX);
  EXPECT_GT(with_active, 100) << "premise: most cases must have active constraints";
}

TEST(Controller, DynamicAllocationCompensatesPulleyFriction) {
  // Coulomb friction tau_c = 0.02 N m at every pulley is 0.4 N of tension at
  // r = 0.05 m. Dynamic allocation adds -tau_f(betad) to the motor torque,
  // so the reduced plant's cables still carry exactly T >= T_min (same
  // kTensionTol_N = 1e-6 N as without friction). Without the compensation
  // (checked by removing it) the minimum is 0.64 N.
  constexpr double kTensionTol_N = 1e-6;
  RobotParams p = triangle()->params();
  for (auto& pulley : p.pulleys) pulley.coulomb_Nm = 0.02, pulley.coulomb_speed_radps = 1e-2;
  const auto robot = std::make_shared<const Robot>(p);
  const Metrics dy = run(ReducedPlant(paperController(dynamicParams(), robot)));
  print("reduced, dynamic, Coulomb 0.02 N m", dy);
  ASSERT_TRUE(dy.completed);
  EXPECT_GE(dy.min_tension_N, 1.0 - kTensionTol_N);
  EXPECT_LE(dy.min_cmd_tension_N, 1.0 + 1e-9) << "premise: T_min must be active somewhere";
}

TEST(Controller, DynamicAllocationMovesTheMassAsStaticAllocationWhileCablesAreTaut) {
  // Both allocations produce the same F_V = S tau / r on eq. (11): dynamic
  // allocation only moves tension into the null space of S and pays the
  // pulley terms explicitly. So in Simbody the two runs coincide until the
  // static run's first slack event (kSameMotion_m = 1e-6 m: two runs at
  // accuracy 1e-9), and from then on dynamic allocation follows the
  // taut-cable (reduced) model the controller was designed for.
  constexpr double kSameMotion_m = 1e-6;
  SimulationOptions opt;
  opt.sample_hz = 1000;
  opt.accuracy = 1e-9;
  const SimulationResult st = SimbodyPlant(paperController()).simulate(opt);
  const SimulationResult dy = SimbodyPlant(paperController(dynamicParams())).simulate(opt);
  ASSERT_TRUE(st.completed && dy.completed);
  ASSERT_FALSE(st.events.empty()) << "premise: the static run goes slack";
  const double t_slack = st.events.front().t_s;
  double worst = 0;
  size_t compared = 0;
  for (size_t k = 0; k < std::min(st.samples.size(), dy.samples.size()) && st.samples[k].t_s < t_slack; ++k) {
    worst = std::max(worst, (st.samples[k].X - dy.samples[k].X).norm());
    ++compared;
  }
  std::printf("[ metrics  ] first static slack at %.4f s; worst |X_static - X_dynamic| before it %.3e m (%zu samples)\n",
              t_slack, worst, compared);
  EXPECT_GT(compared, 100u);
  EXPECT_LE(worst, kSameMotion_m);
}

TEST(Controller, EncoderQuantisationErrorIsAtMostHalfACount) {
  // Per angle |beta_q - beta| <= pi / counts (half a count; plus 1e-15 rad of
  // round-off). Through least-squares FK (X = pinv(U) L to first order) the
  // position error is bounded by ||pinv(U)||_2 sqrt(n) r pi / counts; the
  // second-order term (~dL^2 / L ~ 1e-9 m) is covered by a factor 1.01.
  constexpr long kCounts = 4096;
  ControllerParams cp;
  cp.encoder_counts_per_rev = kCounts;
  auto ctrl = paperController(cp);
  const Robot& robot = ctrl->robot();
  const double half_count = M_PI / kCounts;
  double worst_angle = 0, worst_ratio = 0;
  for (double x = -0.25; x <= 0.25; x += 0.01) {
    for (double y = -0.2; y <= 0.3; y += 0.01) {
      const Vec2 X(x, y);
      if (!robot.isInside(X, 0.05)) continue;
      const VecN beta = robot.pulleyAngles(robot.pose(X));
      const VecN q = ctrl->measureAngles(0.0, beta);
      worst_angle = std::max(worst_angle, (q - beta).cwiseAbs().maxCoeff());
      const ControlOutput out = ctrl->compute(0.0, beta, VecN::Zero(3));
      const MatN2 U = robot.lengthJacobian(robot.pose(X));
      const Eigen::MatrixXd pinv = (U.transpose() * U).inverse() * U.transpose();
      const double bound = pinv.norm() * std::sqrt(3.0) * 0.05 * half_count;  // Frobenius >= 2-norm
      worst_ratio = std::max(worst_ratio, (out.X_hat - X).norm() / bound);
    }
  }
  std::printf("[ metrics  ] quantisation: worst angle error %.3e rad (half count %.3e), worst X error / bound %.3f\n",
              worst_angle, half_count, worst_ratio);
  EXPECT_LE(worst_angle, half_count + 1e-15);
  EXPECT_GT(worst_angle, 0.5 * half_count) << "quantisation does not seem to be applied";
  EXPECT_LE(worst_ratio, 1.01);
  EXPECT_DOUBLE_EQ(quantizeAngle(0.3, 0), 0.3);
}

TEST(Controller, EncoderNoiseIsGaussianAndAFunctionOfTimeOnly) {
  // Same (seed, t) -> same reading regardless of call order; sample std of
  // 20000 draws within 3% of sigma (std error of the std is 0.5%, so 6 sigma),
  // mean within 0.03 sigma (4 standard errors).
  ControllerParams cp;
  cp.encoder_noise_rad = 1e-3;
  auto ctrl = paperController(cp);
  const VecN beta = VecN::Zero(3);
  const VecN a = ctrl->measureAngles(0.123, beta);
  ctrl->measureAngles(0.5, beta);
  EXPECT_TRUE((ctrl->measureAngles(0.123, beta).array() == a.array()).all());
  EXPECT_FALSE((ctrl->measureAngles(0.124, beta).array() == a.array()).all());
  double sum = 0, sum2 = 0;
  const int kDraws = 20000;
  for (int k = 0; k < kDraws; ++k) {
    const double z = hashedGaussian(7, k * 1e-4, k % 3);
    sum += z;
    sum2 += z * z;
  }
  const double mean = sum / kDraws, sd = std::sqrt(sum2 / kDraws - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_NEAR(sd, 1.0, 0.03);
  // Closed loop with noise stays near the noise-free tracking: 1e-3 rad on
  // r = 5 cm is 50 um of length; the PD loop passes it with gain ~1, so the
  // peak error moves by less than 1 mm. Sampled at 1 kHz: noise that is a
  // function of t is discontinuous, which a continuous controller would
  // make the adaptive integrator resolve step by step.
  cp.rate_hz = 1000;
  ControllerParams clean_cp;
  clean_cp.rate_hz = 1000;
  const Metrics clean = run(ReducedPlant(paperController(clean_cp)));
  const Metrics noisy = run(ReducedPlant(paperController(cp)));
  print("reduced, PD+FF, noise 1e-3 rad", noisy);
  EXPECT_NEAR(noisy.peak_error_m, clean.peak_error_m, 1e-3);
}

TEST(Controller, DifferencedRatesAreTheBackwardDifferenceOfTheReadings) {
  // Exactly (==) (q(t1) - q(t0)) / (t1 - t0) of the quantised readings, and
  // zero at the first sample, whatever the true rates passed in.
  ControllerParams cp;
  cp.rate_hz = 1000;
  cp.encoder_counts_per_rev = 4096;
  cp.rate_measurement = RateMeasurement::Differenced;
  auto ctrl = paperController(cp);
  const Robot& robot = ctrl->robot();
  const Vec2 X0(0.05, -0.03), X1(0.0512, -0.0297);
  const VecN beta0 = robot.pulleyAngles(robot.pose(X0)), beta1 = robot.pulleyAngles(robot.pose(X1));
  const VecN bogus = VecN::Constant(3, 123.0);  // true rates: must not be used
  const ControlOutput first = ctrl->compute(0.100, beta0, bogus, nullptr);
  EXPECT_TRUE((first.betad_measured_radps.array() == 0.0).all());
  const ControlOutput next = ctrl->compute(0.101, beta1, bogus, &first);
  const VecN expected = (ctrl->measureAngles(0.101, beta1) - ctrl->measureAngles(0.100, beta0)) / (0.101 - 0.100);
  EXPECT_TRUE((next.betad_measured_radps.array() == expected.array()).all())
      << "expected " << expected.transpose() << ", found " << next.betad_measured_radps.transpose();
  EXPECT_LE((next.Xd_hat - robot.velocityFromRates(robot.pose(next.X_hat), expected)).norm(), 1e-15);
  // A continuous controller cannot difference.
  cp.rate_hz = 0;
  EXPECT_THROW(paperController(cp), std::invalid_argument);
}

TEST(Controller, DifferencedRateErrorIsBoundedByQuantisationAndLag) {
  // Closed loop, 1 kHz, 4096 counts. The backward difference over h = 1 ms
  // of readings that are each within half a count of the truth is within
  // 2 pi / (counts h) (one count over h) of the secant slope, a mean of the
  // rate over the interval, so within max |betad(s) - betad(t_k)| of the rate
  // at its end; that is taken as the largest change of the rate between
  // samples, max_k |betad_k - betad_k-1|; x 1.01 because a rate that is not
  // monotone within an interval can stray slightly beyond its sampled
  // change (the measured worst errors sit 1.5x inside the bound). It covers the jumps of
  // the rates at the Simbody cable impacts too. The quantisation must
  // reach the rates (error above half a count over h somewhere) and the loop
  // must still track (peak error within 1 mm of the exact-rate run: the
  // rate noise is 1.5 rad/s, 0.08 m/s on r = 5 cm, 0.8 N through K_D).
  constexpr long kCounts = 4096;
  constexpr double h = 1e-3;  // s
  ControllerParams cp;
  cp.rate_hz = 1000;
  cp.encoder_counts_per_rev = kCounts;
  cp.rate_measurement = RateMeasurement::Differenced;
  SimulationOptions opt;
  opt.sample_hz = 1000;
  opt.accuracy = 1e-9;
  // Both plants: each hands the controller its previous held output.
  for (const char* plant : {"reduced", "simbody"}) {
    const auto ctrl = paperController(cp);
    const SimulationResult r = std::string(plant) == "reduced" ? ReducedPlant(ctrl).simulate(opt)
                                                               : SimbodyPlant(ctrl).simulate(opt);
    ASSERT_TRUE(r.completed) << plant;
    double max_change = 0, worst = 0;
    for (size_t k = 1; k < r.samples.size(); ++k) {
      max_change = std::max(max_change, (r.samples[k].betad_radps - r.samples[k - 1].betad_radps)
                                            .cwiseAbs().maxCoeff());
      worst = std::max(worst, (r.samples[k].control.betad_measured_radps - r.samples[k].betad_radps)
                                  .cwiseAbs().maxCoeff());
    }
    const double count_over_h = 2 * M_PI / kCounts / h;  // rad/s
    const double bound = 1.01 * (count_over_h + max_change);
    std::printf("[ metrics  ] %s, differenced rates: worst error %.4f rad/s, bound %.4f rad/s (one count / h "
                "%.4f, largest rate change per sample %.4f rad/s)\n", plant, worst, bound, count_over_h, max_change);
    EXPECT_LE(worst, bound) << plant;
    EXPECT_GT(worst, 0.5 * count_over_h) << plant << ": the quantisation does not seem to reach the rates";
  }
  ControllerParams exact_cp;
  exact_cp.rate_hz = 1000;
  exact_cp.encoder_counts_per_rev = kCounts;
  const Metrics exact = run(ReducedPlant(paperController(exact_cp)));
  const Metrics diff = run(ReducedPlant(paperController(cp)));
  print("reduced 1 kHz, 4096 counts, exact rates", exact);
  print("reduced 1 kHz, 4096 counts, differenced", diff);
  EXPECT_NEAR(diff.peak_error_m, exact.peak_error_m, 1e-3);
}

TEST(Controller, ComputedTorqueCompensatesAKnownExternalForce) {
  // F_ext enters eq. (11') as m g does; computed torque subtracts it from F_V.
  ControllerParams ct;
  ct.law = ControlLaw::ComputedTorque;
  const Vec2 F_ext(3.0, -4.0);
  auto with = paperController(ct, triangle(F_ext));
  auto without = paperController(ct, triangle());
  const Robot& robot = with->robot();
  const Vec2 X(0.02, 0.01);
  const VecN beta = robot.pulleyAngles(robot.pose(X)), betad = VecN::Zero(3);
  const Vec2 d = with->compute(0.2, beta, betad).F_V - without->compute(0.2, beta, betad).F_V;
  EXPECT_NEAR((d + F_ext).norm(), 0.0, 1e-12);
  RobotParams bad = robot.params();
  bad.external_force_N = Vec2(NAN, 0);
  EXPECT_THROW(Robot{bad}, std::invalid_argument);
}

/// A vertical triangle (g = -9.81 m/s^2 along y, m = 1 kg) holding a point
/// off the centroid under the paper's PD + feedforward, on the Simbody plant.
SimulationResult verticalHold(bool gravity_compensation, double duration_s, const Vec2& point) {
  RobotParams p = triangle()->params();
  p.gravity_mps2 = Vec2(0, -9.81);
  ControllerParams cp;
  cp.gravity_compensation = gravity_compensation;
  auto ctrl = std::make_shared<CartesianController>(std::make_shared<const Robot>(p), makeHold(point, duration_s),
                                                    makeExactAllocator(TensionLimits{1.0, 1e9}), cp);
  SimulationOptions opt;
  opt.duration_s = duration_s;
  opt.sample_hz = 100;
  opt.accuracy = 1e-9;
  return SimbodyPlant(ctrl).simulate(opt);
}

TEST(Controller, GravityCompensationHoldsAVerticalRobotAtTheReference) {
  // With -m g in the allocated wrench the hold is an exact equilibrium: the
  // mass stays on the reference and the cables carry the statics tensions
  // S T = -m g (eq. 5), T >= T_min, which the exact allocator gives here
  // independently of the run. Bounds as for the open-loop static hold of
  // test_simbody: integrator drift (accuracy 1e-9) and the constraint
  // tolerance 1e-10 m, far below 1e-7 m; multipliers to round-off, 1e-6 N.
  const Vec2 point(0.05, -0.05);
  const auto r = verticalHold(true, 1.0, point);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_TRUE(r.events.empty()) << r.events.size() << " cable events; every cable must stay taut";
  RobotParams p = triangle()->params();
  const Robot robot(p);
  const VecN statics =
      makeExactAllocator(TensionLimits{1.0, 1e9})
          ->allocate(Mat2N(robot.structureMatrix(robot.pose(point))), Vec2(0, 9.81))
          .tensions_N;
  for (const PlantSample& row : r.samples) {
    EXPECT_LT((row.X - point).norm(), 1e-7) << "t = " << row.t_s << ": X = " << row.X.transpose();
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(row.tension_N[i], statics[i], 1e-6) << "cable " << i + 1 << " at t = " << row.t_s;
  }
}

TEST(Controller, WithoutGravityCompensationEquation14SagsByMgOverKp) {
  // The paper's law has no gravity term: at rest K_P e = -m g, so the mass
  // settles m g / K_P = 9.81 / 2000 m = 4.9 mm below the reference (the
  // allocator asks for S T = K_P e alone). The hold is lightly damped
  // (K_D = 10 N s/m on ~1.5 kg with the pulleys' inertia): after 4 s the
  // residual oscillation is below 1 % of the sag (measured: 4.9050 mm).
  const Vec2 point(0.05, -0.05);
  const auto r = verticalHold(false, 4.0, point);
  ASSERT_TRUE(r.completed) << r.failure;
  const double sag = 9.81 / 2000;
  const Vec2 X = r.samples.back().X;
  EXPECT_NEAR(X.y(), point.y() - sag, 0.01 * sag) << "expected a sag of " << sag << " m, found " << point.y() - X.y();
  EXPECT_NEAR(X.x(), point.x(), 0.01 * sag);
  std::printf("[ metrics  ] sag %.4f mm (m g / K_P = %.4f mm)\n", 1e3 * (point.y() - X.y()), 1e3 * sag);
}

TEST(Controller, TorqueReadingIsTheForceReadingWithGainsTimesR) {
  // Under the torque reading F_V = S tau = r W (eq. 12, equal radii) and the
  // gains act in N m: with K_P, K_D multiplied by r the cable force W, the
  // tensions and the torques are those of the force reading, and F_V is r
  // times the force reading's, for both laws. Round-off of the factor r:
  // kRelTol = 1e-12.
  constexpr double kRelTol = 1e-12;
  const double r = 0.05;
  const auto robot = triangle();
  const Vec2 X(0.05, -0.03), Xd(0.4, 0.2);
  const VecN beta = robot->pulleyAngles(robot->pose(X)), betad = robot->dBetadq(robot->pose(X)) * Xd;
  for (ControlLaw law : {ControlLaw::PdFeedforward, ControlLaw::ComputedTorque}) {
    ControllerParams force;
    force.law = law;
    ControllerParams torque = force;
    torque.virtual_input = VirtualInput::Torque;
    torque.kp = r * force.kp;
    torque.kd = r * force.kd;
    const ControlOutput f = paperController(force, robot)->compute(0.3, beta, betad);
    const ControlOutput t = paperController(torque, robot)->compute(0.3, beta, betad);
    const char* name = law == ControlLaw::PdFeedforward ? "PD + feedforward" : "computed torque";
    EXPECT_LT((t.F_V - r * f.F_V).norm(), kRelTol * t.F_V.norm()) << name << ": F_V " << t.F_V.transpose()
                                                                   << " N m, r F_V(force) " << (r * f.F_V).transpose();
    EXPECT_LT((t.wrench_N - f.wrench_N).norm(), kRelTol * f.wrench_N.norm()) << name;
    EXPECT_LT((t.tau_Nm - f.tau_Nm).norm(), kRelTol * f.tau_Nm.norm()) << name;
  }
}

TEST(Controller, CommandedAccelerationIsEquation11SolvedForTheCableForce) {
  // Computed torque reports Xdd_cmd = M^-1 (W - N + m g + F_ext) at the
  // estimate: Robot::acceleration of the wrench it asks for (the same
  // function on the same numbers: ==). Dynamic allocation delivers it through
  // the pulley dynamics: on a robot with gravity, an environment force and
  // friction, with exact feedback, eq. (11') for the allocated torques gives
  // back Xdd_cmd and eq. (4) the allocated tensions (round-off of r T + b
  // and of the 2 x 2 solve: kTol = 1e-9 m/s^2, N).
  constexpr double kTol = 1e-9;
  RobotParams p = triangle(Vec2(3.0, -4.0))->params();
  p.gravity_mps2 = Vec2(0.5, -9.81);
  for (auto& pulley : p.pulleys) pulley.coulomb_Nm = 0.02, pulley.coulomb_speed_radps = 0.5;
  const auto robot = std::make_shared<const Robot>(p);
  const Vec2 X(0.05, -0.03), Xd(0.4, 0.2);
  const VecN beta = robot->pulleyAngles(robot->pose(X)), betad = robot->dBetadq(robot->pose(X)) * Xd;

  ControllerParams ct;
  ct.law = ControlLaw::ComputedTorque;
  const ControlOutput c = paperController(ct, robot)->compute(0.3, beta, betad);
  EXPECT_EQ(c.Xdd_cmd,
            Vec2(robot->acceleration(robot->pose(c.X_hat), robot->dofVector(c.Xd_hat), robot->dofVector(c.wrench_N))));

  const ControlOutput d = paperController(dynamicParams(), robot)->compute(0.3, beta, betad);
  ASSERT_EQ(d.status, AllocationStatus::Optimal);
  const Vec2 Xdd = robot->accelerationFromTorques(robot->pose(X), robot->dofVector(Xd), d.tau_Nm);
  EXPECT_LT((Xdd - d.Xdd_cmd).norm(), kTol) << "eq. (11'): " << Xdd.transpose() << ", commanded "
                                            << d.Xdd_cmd.transpose();
  const VecN betadd =
      robot->dBetadqDot(robot->pose(X), robot->dofVector(Xd)) * Xd + robot->dBetadq(robot->pose(X)) * d.Xdd_cmd;
  const VecN T = robot->tensionsFromTorques(d.tau_Nm, betad, betadd);
  EXPECT_LT((T - d.tension_cmd_N).cwiseAbs().maxCoeff(), kTol) << "eq. (4): " << T.transpose() << ", allocated "
                                                               << d.tension_cmd_N.transpose();
}

TEST(Controller, RejectsBadNewParameters) {
  ControllerParams cp;
  cp.tau_min_Nm = 1.0;
  cp.tau_max_Nm = 0.5;
  EXPECT_THROW(paperController(cp), std::invalid_argument);
  cp = {};
  cp.encoder_counts_per_rev = -1;
  EXPECT_THROW(paperController(cp), std::invalid_argument);
  cp = {};
  cp.encoder_noise_rad = -1;
  EXPECT_THROW(paperController(cp), std::invalid_argument);
}

}  // namespace
}  // namespace cddr
