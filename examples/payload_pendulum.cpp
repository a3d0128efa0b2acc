// A payload the closed cddr plant cannot express: the end effector of a
// vertical 4-cable robot carries a pendulum (a bob of m_b = 0.2 kg on a
// light rigid rod of l = 0.25 m, pinned at the end-effector mass), with
// gravity. The controller tracks the end effector as before and knows
// nothing of the bob: its swing loads the cables. Built from cddr's public
// Simbody components.
//
//   payload_pendulum move   the end effector moves 0.3 m sideways (a
//                           bang-bang half circle of radius 0.15 m over
//                           the top in 1.5 s)
//                           and holds; reports the swing angle, the
//                           tensions and the slack events.
//   payload_pendulum swing  the end effector holds still; the bob starts at
//                           theta0 = 0.05 rad. Reports the measured
//                           small-swing period, the fixed-pivot one
//                           2 pi sqrt(l / g), and the period of the linear
//                           two-mass model of the held pivot (see below).
//   payload_pendulum rest   the bob hangs at rest (a damped pin); reports
//                           the settled cable tensions and the allocator's
//                           own statics for S T = -(m + m_b) g.
#include <cddr/simbody/cable_set.hpp>
#include <cddr/simbody/controller_force.hpp>
#include <cddr/simbody/pulleys.hpp>

#include <Simbody.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;         // m/s^2, along -y
constexpr double kBobMass = 0.2;    // kg
constexpr double kRod = 0.25;       // m, pivot to bob
}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "move";
  if (mode != "move" && mode != "swing" && mode != "rest") {
    std::fprintf(stderr, "usage: payload_pendulum [move|swing|rest]\n");
    return 2;
  }
  // A square frame of side 1 m, 1 kg end effector, the paper's pulleys.
  cddr::RobotParams params;
  params.anchors_m = cddr::regularPolygonAnchors(4, 1.0);
  params.pulleys.assign(4, cddr::Pulley{0.05, 0.0008, 0.01});
  params.mass_kg = 1.0;
  params.gravity_mps2 = cddr::Vec2(0, -kG);
  auto robot = std::make_shared<const cddr::Robot>(params);
  const double duration = mode == "move" ? 3.0 : mode == "swing" ? 4.0 : 6.0;
  std::shared_ptr<const cddr::Trajectory> path;
  if (mode == "move") {
    cddr::CircleParams c;  // from (0.15, 0) over the top to (-0.15, 0)
    c.radius_m = 0.15;
    c.period_s = 3.0;  // the half circle takes 1.5 s
    c.revolutions = 0.5;
    path = cddr::makeCircle(c);
  } else {
    path = cddr::makeHold(cddr::Vec2::Zero(), duration);
  }
  auto controller = std::make_shared<const cddr::CartesianController>(
      robot, path, cddr::makeExactAllocator(cddr::TensionLimits{1.0}), cddr::ControllerParams{});

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::UniformGravity(forces, matter, SimTK::Vec3(0, -kG, 0));
  SimTK::Body::Rigid massBody(SimTK::MassProperties(params.mass_kg, SimTK::Vec3(0), SimTK::Inertia(0)));
  SimTK::MobilizedBody::Translation mass(matter.Ground(), SimTK::Transform(), massBody, SimTK::Transform());
  // The pendulum: a point bob at -l along the pin's y axis (theta = 0 hangs).
  SimTK::Body::Rigid bob(SimTK::MassProperties(kBobMass, SimTK::Vec3(0, -kRod, 0),
                                               SimTK::Inertia(SimTK::Vec3(0, -kRod, 0), kBobMass)));  // about the pin
  SimTK::MobilizedBody::Pin pendulum(mass, SimTK::Transform(), bob, SimTK::Transform());
  if (mode == "rest") SimTK::Force::MobilityLinearDamper(forces, pendulum, 0, 0.05);  // N m s: settles in ~1 s

  std::vector<SimTK::MobilizedBody::Pin> pulleys;
  cddr::simbody::CableSet cables(system, matter, forces);
  for (int i = 0; i < 4; ++i) {
    const SimTK::Vec3 anchor(params.anchors_m[i].x(), params.anchors_m[i].y(), 0);
    pulleys.push_back(cddr::simbody::addPulley(matter, forces, anchor, params.pulleys[i]));
    cddr::simbody::Cable cable;
    cable.anchor_G = anchor;
    cable.body = mass;
    cable.pulley = pulleys[i];
    cable.radius_m = params.pulleys[i].radius_m;
    cable.length_m = anchor.norm();
    cables.addCable(cable);
  }
  cddr::simbody::ControllerForce motors(system, forces, controller, cddr::simbody::Encoders(pulleys), &cables);
  system.realizeTopology();

  SimTK::State state = system.getDefaultState();
  const cddr::Vec2 X0 = path->at(0).X;
  mass.setQToFitTranslation(state, SimTK::Vec3(X0.x(), X0.y(), 0));
  for (int i = 0; i < 4; ++i)
    pulleys[i].setOneQ(state, 0, (cables.getCable(i).length_m - (params.anchors_m[i] - X0).norm()) /
                                     params.pulleys[i].radius_m);
  pendulum.setOneQ(state, 0, mode == "swing" ? 0.05 : 0.0);
  cables.resolve(state);

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-7);
  integ.setConstraintTolerance(1e-10);
  integ.setFinalTime(duration);
  SimTK::TimeStepper stepper(system, integ);
  stepper.initialize(state);

  double max_swing = 0, min_T = 1e300, max_T = 0;
  std::vector<double> upward;  // times theta crosses zero going up (interpolated)
  double last_theta = pendulum.getOneQ(integ.getState(), 0), last_t = 0;
  for (int k = 1; k <= static_cast<int>(duration * 1000); ++k) {
    stepper.stepTo(k / 1000.0);
    const SimTK::State& s = integ.getState();
    system.realize(s, SimTK::Stage::Acceleration);
    const double theta = pendulum.getOneQ(s, 0), t = s.getTime();
    max_swing = std::max(max_swing, std::abs(theta));
    for (int i = 0; i < 4; ++i) {
      min_T = std::min(min_T, cables.getTension(s, i));
      max_T = std::max(max_T, cables.getTension(s, i));
    }
    if (last_theta < 0 && theta >= 0) upward.push_back(last_t + (t - last_t) * -last_theta / (theta - last_theta));
    last_theta = theta, last_t = t;
  }
  const SimTK::State& end = integ.getState();
  int slack = 0;
  for (const cddr::CableEvent& e : cables.getEvents(end)) slack += e.kind == cddr::CableEventKind::Slack;
  std::printf("max_swing_rad %.9g\nmin_tension_N %.9g\nmax_tension_N %.9g\nslack_events %d\n", max_swing, min_T,
              max_T, slack);
  if (mode == "swing" && upward.size() >= 2) {
    const double period = (upward.back() - upward.front()) / static_cast<double>(upward.size() - 1);
    // The pivot is not fixed: the PD law holds it like a spring K = K_P on
    // the robot's effective mass M = M(X)_xx of eq. (11a') (m plus the
    // pulleys' J / r^2 along x). Small swings of the bob on that pivot:
    //   (M + m_b) x'' + m_b l theta'' + K x = 0,  x'' + l theta'' + g theta = 0
    // whose lower frequency solves M l w^4 - (K l + (M + m_b) g) w^2 + K g = 0;
    // theta0^2 / 16 is the finite-amplitude lengthening of the period.
    const double M = robot->massMatrix(robot->pose(X0))(0, 0), K = controller->params().kp;
    const double b = K * kRod + (M + kBobMass) * kG;
    const double w2 = (b - std::sqrt(b * b - 4 * M * kRod * K * kG)) / (2 * M * kRod);
    std::printf("period_s %.9g\nfixed_pivot_period_s %.9g\nheld_pivot_period_s %.9g\n", period,
                2 * kPi * std::sqrt(kRod / kG), 2 * kPi / std::sqrt(w2) * (1 + 0.05 * 0.05 / 16));
  }
  if (mode == "rest") {
    // The allocator's statics at the settled end-effector position: the
    // least-norm tensions within the limits with S T = -(m + m_b) g.
    const SimTK::Vec3 X = mass.getBodyOriginLocation(end);
    const cddr::Vec2 Xe(X[0], X[1]);
    const cddr::Vec2 W = -(params.mass_kg + kBobMass) * params.gravity_mps2;
    const auto statics = controller->allocator().allocate(cddr::Mat2N(robot->structureMatrix(robot->pose(Xe))), W);
    double diff = 0;
    for (int i = 0; i < 4; ++i) {
      std::printf("tension_%d_N %.9g\nstatics_%d_N %.9g\n", i + 1, cables.getTension(end, i), i + 1,
                  statics.tensions_N[i]);
      diff = std::max(diff, std::abs(cables.getTension(end, i) - statics.tensions_N[i]));
    }
    std::printf("max_tension_difference_N %.9g\nsag_m %.9g\n", diff, -Xe.y());
  }
  return 0;
}
