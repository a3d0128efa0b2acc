// Dynamic (dynamics-aware) allocation for a rigid platform:
// S T = diag(m, m, I_G) qdd - {m g + F_ext; 0} with the 3 x n structure
// matrix, the pulley torques b(qdd) = J betadd(qdd) + C betad - tau_f of
// eq. (2) and (8) on dbeta/dq, the torque limits as tension bounds, and the
// closest acceleration (in the kinetic metric of diag(m, m, I_G)) when they
// bind. Both allocators; one instant, then closed loops on both plants.
#include "cddr/controller.hpp"
#include "cddr/reduced_plant.hpp"
#include "cddr/simbody_plant.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace cddr {
namespace {

/// The robot of scenarios/platform/rectangle_parallel.yaml: a 0.4 m x 0.1 m
/// platform (2 kg, I_G = 0.03 kg m^2) in a 2 m x 1.5 m frame, four cables in
/// the parallel pattern, the default pulleys (r = 0.05 m, J = 0.0008 kg m^2,
/// c = 0.01 N m s). `gravity` is in the plane (zero in the scenario).
std::shared_ptr<const Robot> rectangleParallel(Vec2 gravity = Vec2::Zero()) {
  RobotParams p;
  p.anchors_m = {{-1.0, -0.75}, {1.0, -0.75}, {1.0, 0.75}, {-1.0, 0.75}};
  p.platform = PlatformParams{0.03, {{-0.2, -0.05}, {0.2, -0.05}, {0.2, 0.05}, {-0.2, 0.05}}};
  p.pulleys.assign(4, Pulley{0.05, 0.0008, 0.01});
  p.mass_kg = 2.0;
  p.gravity_mps2 = gravity;
  return std::make_shared<const Robot>(p);
}

/// Its trajectory: a 0.15 m circle in 2 s (smooth profile) while theta_R
/// turns by 10 degrees with the arc length.
std::shared_ptr<const Trajectory> turningCircle() {
  CircleParams c;
  c.radius_m = 0.15;
  c.period_s = 2.0;
  c.profile = CircleProfile::Smooth;
  OrientationParams o;
  o.profile = OrientationProfile::FollowPath;
  o.amplitude_rad = 10 * M_PI / 180;
  return withOrientation(std::shared_ptr<const Trajectory>(makeCircle(c)), o);
}

/// Its controller (PD + feedforward, per-axis gains), with `allocation`.
ControllerParams gains(Allocation allocation) {
  ControllerParams c;
  c.kp_axes = {2000, 2000, 60};
  c.kd_axes = {60, 60, 2};
  c.allocation = allocation;
  return c;
}

constexpr double kMinTension_N = 5.0;  ///< the scenario's min_tension

std::shared_ptr<const TensionAllocator> allocatorNamed(const std::string& name) {
  const TensionLimits limits{kMinTension_N, 1e9};
  return name == "ipopt" ? std::shared_ptr<const TensionAllocator>(makeIpoptAllocator(limits))
                         : std::shared_ptr<const TensionAllocator>(makeExactAllocator(limits));
}

/// One instant off the reference: the state q = q_R(t) + dq moving at
/// qd_R(t) + dqd, as the encoders read it (exact rates, ideal encoders).
struct Instant {
  double t_s;
  VecQ q;
  VecD qd;
  VecN beta, betad;
};

Instant offReference(const Robot& robot, const Trajectory& path, double t, const Eigen::Vector3d& dq,
                     const Eigen::Vector3d& dqd) {
  const Reference ref = path.at(t);
  Instant s{t, robot.pose(ref.X, ref.theta) + VecQ(dq), robot.dofVector(ref.Xd, ref.thetad) + VecD(dqd), {}, {}};
  s.beta = robot.pulleyAngles(s.q);
  s.betad = robot.dBetadq(s.q) * s.qd;
  return s;
}

VecQ poseOf(const Robot& robot, const ControlOutput& out) { return robot.pose(out.X_hat, out.theta_hat_rad); }
VecD rateOf(const Robot& robot, const ControlOutput& out) { return robot.dofVector(out.Xd_hat, out.thetad_hat_radps); }
VecD accelerationOf(const Robot& robot, const ControlOutput& out) {
  return robot.dofVector(out.Xdd_cmd, out.thetadd_cmd);
}

/// eq. (4) inverted with eq. (8) on dbeta/dq: the motor torques that leave
/// tensions T while the platform accelerates at qdd,
///   tau = R T + J (dbeta/dq qdd + d/dt(dbeta/dq) qd) + C betad (no friction here).
VecN torquesFor(const Robot& robot, const VecQ& q, const VecD& qd, const VecN& betad, const VecN& T, const VecD& qdd) {
  const VecN betadd = robot.dBetadq(q) * qdd + robot.dBetadqDot(q, qd) * qd;
  return robot.radii().cwiseProduct(T) + robot.inertias().cwiseProduct(betadd) + robot.dampings().cwiseProduct(betad);
}

TEST(PlatformDynamicAllocation, WithGenerousLimitsDeliversTheLawsAccelerationExactly) {
  // Off the reference (2 cm, 1 cm, 2 degrees; moving 0.1 m/s and 0.5 rad/s
  // off it) at four times of the circle, with gravity in the plane so that
  // the known wrench takes part: the dynamic allocation must deliver the
  // law's acceleration a_law = M(q)^-1 (W_law - N + W_known) (eq. 11'
  // generalised) with the tensions of the static 3-row allocation of the
  // rigid body's share S T = M_r a_law - W_known and the torques of eq. (4)
  // inverted. Torque limits of +-10 N m (tension bounds of ~+-200 N, never
  // active): the same QP's answer from the same allocator, so
  // kTensionTol_N = 1e-9 N is round-off on tensions of ~10 N.
  // Independently, those torques put into the full model (accelerationFrom-
  // Torques: M(q) qdd + N = S R^-1 tau + W_known) give a_law back: a 3 x 3
  // solve of well-scaled terms, kAccelTol = 1e-9 m/s^2 (rad/s^2) on ~10.
  constexpr double kTensionTol_N = 1e-9, kTorqueTol_Nm = 1e-10, kAccelTol = 1e-9;
  const auto robot = rectangleParallel(Vec2(0, -9.81));
  const auto path = turningCircle();
  for (const std::string name : {"exact", "ipopt"}) {
    const auto allocator = allocatorNamed(name);
    ControllerParams generous = gains(Allocation::Dynamic);
    generous.tau_min_Nm = -10.0;  // finite, so that they become tension bounds, but far from binding
    generous.tau_max_Nm = 10.0;
    const auto dynamic = std::make_shared<CartesianController>(robot, path, allocator, generous);
    const auto fixed = std::make_shared<CartesianController>(robot, path, allocator, gains(Allocation::Static));
    for (const double t : {0.0, 0.4, 0.9, 1.3}) {
      const Instant s =
          offReference(*robot, *path, t, Eigen::Vector3d(0.02, 0.01, 0.035), Eigen::Vector3d(0.1, -0.05, 0.5));
      const ControlOutput out = dynamic->compute(t, s.beta, s.betad);
      const ControlOutput law = fixed->compute(t, s.beta, s.betad);  // the law's W, and its estimate
      const VecQ q = poseOf(*robot, law);
      const VecD qd = rateOf(*robot, law);
      const VecD W_law = robot->dofVector(law.wrench_N, law.moment_N);
      const VecD a_law = robot->acceleration(q, qd, W_law);
      ASSERT_EQ(out.status, AllocationStatus::Optimal) << name << " t = " << t;
      EXPECT_EQ(out.acceleration_shortfall_mps2, 0.0) << name << " t = " << t;
      const double da = (accelerationOf(*robot, out) - a_law).cwiseAbs().maxCoeff();
      EXPECT_LE(da, kAccelTol) << name << " t = " << t << ": expected qdd " << a_law.transpose() << ", found "
                               << accelerationOf(*robot, out).transpose() << ", tolerance " << kAccelTol;
      // The static 3-row allocation of the rigid body's share of the wrench.
      const VecD W_rigid = robot->rigidInertia().cwiseProduct(a_law) - robot->knownWrench();
      const AllocationResult statics = allocator->allocate(
          TensionAllocator::StructureMatrix3(robot->structureMatrix(q)), Eigen::Vector3d(W_rigid));
      ASSERT_EQ(statics.status, AllocationStatus::Optimal) << name << " t = " << t;
      const double dT = (out.tension_cmd_N - statics.tensions_N).cwiseAbs().maxCoeff();
      EXPECT_LE(dT, kTensionTol_N) << name << " t = " << t << ": expected T " << statics.tensions_N.transpose()
                                   << ", found " << out.tension_cmd_N.transpose() << ", tolerance " << kTensionTol_N;
      const VecN tau = torquesFor(*robot, q, qd, law.betad_measured_radps, statics.tensions_N, a_law);
      const double dtau = (out.tau_Nm - tau).cwiseAbs().maxCoeff();
      EXPECT_LE(dtau, kTorqueTol_Nm) << name << " t = " << t << ": expected tau " << tau.transpose() << ", found "
                                     << out.tau_Nm.transpose() << ", tolerance " << kTorqueTol_Nm;
      const VecD delivered = robot->accelerationFromTorques(q, qd, out.tau_Nm);
      EXPECT_LE((delivered - a_law).cwiseAbs().maxCoeff(), kAccelTol)
          << name << " t = " << t << ": the full model with these torques gives " << delivered.transpose()
          << ", expected " << a_law.transpose() << ", tolerance " << kAccelTol;
      // The pulleys' share is real: the dynamic torques are not the static R T.
      EXPECT_GT((out.tau_Nm - robot->radii().cwiseProduct(law.tension_cmd_N)).norm(), 1e-3)
          << name << " t = " << t << ": premise (the pulley dynamics must matter here)";
    }
  }
}

/// A convex QP's optimality certificate at T: min_{lambda >= 0} ||g - A^T lambda||
/// over the rows a_k of the active constraints a_k . T >= lo_k (KKT: g =
/// A^T lambda with lambda >= 0), by trying every subset of them (a few).
double kktResidual(const VecN& g, const std::vector<VecN>& active) {
  const int k = static_cast<int>(active.size());
  double best = g.norm();  // lambda = 0
  for (unsigned mask = 1; mask < (1u << k); ++mask) {
    std::vector<int> rows;
    for (int j = 0; j < k; ++j)
      if (mask & (1u << j)) rows.push_back(j);
    Eigen::MatrixXd At(g.size(), static_cast<Eigen::Index>(rows.size()));
    for (size_t j = 0; j < rows.size(); ++j) At.col(static_cast<Eigen::Index>(j)) = active[rows[j]];
    const Eigen::VectorXd lambda = At.completeOrthogonalDecomposition().solve(g);
    if (lambda.minCoeff() < 0) continue;
    best = std::min(best, (g - At * lambda).norm());
  }
  return best;
}

TEST(PlatformDynamicAllocation, ABindingTorqueLimitGivesTheClosestFeasibleAcceleration) {
  // Two instants where the law asks for more torque than the limits allow:
  // far (3 cm, 2 cm and 3 degrees) off the reference with tau in [0.2, 0.7]
  // N m, where many limits bind, and on the reference at the circle's
  // hardest instant (t = 1.733 s, 0.90 N m unlimited) with tau <= 0.85 N m,
  // where one motor does. The answer must keep every torque within its
  // limits (kLimitTol_Nm = 1e-9 N m: the QP's constraints hold to
  // round-off), every tension >= T_min, have torques that follow from its
  // tensions by eq. (4) inverted and an acceleration that follows from them
  // by Newton-Euler, M_r qdd = S T + W_known (round-off, kModelTol), say so
  // (shortfall > 0, in the metric it minimises; a motor on its limit
  // counted) and be the closest feasible one, checked two ways:
  //  * KKT: the gradient g of 1/2 ||D (S T - W_law)||^2, D = diag(1, 1,
  //    1/k_G), is a non-negative combination of the active constraints'
  //    normals (those within kActiveTol of their limit), to kKktTol_N =
  //    2e-6 N: the solver's tie-break eps/2 ||T||^2 adds eps T to g, with
  //    eps = 1e-9 trace(S^T D^2 S) <= 1.5e-8 here (each column of D S has
  //    |.|^2 <= 1 + (0.206 m / k_G)^2 = 3.8) and |T| <= 40 N: <= 6e-7 N.
  //    A convex QP's certificate of optimality, independent of the solver
  //    (checked: with D = I in its place both cases fail it, residuals 3.2
  //    N and 0.86 N, and the second fails the perturbations too).
  //  * perturbation: no tension vector near it that meets every limit has
  //    a smaller weighted wrench error (beyond kObjectiveTol_N = 1e-9 N of
  //    round-off), sampled at three scales, 0.5 to 0.005 N.
  constexpr double kLimitTol_Nm = 1e-9, kTensionTol_N = 1e-9, kModelTol = 1e-9, kObjectiveTol_N = 1e-9;
  constexpr double kActiveTol = 1e-7, kKktTol_N = 2e-6;
  const auto robot = rectangleParallel();
  const auto path = turningCircle();
  struct Case {
    const char* what;
    double t_s;
    Eigen::Vector3d dq;
    double tau_min_Nm, tau_max_Nm;
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const Case& c : {Case{"far off, tau in [0.2, 0.7]", 1.0, Eigen::Vector3d(0.03, -0.02, 0.05), 0.2, 0.7},
                        Case{"on the reference, tau <= 0.85", 1.733, Eigen::Vector3d::Zero(), -inf, 0.85}}) {
    ControllerParams limited = gains(Allocation::Dynamic);
    limited.tau_min_Nm = c.tau_min_Nm;
    limited.tau_max_Nm = c.tau_max_Nm;
    for (const std::string name : {"exact", "ipopt"}) {
      const std::string where = name + ", " + c.what;
      const auto allocator = allocatorNamed(name);
      const auto ctrl = std::make_shared<CartesianController>(robot, path, allocator, limited);
      const auto free = std::make_shared<CartesianController>(robot, path, allocator, gains(Allocation::Dynamic));
      const Instant s = offReference(*robot, *path, c.t_s, c.dq, Eigen::Vector3d::Zero());
      const ControlOutput out = ctrl->compute(c.t_s, s.beta, s.betad);
      const ControlOutput law = free->compute(c.t_s, s.beta, s.betad);
      ASSERT_EQ(law.status, AllocationStatus::Optimal) << where;
      ASSERT_GT(law.tau_Nm.maxCoeff(), limited.tau_max_Nm) << where << ": premise: the law must exceed tau_max";
      ASSERT_EQ(out.status, AllocationStatus::Optimal) << where;
      EXPECT_GT(out.acceleration_shortfall_mps2, 0.0) << where << ": the limited flag";
      EXPECT_TRUE(out.saturated) << where << ": some motor must be on its limit";
      EXPECT_LE(out.tau_Nm.maxCoeff(), limited.tau_max_Nm + kLimitTol_Nm)
          << where << ": expected tau <= " << limited.tau_max_Nm << ", found " << out.tau_Nm.maxCoeff();
      EXPECT_GE(out.tau_Nm.minCoeff(), limited.tau_min_Nm - kLimitTol_Nm)
          << where << ": expected tau >= " << limited.tau_min_Nm << ", found " << out.tau_Nm.minCoeff();
      EXPECT_GE(out.tension_cmd_N.minCoeff(), kMinTension_N - kTensionTol_N) << where;

      const VecQ q = poseOf(*robot, out);
      const VecD qd = rateOf(*robot, out);
      const Eigen::Matrix<double, 3, Eigen::Dynamic> S = robot->structureMatrix(q);
      const Eigen::Vector3d Mr = robot->rigidInertia(), known = robot->knownWrench();
      const Eigen::Vector3d qdd = accelerationOf(*robot, out);
      const Eigen::Vector3d newtonEuler = (S * out.tension_cmd_N + known).cwiseQuotient(Mr);
      EXPECT_LE((qdd - newtonEuler).cwiseAbs().maxCoeff(), kModelTol)
          << where << ": expected qdd " << newtonEuler.transpose() << ", found " << qdd.transpose()
          << ", tolerance " << kModelTol;
      auto torques = [&](const VecN& T) {
        const Eigen::Vector3d a = (S * T + known).cwiseQuotient(Mr);
        return torquesFor(*robot, q, qd, out.betad_measured_radps, T, a);
      };
      EXPECT_LE((torques(out.tension_cmd_N) - out.tau_Nm).cwiseAbs().maxCoeff(), kModelTol)
          << where << ": expected tau " << torques(out.tension_cmd_N).transpose() << ", found "
          << out.tau_Nm.transpose() << ", tolerance " << kModelTol;

      const double kG = std::sqrt(Mr[2] / Mr[0]);  // radius of gyration, m
      const Eigen::Vector3d D(1.0, 1.0, 1.0 / kG);
      const Eigen::Vector3d a_law = accelerationOf(*robot, law);
      const Eigen::Vector3d W_law = Mr.cwiseProduct(a_law) - known;
      const Eigen::Vector3d da = qdd - a_law;
      const double shortfall = Eigen::Vector3d(da[0], da[1], kG * da[2]).norm();
      EXPECT_NEAR(out.acceleration_shortfall_mps2, shortfall, 1e-12)
          << where << ": expected sqrt(|dXdd|^2 + (k_G dthetadd)^2) = " << shortfall;

      // KKT at the answer. tau(T) is affine: its Jacobian column by column.
      const int n = robot->numCables();
      const VecN T = out.tension_cmd_N, tau0 = torques(VecN::Zero(n));
      Eigen::MatrixXd dtau(n, n);
      for (int j = 0; j < n; ++j) dtau.col(j) = torques(VecN::Unit(n, j)) - tau0;
      std::vector<VecN> active;
      for (int i = 0; i < n; ++i) {
        if (T[i] - kMinTension_N <= kActiveTol) active.push_back(VecN::Unit(n, i));
        if (out.tau_Nm[i] >= limited.tau_max_Nm - kActiveTol) active.push_back(-dtau.row(i).transpose());
        if (out.tau_Nm[i] <= limited.tau_min_Nm + kActiveTol) active.push_back(dtau.row(i).transpose());
      }
      const Eigen::Matrix<double, 3, Eigen::Dynamic> DS = D.asDiagonal() * S;
      const VecN g = DS.transpose() * D.cwiseProduct(S * T - W_law);
      const double kkt = kktResidual(g, active);
      EXPECT_LE(kkt, kKktTol_N) << where << ": expected a KKT point, found residual " << kkt << " N (|g| = "
                                << g.norm() << " N), tolerance " << kKktTol_N << " N (" << active.size()
                                << " active constraints)";

      auto objective = [&](const VecN& Tk) { return D.cwiseProduct(S * Tk - W_law).norm(); };
      const double best = objective(T);
      std::mt19937 rng(7);
      std::normal_distribution<double> z(0.0, 1.0);
      int feasible = 0, better = 0;
      double worst_gain_N = -inf;  // the best a perturbation did
      for (const double scale_N : {0.5, 0.05, 0.005}) {
        for (int k = 0; k < 3000; ++k) {
          VecN Tk = T;
          for (Eigen::Index i = 0; i < Tk.size(); ++i) Tk[i] += scale_N * z(rng);
          const VecN tau = torques(Tk);
          if (Tk.minCoeff() < kMinTension_N || tau.minCoeff() < limited.tau_min_Nm ||
              tau.maxCoeff() > limited.tau_max_Nm)
            continue;
          ++feasible;
          const double gain = best - objective(Tk);
          worst_gain_N = std::max(worst_gain_N, gain);
          if (gain > kObjectiveTol_N) ++better;
        }
      }
      std::printf("[ metrics  ] %s: shortfall %.4f m/s^2 (law %.3f %.3f %.3f, delivered %.3f %.3f %.3f), %zu active "
                  "limits, KKT residual %.2g N (|g| = %.3g N), weighted wrench error %.4f N, %d feasible "
                  "perturbations, %d better (largest gain %.3g N)\n",
                  where.c_str(), out.acceleration_shortfall_mps2, a_law[0], a_law[1], a_law[2], qdd[0], qdd[1],
                  qdd[2], active.size(), kkt, g.norm(), best, feasible, better, worst_gain_N);
      EXPECT_GT(feasible, 100) << where << ": too few feasible samples to say anything";
      EXPECT_EQ(better, 0) << where << ": expected no feasible improvement beyond " << kObjectiveTol_N
                           << " N, found " << better << " (largest " << worst_gain_N << " N)";
    }
  }
}

TEST(PlatformDynamicAllocation, AMomentlessPlatformIsAllocatedAsThePointMass) {
  // Every attachment at the centre of mass: the cables see only X, so the
  // dynamic allocation is the point mass's (2 rows) and gives theta no
  // angular acceleration. The law and the estimate go through the pose
  // functions (3 x 3 mass matrix) instead of the point mass's 2 x 2 ones:
  // the same numbers up to round-off, kSameTol = 1e-9 (N, N m, m/s^2) on
  // values of ~10.
  constexpr double kSameTol = 1e-9;
  RobotParams pm;
  pm.anchors_m = {{-1.0, -0.75}, {1.0, -0.75}, {1.0, 0.75}, {-1.0, 0.75}};
  pm.pulleys.assign(4, Pulley{0.05, 0.0008, 0.01});
  pm.mass_kg = 2.0;
  RobotParams pp = pm;
  pp.platform = PlatformParams{0.03, std::vector<Vec2>(4, Vec2::Zero())};
  const auto point = std::make_shared<const Robot>(pm), plat = std::make_shared<const Robot>(pp);
  ASSERT_TRUE(plat->momentless());
  CircleParams c;
  c.radius_m = 0.15;
  c.period_s = 2.0;
  const std::shared_ptr<const Trajectory> circle = makeCircle(c);
  ControllerParams cPoint = gains(Allocation::Dynamic);
  cPoint.kp_axes = {2000, 2000};
  cPoint.kd_axes = {60, 60};
  cPoint.tau_min_Nm = 0.2;
  cPoint.tau_max_Nm = 0.7;  // binds at this instant: the closest-acceleration path too
  ControllerParams cPlat = gains(Allocation::Dynamic);
  cPlat.tau_min_Nm = cPoint.tau_min_Nm;
  cPlat.tau_max_Nm = cPoint.tau_max_Nm;
  const auto alloc = allocatorNamed("exact");
  const CartesianController a(point, circle, alloc, cPoint), b(plat, withOrientation(circle, {}), alloc, cPlat);
  for (const double t : {0.3, 1.0}) {
    const Reference ref = circle->at(t);
    const Vec2 X = ref.X + Vec2(0.03, -0.02);
    const VecN beta = point->pulleyAngles(point->pose(X)), betad = point->dBetadq(point->pose(X)) * ref.Xd;
    const ControlOutput pa = a.compute(t, beta, betad), pb = b.compute(t, beta, betad);
    ASSERT_EQ(pa.status, pb.status) << "t = " << t;
    for (const auto& [what, x, y] : {std::tuple{"T", VecN(pa.tension_cmd_N), VecN(pb.tension_cmd_N)},
                                     std::tuple{"tau", VecN(pa.tau_Nm), VecN(pb.tau_Nm)},
                                     std::tuple{"Xdd", VecN(pa.Xdd_cmd), VecN(pb.Xdd_cmd)}})
      EXPECT_LE((x - y).cwiseAbs().maxCoeff(), kSameTol) << "t = " << t << " " << what << ": expected (point mass) "
                                                         << x.transpose() << ", found " << y.transpose()
                                                         << ", tolerance " << kSameTol;
    EXPECT_NEAR(pa.acceleration_shortfall_mps2, pb.acceleration_shortfall_mps2, kSameTol) << "t = " << t;
    EXPECT_EQ(pb.thetadd_cmd, 0.0) << "t = " << t;
    EXPECT_EQ(pb.moment_N, 0.0) << "t = " << t;
    if (t == 1.0) {
      EXPECT_GT(pb.acceleration_shortfall_mps2, 0.0) << "premise: the limits must bind at t = 1 s";
    }
  }
}

/// What a closed-loop run measured.
struct RunFigures {
  bool completed = false;
  std::string failure;
  double peak_error_m = 0, peak_error_theta_rad = 0;
  double min_tau_Nm = 1e300, max_tau_Nm = -1e300;
  double min_tension_N = 1e300;  ///< the plant's tensions
  int limited_samples = 0, samples = 0, not_optimal = 0, slack_events = 0;
  std::vector<double> ex, ey, etheta;  ///< per sample: e = q_R - q (true)
};

RunFigures runFigures(const Plant& plant) {
  SimulationOptions opt;
  opt.duration_s = 2.0;
  opt.sample_hz = 200;
  opt.accuracy = 1e-9;
  const SimulationResult r = plant.simulate(opt);
  RunFigures f;
  f.completed = r.completed;
  f.failure = r.failure;
  f.slack_events = static_cast<int>(r.events.size());
  for (const PlantSample& s : r.samples) {
    const Vec2 e = s.ref.X - s.X;
    const double et = s.ref.theta - s.theta_rad;
    f.ex.push_back(e.x()), f.ey.push_back(e.y()), f.etheta.push_back(et);
    f.peak_error_m = std::max(f.peak_error_m, e.norm());
    f.peak_error_theta_rad = std::max(f.peak_error_theta_rad, std::abs(et));
    f.min_tau_Nm = std::min(f.min_tau_Nm, s.control.tau_Nm.minCoeff());
    f.max_tau_Nm = std::max(f.max_tau_Nm, s.control.tau_Nm.maxCoeff());
    f.min_tension_N = std::min(f.min_tension_N, s.tension_N.minCoeff());
    if (s.control.acceleration_shortfall_mps2 > 0) ++f.limited_samples;
    if (s.control.status != AllocationStatus::Optimal) ++f.not_optimal;
    ++f.samples;
  }
  return f;
}

/// The largest difference between two runs' errors over the samples, m and rad.
std::pair<double, double> errorDifference(const RunFigures& a, const RunFigures& b) {
  double dX = 0, dTheta = 0;
  for (size_t k = 0; k < std::min(a.ex.size(), b.ex.size()); ++k) {
    dX = std::max(dX, std::hypot(a.ex[k] - b.ex[k], a.ey[k] - b.ey[k]));
    dTheta = std::max(dTheta, std::abs(a.etheta[k] - b.etheta[k]));
  }
  return {dX, dTheta};
}

void print(const char* plant, const char* what, const RunFigures& f) {
  std::printf("[ metrics  ] %s, %s: %s, peak error %.4g mm, %.4g mrad, tau %.4f..%.4f N m, plant tensions >= %.3f N, "
              "%d of %d samples limited, %d not optimal, %d slack events\n",
              plant, what, f.completed ? "completed" : f.failure.c_str(), 1e3 * f.peak_error_m,
              1e3 * f.peak_error_theta_rad, f.min_tau_Nm, f.max_tau_Nm, f.min_tension_N, f.limited_samples, f.samples,
              f.not_optimal, f.slack_events);
}

TEST(PlatformDynamicAllocation, ClosedLoopOnBothPlantsStaysWithinTheLimitsAndTracks) {
  // rectangle_parallel.yaml on both plants, three ways:
  //   static:  the paper's allocation, no torque limits;
  //   dynamic: dynamic allocation, no torque limits;
  //   limited: dynamic allocation with tau <= 0.8 N m, which binds over
  //            part of the circle only (the unlimited run peaks at 0.90).
  // static vs dynamic: with exact feedback and every cable taut both put the
  // law's acceleration into the same equations of motion (eq. 11'
  // generalised): static by S R^-1 (R T) = W_law, dynamic by tensions for
  // the rigid body's share plus the pulley torques b(a_law); their torques
  // differ only in the null space of S R^-1 (n - 3 = 1 internal force), which
  // moves nothing. So the errors agree to the round-off of the derivatives,
  // or at worst (were the adaptive steps to differ) to the integrators'
  // accuracy, 1e-9 relative on a pose of ~0.2 m (rad): kSameError = 1e-8 m
  // (rad). Measured: 1.3e-12 m and 3e-12 rad (Simbody), 7e-13 m and 1.5e-12
  // rad (reduced), against errors of 3.7 mm and 5.0 mrad.
  // limited: every applied torque within the limit (kLimitTol_Nm = 1e-9 N m
  // of round-off), no allocation failure, the cables taut (the plant's
  // tensions, eq. 4 or Simbody's multipliers, >= T_min less kTautTol_N =
  // 1e-3 N; with exact feedback they are the allocated T >= T_min to the
  // integrator's accuracy), and tracking within regression bounds 25 % above
  // what the scenario measured through the CLI (6.37 mm, 21.6 mrad at 1 kHz
  // samples): kLimitedPeak_m = 8 mm, kLimitedPeakTheta_rad = 27 mrad. The
  // theta error grows most: the closest acceleration in the kinetic metric
  // gives up the (cheap, I_G = 0.03 kg m^2) rotation first.
  constexpr double kSameError = 1e-8, kLimitTol_Nm = 1e-9, kTautTol_N = 1e-3;
  constexpr double kLimitedPeak_m = 8e-3, kLimitedPeakTheta_rad = 0.027;
  constexpr double kTauMax_Nm = 0.8;
  const auto robot = rectangleParallel();
  const auto path = turningCircle();
  const auto allocator = allocatorNamed("exact");
  ControllerParams limitedParams = gains(Allocation::Dynamic);
  limitedParams.tau_max_Nm = kTauMax_Nm;
  const auto fixed = std::make_shared<CartesianController>(robot, path, allocator, gains(Allocation::Static));
  const auto dynamic = std::make_shared<CartesianController>(robot, path, allocator, gains(Allocation::Dynamic));
  const auto limited = std::make_shared<CartesianController>(robot, path, allocator, limitedParams);
  for (const bool simbody : {true, false}) {
    auto plantOf = [&](const std::shared_ptr<const CartesianController>& c) -> std::unique_ptr<Plant> {
      if (simbody) return std::make_unique<SimbodyPlant>(c);
      return std::make_unique<ReducedPlant>(c);
    };
    const char* name = simbody ? "simbody" : "reduced";
    const RunFigures s = runFigures(*plantOf(fixed)), d = runFigures(*plantOf(dynamic)), l = runFigures(*plantOf(limited));
    print(name, "static", s);
    print(name, "dynamic", d);
    print(name, "limited", l);
    ASSERT_TRUE(s.completed && d.completed && l.completed) << name << ": " << s.failure << d.failure << l.failure;
    const auto [dX, dTheta] = errorDifference(s, d);
    std::printf("[ metrics  ] %s: static vs dynamic errors differ by %.3g m, %.3g rad at most\n", name, dX, dTheta);
    EXPECT_LE(dX, kSameError) << name << ": expected the static run's errors, found them " << dX
                              << " m apart, tolerance " << kSameError;
    EXPECT_LE(dTheta, kSameError) << name << ": theta errors " << dTheta << " rad apart, tolerance " << kSameError;
    EXPECT_EQ(d.limited_samples, 0) << name;
    EXPECT_GT(d.max_tau_Nm, kTauMax_Nm) << name << ": premise: the unlimited run must exceed tau_max";
    EXPECT_GT(l.limited_samples, 0) << name << ": the limit must bind sometimes";
    EXPECT_LT(l.limited_samples, l.samples / 2) << name << ": ... but not most of the time";
    EXPECT_LE(l.max_tau_Nm, kTauMax_Nm + kLimitTol_Nm)
        << name << ": expected tau <= " << kTauMax_Nm << " N m, found " << l.max_tau_Nm << ", tolerance " << kLimitTol_Nm;
    EXPECT_EQ(l.not_optimal, 0) << name;
    EXPECT_EQ(l.slack_events, 0) << name;
    EXPECT_GE(l.min_tension_N, kMinTension_N - kTautTol_N)
        << name << ": expected the plant's tensions >= " << kMinTension_N << " N, found " << l.min_tension_N
        << ", tolerance " << kTautTol_N;
    EXPECT_LE(l.peak_error_m, kLimitedPeak_m) << name << ": expected peak error <= " << kLimitedPeak_m << " m, found "
                                              << l.peak_error_m;
    EXPECT_LE(l.peak_error_theta_rad, kLimitedPeakTheta_rad)
        << name << ": expected peak theta error <= " << kLimitedPeakTheta_rad << " rad, found " << l.peak_error_theta_rad;
    EXPECT_GT(l.peak_error_theta_rad, 2 * d.peak_error_theta_rad)
        << name << ": premise: the limit must cost tracking (unlimited " << d.peak_error_theta_rad << " rad)";
  }
}

}  // namespace
}  // namespace cddr
