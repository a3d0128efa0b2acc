// The paper's 3-cable robot (Williams, Part II, Sec. 5, Fig. 9: feedforward,
// K_P = 2000 N/m, K_D = 10 N s/m, min tension 1 N, Ipopt) assembled by hand
// from cddr's public Simbody components, and stepped with Simbody's
// Runge-Kutta-Merson integrator through simbody::CableEventStepper. Prints
// the peak tracking error and the slack events, which equal those of
// `cddr run scenarios/paper/three_cable_feedforward.yaml`.
#include <cddr/simbody/cable_event_stepper.hpp>
#include <cddr/simbody/cable_set.hpp>
#include <cddr/simbody/controller_force.hpp>
#include <cddr/simbody/pulleys.hpp>

#include <Simbody.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

int main() {
  // The robot as the controller knows it: anchors of an equilateral
  // triangle of side 1 m, m = 1 kg, pulleys r = 0.05 m, J = 0.0008 kg m^2,
  // c = 0.01 N m s.
  cddr::RobotParams params;
  params.anchors_m = cddr::regularPolygonAnchors(3, 1.0);
  params.pulleys.assign(3, cddr::Pulley{0.05, 0.0008, 0.01});
  params.mass_kg = 1.0;
  auto robot = std::make_shared<const cddr::Robot>(params);
  auto controller = std::make_shared<const cddr::CartesianController>(
      robot, cddr::makeCircle(cddr::CircleParams{}),  // r = 0.2165 m, 1 s, bang-bang
      cddr::makeIpoptAllocator(cddr::TensionLimits{1.0}), cddr::ControllerParams{});

  // The Simbody model: a point mass in the plane, one pulley per anchor.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Body::Rigid massBody(SimTK::MassProperties(params.mass_kg, SimTK::Vec3(0), SimTK::Inertia(0)));
  SimTK::MobilizedBody::Translation mass(matter.Ground(), SimTK::Transform(), massBody, SimTK::Transform());
  std::vector<SimTK::MobilizedBody::Pin> pulleys;
  cddr::simbody::CableSet cables(system, matter, forces);  // rigid, tension-only
  for (int i = 0; i < 3; ++i) {
    const SimTK::Vec3 anchor(params.anchors_m[i].x(), params.anchors_m[i].y(), 0);
    pulleys.push_back(cddr::simbody::addPulley(matter, forces, anchor, params.pulleys[i]));
    cddr::simbody::Cable cable;
    cable.anchor_G = anchor;
    cable.body = mass;           // the cable pulls the mass's origin
    cable.pulley = pulleys[i];
    cable.radius_m = params.pulleys[i].radius_m;
    cable.length_m = anchor.norm();  // taut with the mass at the origin and beta = 0
    cables.addCable(cable);
  }
  cddr::simbody::Encoders encoders(pulleys);
  cddr::simbody::ControllerForce motors(system, forces, controller, encoders, &cables);
  system.realizeTopology();

  // Start at rest on the reference, every cable at its length (eq. 7).
  SimTK::State state = system.getDefaultState();
  const cddr::Vec2 X0 = controller->trajectory().at(0).X;
  mass.setQToFitTranslation(state, SimTK::Vec3(X0.x(), X0.y(), 0));
  for (int i = 0; i < 3; ++i)
    pulleys[i].setOneQ(state, 0, (cables.getCable(i).length_m - (params.anchors_m[i] - X0).norm()) /
                                     params.pulleys[i].radius_m);
  cables.resolve(state);  // cables that cannot start taut start slack

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-6);  // as the scenario: simulation.accuracy 1e-6
  integ.setConstraintTolerance(1e-10);
  // The cable set's stepping loop: Simbody's steps with the cable events
  // (its witnesses at step ends, checks inside each step) handled, as in
  // `cddr run`; 1 s is the integrator's step limit.
  cddr::simbody::CableEventStepper stepper(system, integ, cables);
  stepper.initialize(state);
  SimTK::State sample;
  double peak_m = 0, peak_t = 0;
  for (int k = 0; k <= 1000; ++k) {  // samples at 1 kHz
    const double t = k / 1000.0;
    const SimTK::State* s = nullptr;
    while (!s) {
      // beginStep makes one full Ipopt allocation per step, which the
      // step's stages continue where it stays optimal (the same tensions,
      // ~3x faster).
      while (stepper.getTime() < t) {
        stepper.handlePendingEvent();
        motors.beginStep(stepper.getState());
        stepper.step(1.0);
      }
      if (t >= stepper.getTime()) {
        s = &stepper.getState();
      } else {
        // Inside the last step: interpolated, unless a cable turns out to
        // be inconsistent before t (the step is then cut back: step on).
        sample = stepper.getState();
        if (stepper.interpolate(t, sample)) s = &sample;
      }
    }
    system.realize(*s, SimTK::Stage::Position);
    const SimTK::Vec3 X = mass.getBodyOriginLocation(*s);
    const double e = (controller->trajectory().at(t).X - cddr::Vec2(X[0], X[1])).norm();
    if (e > peak_m) peak_m = e, peak_t = t;
  }
  stepper.handlePendingEvent();
  const SimTK::State& end = stepper.getState();
  int slack = 0;
  for (const cddr::CableEvent& e : cables.getEvents(end)) {
    slack += e.kind == cddr::CableEventKind::Slack;
    std::printf("event %d %s %.12g\n", e.cable + 1, e.kind == cddr::CableEventKind::Slack ? "slack" : "taut", e.t_s);
  }
  std::printf("peak_error_m %.12g\npeak_time_s %.4f\nslack_events %d\n", peak_m, peak_t, slack);
  return 0;
}
