// cddr's parts composed with a force of the user's own: the paper's
// horizontal 3-cable robot holds X_R = (0.1, 0) m while a linear spring
// (Simbody's Force::TwoPointLinearSpring, k = 200 N/m, rest length 0.25 m)
// ties the end effector to a wall point P = (0.4, 0) m. The controller does
// not know of the spring: its PD law (eq. 14) settles where the cable force
// K_P e balances the spring, x* = (K_P x_R + k (P_x - l0)) / (K_P + k),
// which this example prints beside the simulated end position.
#include <cddr/simbody/cable_set.hpp>
#include <cddr/simbody/controller_force.hpp>
#include <cddr/simbody/pulleys.hpp>

#include <Simbody.h>

#include <cstdio>
#include <memory>
#include <vector>

int main() {
  constexpr double kSpring = 200.0, kRest = 0.25;  // N/m, m
  const SimTK::Vec3 wall(0.4, 0, 0);               // m
  const cddr::Vec2 hold(0.1, 0);                   // X_R, m
  cddr::RobotParams params;
  params.anchors_m = cddr::regularPolygonAnchors(3, 1.0);
  params.pulleys.assign(3, cddr::Pulley{0.05, 0.0008, 0.01});
  params.mass_kg = 1.0;
  auto robot = std::make_shared<const cddr::Robot>(params);
  const cddr::ControllerParams gains;  // K_P = 2000 N/m, K_D = 10 N s/m
  auto controller = std::make_shared<const cddr::CartesianController>(
      robot, cddr::makeHold(hold, 4.0), cddr::makeExactAllocator(cddr::TensionLimits{1.0}), gains);

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Body::Rigid massBody(SimTK::MassProperties(params.mass_kg, SimTK::Vec3(0), SimTK::Inertia(0)));
  SimTK::MobilizedBody::Translation mass(matter.Ground(), SimTK::Transform(), massBody, SimTK::Transform());
  // The user's own force element, beside cddr's.
  SimTK::Force::TwoPointLinearSpring(forces, matter.Ground(), wall, mass, SimTK::Vec3(0), kSpring, kRest);

  std::vector<SimTK::MobilizedBody::Pin> pulleys;
  cddr::simbody::CableSet cables(system, matter, forces);
  for (int i = 0; i < 3; ++i) {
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
  mass.setQToFitTranslation(state, SimTK::Vec3(hold.x(), hold.y(), 0));
  for (int i = 0; i < 3; ++i)
    pulleys[i].setOneQ(state, 0, (cables.getCable(i).length_m - (params.anchors_m[i] - hold).norm()) /
                                     params.pulleys[i].radius_m);
  cables.resolve(state);

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-7);
  integ.setConstraintTolerance(1e-10);
  SimTK::TimeStepper stepper(system, integ);
  stepper.initialize(state);
  stepper.stepTo(4.0);
  const SimTK::State& end = integ.getState();
  system.realize(end, SimTK::Stage::Acceleration);
  const SimTK::Vec3 X = mass.getBodyOriginLocation(end);
  const double expected = (gains.kp * hold.x() + kSpring * (wall[0] - kRest)) / (gains.kp + kSpring);
  std::printf("final_x_m %.12g\nfinal_y_m %.12g\nexpected_x_m %.12g\n", X[0], X[1], expected);
  std::printf("spring_force_N %.9g\n", kSpring * ((wall - X).norm() - kRest));
  for (int i = 0; i < 3; ++i) std::printf("tension_%d_N %.9g\n", i + 1, cables.getTension(end, i));
  int slack = 0;
  for (const cddr::CableEvent& e : cables.getEvents(end)) slack += e.kind == cddr::CableEventKind::Slack;
  std::printf("slack_events %d\n", slack);
  return 0;
}
