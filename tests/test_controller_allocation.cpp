// The controller's tension allocation beyond the paper: dynamic (slack-free)
// allocation, computed torque and motor torque limits, on the paper's 3-cable
// case (Sec. 5).

#include "controller_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::controller_test;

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


}  // namespace
}  // namespace cddr
