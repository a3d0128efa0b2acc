// The rigid platform in both plants: statics with gravity in a vertical
// plane, the energy balance, the Simbody model against the reduced model
// (the high-fidelity regression of the platform), and a platform without
// moment arms against the point mass.
#include "cddr/reduced_plant.hpp"
#include "cddr/simbody_plant.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace cddr {
namespace {

/// A 0.4 m x 0.1 m platform (2 kg, I_G = 0.05 kg m^2) in a 2 m x 1.5 m frame:
/// four cables, parallel (each frame corner to the near platform corner) or
/// crossed (to the far corner), or eight (two per frame corner, to the
/// middles of the platform's edges).
RobotParams platformParams(const std::string& pattern, Vec2 gravity = Vec2::Zero(), double damping = 0.01) {
  RobotParams p;
  const double W = 1.0, H = 0.75, w = 0.2, h = 0.05;
  if (pattern == "eight") {
    p.anchors_m = {{-W, -H + 0.01}, {-W + 0.01, -H}, {W - 0.01, -H}, {W, -H + 0.01},
                   {W, H - 0.01},   {W - 0.01, H},   {-W + 0.01, H}, {-W, H - 0.01}};
    p.platform = PlatformParams{0.05, {{-w, 0}, {0, -h}, {0, -h}, {w, 0}, {w, 0}, {0, h}, {0, h}, {-w, 0}}};
  } else {
    p.anchors_m = {{-W, -H}, {W, -H}, {W, H}, {-W, H}};
    const std::vector<Vec2> near = {{-w, -h}, {w, -h}, {w, h}, {-w, h}};
    const std::vector<Vec2> far = {{w, h}, {-w, h}, {-w, -h}, {w, -h}};
    p.platform = PlatformParams{0.05, pattern == "crossed" ? far : near};
  }
  p.pulleys.assign(p.anchors_m.size(), Pulley{0.05, 0.0008, damping});
  p.mass_kg = 2.0;
  p.gravity_mps2 = gravity;
  return p;
}

ControllerParams platformGains() {
  ControllerParams c;
  c.kp_axes = {2000, 2000, 60};
  c.kd_axes = {60, 60, 2};
  return c;
}

/// Statics at pose q: tensions with S(q) T = -{m g + F_ext; 0} (force and
/// moment balance), from S's pseudo-inverse and its null space (n - 3 = 1
/// for four cables), lifted so that the smallest is `least_N`. Independent
/// of the allocators.
VecN staticTensions(const Robot& robot, const VecQ& q, double least_N) {
  const Eigen::MatrixXd S = robot.structureMatrix(q);
  const Eigen::VectorXd load = -robot.knownWrench();
  Eigen::VectorXd T = S.completeOrthogonalDecomposition().solve(load);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(S);
  const Eigen::VectorXd null = lu.kernel().col(0);
  EXPECT_TRUE((null.array() > 0).all() || (null.array() < 0).all()) << "the cables do not close the wrench space";
  const Eigen::VectorXd v = (null.array() > 0).all() ? null : Eigen::VectorXd(-null);
  const double lift = ((least_N - T.array()) / v.array()).maxCoeff();
  T += lift * v;
  return T;
}

TEST(PlatformSimbody, HoldsItsWeightInAVerticalPlaneWithThe3RowStatics) {
  // Gravity down the frame: constant torques tau = r T with S T = -{m g; 0}
  // (force and moment balance) hold the platform at q = 0, and the
  // constraint multipliers are T. The equilibrium is exact; what drifts is
  // the integrator's (accuracy 1e-7) and the constraint tolerance's (1e-10
  // m): micrometres at most; the multipliers solve the same linear system to
  // round-off.
  constexpr double kPosTol_m = 1e-6, kThetaTol_rad = 1e-6, kTensionTol_N = 1e-6;
  const Robot robot(platformParams("parallel", Vec2(0, -9.81)));
  const VecQ q0 = VecQ::Zero(3);
  const VecN T = staticTensions(robot, q0, 5.0);
  // The 3-row statics: force and moment balance of the tensions themselves.
  const VecD balance = robot.structureMatrix(q0) * T + robot.knownWrench();
  ASSERT_LT(balance.norm(), 1e-12) << balance.transpose();
  SimulationOptions opt;
  opt.duration_s = 0.5;
  opt.sample_hz = 100;
  opt.initial_position_m = Vec2::Zero();
  opt.initial_theta_rad = 0.0;
  const auto result = SimbodyPlant::simulateConstantTorques(robot, robot.radii().cwiseProduct(T), opt);
  ASSERT_TRUE(result.completed) << result.failure;
  EXPECT_TRUE(result.events.empty());
  for (const auto& row : result.samples) {
    EXPECT_LT(row.X.norm(), kPosTol_m) << "t = " << row.t_s << " X = " << row.X.transpose();
    EXPECT_LT(std::abs(row.theta_rad), kThetaTol_rad) << "t = " << row.t_s;
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(row.tension_N[i], T[i], kTensionTol_N) << "cable " << i + 1 << " at t = " << row.t_s;
  }
}

TEST(PlatformControl, AVerticalHoldStaysOnTheReferenceWithTheAllocatorsStatics) {
  // The whole chain in a vertical plane: forward kinematics, the law with
  // gravity compensation, the 3-row allocation. Started on the reference
  // (a tilted hold), the platform stays there to integrator accuracy and the
  // cables carry the allocator's statics, S T = -{m g; 0} with least ||T||.
  constexpr double kPosTol_m = 1e-7, kThetaTol_rad = 1e-7, kTensionTol_N = 1e-5;
  const auto robot = std::make_shared<const Robot>(platformParams("crossed", Vec2(0, -9.81)));
  OrientationParams o;
  o.theta0_rad = 0.1;
  std::shared_ptr<const Trajectory> hold =
      withOrientation(std::shared_ptr<const Trajectory>(makeHold(Vec2(0.1, -0.05), 1.0)), o);
  const std::shared_ptr<const TensionAllocator> allocator = makeExactAllocator(TensionLimits{2.0, 1e9});
  const auto ctrl = std::make_shared<CartesianController>(robot, hold, allocator, platformGains());
  VecQ q(3);
  q << 0.1, -0.05, 0.1;
  const auto statics =
      allocator->allocate(Eigen::Matrix<double, 3, Eigen::Dynamic>(robot->structureMatrix(q)),
                          Eigen::Vector3d(-robot->knownWrench()));
  ASSERT_EQ(statics.status, AllocationStatus::Optimal);
  SimulationOptions opt;
  opt.duration_s = 1.0;
  opt.sample_hz = 50;
  for (const auto& plant : std::vector<std::shared_ptr<Plant>>{std::make_shared<SimbodyPlant>(ctrl),
                                                               std::make_shared<ReducedPlant>(ctrl)}) {
    const auto r = plant->simulate(opt);
    ASSERT_TRUE(r.completed) << plant->name() << ": " << r.failure;
    for (const auto& row : r.samples) {
      EXPECT_LT((row.X - q.head<2>()).norm(), kPosTol_m) << plant->name() << " t = " << row.t_s;
      EXPECT_NEAR(row.theta_rad, q[2], kThetaTol_rad) << plant->name() << " t = " << row.t_s;
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(row.tension_N[i], statics.tensions_N[i], kTensionTol_N)
            << plant->name() << " cable " << i + 1 << " at t = " << row.t_s;
    }
  }
}

TEST(PlatformSimbody, EnergyBalancesUnderConstantTorques) {
  // No controller, no damping, gravity in the plane: constant torques 10-40 %
  // above the statics accelerate and turn the platform while every cable
  // stays taut (checked). Rigid taut cables do no net work, so
  //   delta(1/2 m |Xd|^2 + 1/2 I_G thetad^2 + 1/2 sum J betad^2)
  //     = tau . delta beta + m g . delta X.
  // Both works are exact for constant torques and load; the integrator at
  // accuracy 1e-9 leaves relative errors ~1e-8: 1e-6 relative.
  const Robot robot(platformParams("crossed", Vec2(0, -9.81), /*damping=*/0.0));
  const VecN T = staticTensions(robot, VecQ::Zero(3), 5.0);
  VecN tau = robot.radii().cwiseProduct(T);
  tau.array() *= (Eigen::Array4d() << 1.4, 1.1, 1.25, 1.2).finished();
  SimulationOptions opt;
  opt.duration_s = 0.15;
  opt.sample_hz = 1000;
  opt.accuracy = 1e-9;
  opt.initial_position_m = Vec2::Zero();
  opt.initial_theta_rad = 0.0;
  const auto r = SimbodyPlant::simulateConstantTorques(robot, tau, opt);
  ASSERT_TRUE(r.completed) << r.failure;
  for (const auto& row : r.samples)
    for (int i = 0; i < 4; ++i) ASSERT_EQ(row.slack[i], 0) << "cable " << i + 1 << " went slack at " << row.t_s;
  const double m = robot.params().mass_kg, I = robot.params().platform->inertia_kgm2;
  auto kinetic = [&](const PlantSample& row) {
    return 0.5 * m * row.Xd.squaredNorm() + 0.5 * I * row.thetad_radps * row.thetad_radps +
           0.5 * robot.inertias().dot(row.betad_radps.cwiseProduct(row.betad_radps));
  };
  const PlantSample &first = r.samples.front(), &last = r.samples.back();
  const double dKE = kinetic(last) - kinetic(first);
  const double motor = tau.dot(last.beta_rad - first.beta_rad);
  const double load = robot.knownWrench().head<2>().dot(last.X - first.X);
  ASSERT_GT(dKE, 1e-3) << "the platform must actually move";
  ASSERT_GT(std::abs(last.theta_rad), 1e-3) << "and turn";
  std::printf("platform energy: dKE = %.9g J, motor work = %.9g J, gravity work = %.9g J, residual = %.3g J\n", dKE,
              motor, load, dKE - motor - load);
  EXPECT_LT(std::abs(dKE - motor - load), 1e-6 * std::abs(motor))
      << "dKE = " << dKE << " J, motor work = " << motor << " J, gravity work = " << load << " J";
}

struct PlantPair {
  SimulationResult simbody, reduced;
};

PlantPair runBoth(const std::shared_ptr<const CartesianController>& ctrl, const SimulationOptions& opt) {
  return {SimbodyPlant(ctrl).simulate(opt), ReducedPlant(ctrl).simulate(opt)};
}

TEST(PlatformSimbody, AgreesWithTheReducedModelWhileEveryCableIsTaut) {
  // The high-fidelity regression for platforms: a slow, smooth circle
  // (radius 0.1 m, period 2 s) while theta_R turns by 10 degrees with the
  // arc length, min_tension 5 N, on which every Simbody cable stays taut;
  // then both plants integrate the same equations (11, generalised) and
  // differ only by integration error. Bounds as for the point mass
  // (test_simbody): relative accuracy 1e-9 on ~0.1 m and ~0.2 rad over 400
  // samples: ~1e-8 m and rad, tensions ~1e-5 N; 1e-7 and 1e-4 N leave ten.
  constexpr double kPosTol_m = 1e-7, kThetaTol_rad = 1e-7, kTensionTol_N = 1e-4;
  for (const std::string pattern : {"parallel", "crossed", "eight"}) {
    const auto robot = std::make_shared<const Robot>(platformParams(pattern));
    CircleParams cp;
    cp.radius_m = 0.1;
    cp.period_s = 2.0;
    cp.profile = CircleProfile::Smooth;
    OrientationParams o;
    o.profile = OrientationProfile::FollowPath;
    o.amplitude_rad = 10 * M_PI / 180;
    std::shared_ptr<const Trajectory> path = withOrientation(std::shared_ptr<const Trajectory>(makeCircle(cp)), o);
    const auto ctrl = std::make_shared<CartesianController>(robot, path,
                                                            makeExactAllocator(TensionLimits{5.0, 1e9}), platformGains());
    SimulationOptions opt;
    opt.duration_s = 2.0;
    opt.sample_hz = 200;
    opt.accuracy = 1e-9;
    const PlantPair runs = runBoth(ctrl, opt);
    ASSERT_TRUE(runs.simbody.completed) << pattern << ": " << runs.simbody.failure;
    ASSERT_TRUE(runs.reduced.completed) << pattern << ": " << runs.reduced.failure;
    ASSERT_EQ(runs.simbody.samples.size(), runs.reduced.samples.size());
    EXPECT_TRUE(runs.simbody.events.empty()) << pattern << ": a cable went slack: the premise is broken";
    double dX = 0, dTheta = 0, dT = 0, turned = 0;
    for (size_t k = 0; k < runs.simbody.samples.size(); ++k) {
      const auto& a = runs.simbody.samples[k];
      const auto& b = runs.reduced.samples[k];
      ASSERT_GT(a.tension_N.minCoeff(), 0.0) << pattern << " t = " << a.t_s;
      dX = std::max(dX, (a.X - b.X).norm());
      dTheta = std::max(dTheta, std::abs(a.theta_rad - b.theta_rad));
      dT = std::max(dT, (a.tension_N - b.tension_N).cwiseAbs().maxCoeff());
      turned = std::max(turned, std::abs(a.theta_rad));
    }
    std::printf("%s: simbody vs reduced: |dX| %.3g m, |dtheta| %.3g rad, |dT| %.3g N (theta reached %.3g rad)\n",
                pattern.c_str(), dX, dTheta, dT, turned);
    EXPECT_GT(turned, 0.15) << pattern << ": the platform must turn (theta_R reaches 10 degrees)";
    EXPECT_LT(dX, kPosTol_m) << pattern;
    EXPECT_LT(dTheta, kThetaTol_rad) << pattern;
    EXPECT_LT(dT, kTensionTol_N) << pattern;
  }
}

TEST(PlatformSimbody, APlatformWithoutMomentArmsTranslatesAsThePointMass) {
  // Every attachment at the centre of mass: the moment row of S is zero, so
  // the 3-row allocation with zero moment gives the point mass's tensions,
  // theta stays at 0, and X(t) is the point mass's of the same mass. Both
  // plants integrate the same translational equations; the difference is
  // that of two integrations at accuracy 1e-9 (different state vectors):
  // ~1e-9 relative on ~0.2 m; 1e-8 m.
  constexpr double kPosTol_m = 1e-8;
  RobotParams pm = platformParams("parallel");
  pm.platform.reset();
  RobotParams pp = platformParams("parallel");
  for (auto& b : pp.platform->attachments_m) b = Vec2::Zero();
  CircleParams cp;
  cp.radius_m = 0.2;
  cp.period_s = 1.5;
  ControllerParams cPoint;
  cPoint.kp = 2000;
  cPoint.kd = 60;
  ControllerParams cPlat = cPoint;
  cPlat.kp_axes = {2000, 2000, 60};
  cPlat.kd_axes = {60, 60, 2};
  const std::shared_ptr<const TensionAllocator> alloc = makeExactAllocator(TensionLimits{1.0, 1e9});
  const std::shared_ptr<const Trajectory> circle = makeCircle(cp);
  const std::shared_ptr<const Trajectory> oriented = withOrientation(circle, {});
  const auto point = std::make_shared<CartesianController>(std::make_shared<const Robot>(pm), circle, alloc, cPoint);
  const auto plat = std::make_shared<CartesianController>(std::make_shared<const Robot>(pp), oriented, alloc, cPlat);
  ASSERT_TRUE(plat->robot().momentless());
  SimulationOptions opt;
  opt.duration_s = 1.5;
  opt.sample_hz = 200;
  opt.accuracy = 1e-9;
  const PlantPair a = runBoth(point, opt), b = runBoth(plat, opt);
  for (const auto& [name, x, y] : {std::tuple{"simbody", &a.simbody, &b.simbody},
                                   std::tuple{"reduced", &a.reduced, &b.reduced}}) {
    ASSERT_TRUE(x->completed && y->completed) << name << ": " << x->failure << y->failure;
    ASSERT_EQ(x->samples.size(), y->samples.size());
    double dX = 0, theta = 0;
    for (size_t k = 0; k < x->samples.size(); ++k) {
      dX = std::max(dX, (x->samples[k].X - y->samples[k].X).norm());
      theta = std::max(theta, std::abs(y->samples[k].theta_rad));
    }
    std::printf("%s: momentless platform vs point mass: |dX| %.3g m, |theta| %.3g rad\n", name, dX, theta);
    EXPECT_LT(dX, kPosTol_m) << name;
    EXPECT_EQ(theta, 0.0) << name << ": nothing turns a platform without moment arms";
  }
}

}  // namespace
}  // namespace cddr
