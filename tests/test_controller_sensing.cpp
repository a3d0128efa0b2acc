// The controller's small QP, friction compensation, encoders (quantisation,
// noise, differenced rates), external forces, gravity compensation, the
// torque reading and parameter validation, on the paper's 3-cable case.

#include "controller_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::controller_test;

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
