// The public Simbody components (plugin/include/cddr/simbody/) on a body
// other than cddr's point mass: one cable lifting a pendulum bob.
//
//   pivot O = (0, 0) (a Pin on Ground), bob m = 0.3 kg at p = l (sin th, -cos th),
//   l = 0.5 m, th = 0.4 rad; gravity g = 9.81 m/s^2 along -y;
//   the cable runs from the anchor A = (1.0, 0.3) m to the bob, wound on a
//   pulley at A (r = 0.05 m, J = 0.0008 kg m^2, no damping) that a constant
//   motor torque tau drives.
// Statics about O: the cable force -T u (u = (p - A)/|p - A|) balances the
// bob's weight, -T (p x u)_z - m g p_x = 0, so T = m g p_x / (p x (A - p)/|A - p|)_z;
// the pulley is in balance when tau = r T.
#include "cddr/simbody/cable_set.hpp"
#include "cddr/simbody/pulleys.hpp"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>

namespace {

constexpr double kMass = 0.3, kRod = 0.5, kTheta = 0.4, kG = 9.81;  // kg, m, rad, m/s^2
constexpr double kRadius = 0.05;                                      // m
const SimTK::Vec3 kAnchor(1.0, 0.3, 0);

SimTK::Vec3 bobPosition() { return SimTK::Vec3(kRod * std::sin(kTheta), -kRod * std::cos(kTheta), 0); }

double staticTension() {
  const SimTK::Vec3 p = bobPosition();
  const SimTK::Vec3 towardAnchor = (kAnchor - p) / (kAnchor - p).norm();
  return kMass * kG * p[0] / SimTK::cross(p, towardAnchor)[2];
}

struct BobOnACable {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Pin pendulum;
  SimTK::MobilizedBody::Pin pulley;
  std::optional<cddr::simbody::CableSet> cables;
  SimTK::State state;

  explicit BobOnACable(double tau_Nm) {
    SimTK::Force::UniformGravity(forces, matter, SimTK::Vec3(0, -kG, 0));
    // The bob is the body's origin frame offset: a point mass at -l along
    // the pin body's y axis, so the pin angle is th.
    const SimTK::Vec3 bob(0, -kRod, 0);
    pendulum = SimTK::MobilizedBody::Pin(matter.Ground(), SimTK::Transform(),
                                         SimTK::Body::Rigid(SimTK::MassProperties(kMass, bob, SimTK::Inertia(bob, kMass))),
                                         SimTK::Transform());
    pulley = cddr::simbody::addPulley(matter, forces, kAnchor, cddr::Pulley{kRadius, 0.0008, 0.0});
    SimTK::Force::MobilityConstantForce(forces, pulley, SimTK::MobilizerUIndex(0), tau_Nm);
    cables.emplace(system, matter, forces);
    cddr::simbody::Cable c;
    c.anchor_G = kAnchor;
    c.body = pendulum;
    c.station_B = bob;
    c.pulley = pulley;
    c.radius_m = kRadius;
    c.length_m = (bobPosition() - kAnchor).norm();  // taut at th with beta = 0
    cables->addCable(c);
    system.realizeTopology();
    state = system.getDefaultState();
    pendulum.setOneQ(state, 0, kTheta);
    cables->resolve(state);
  }

  /// Integrates to t_s (triggered cable events handled as TimeStepper does).
  void runTo(double t_s) {
    SimTK::RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(1e-12);
    SimTK::TimeStepper stepper(system, integ);
    stepper.initialize(state);
    stepper.stepTo(t_s);
    state = integ.getState();
    system.realize(state, SimTK::Stage::Acceleration);
  }
};

TEST(SimbodyComponents, ACableHoldsAPendulumBobWithTheStaticTension) {
  const double T = staticTension();  // N
  BobOnACable model(kRadius * T);
  model.system.realize(model.state, SimTK::Stage::Acceleration);
  // Round-off of the constraint solve at the start; the equilibrium then
  // holds to integrator accuracy (1e-9) for the 1 s run.
  const double tolT = 1e-9 * T;
  EXPECT_NEAR(model.cables->getTension(model.state, 0), T, tolT) << "tension at t = 0, tolerance " << tolT << " N";
  model.runTo(1.0);
  EXPECT_NEAR(model.cables->getTension(model.state, 0), T, 1e-7 * T)
      << "expected the statics tension " << T << " N at t = 1 s, tolerance " << 1e-7 * T << " N";
  EXPECT_NEAR(model.pendulum.getOneQ(model.state, 0), kTheta, 1e-8) << "the bob must stay at th, tolerance 1e-8 rad";
  EXPECT_FALSE(model.cables->isSlack(model.state, 0));
  EXPECT_NEAR(model.cables->getPathLength(model.state, 0), model.cables->getCable(0).length_m, 1e-10)
      << "a taut rigid cable keeps d = L0, tolerance 1e-10 m";
  EXPECT_NEAR(model.cables->getPathRate(model.state, 0), 0.0, 1e-9);
  EXPECT_TRUE(model.cables->getEvents(model.state).empty());
}

TEST(SimbodyComponents, ACableWhosePulleyPaysOutGoesSlackAndCarriesNothing) {
  // tau = -0.5 N m unwinds the pulley at r tau / J = 31 m/s^2 of cable,
  // faster than the bob can follow (< g): the cable goes slack at once.
  BobOnACable model(-0.5);
  model.runTo(0.05);
  const auto& events = model.cables->getEvents(model.state);
  ASSERT_FALSE(events.empty()) << "expected a slack event";
  EXPECT_EQ(events.front().kind, cddr::CableEventKind::Slack);
  EXPECT_LT(events.front().t_s, 1e-3) << "the cable goes slack within the first millisecond";
  EXPECT_TRUE(model.cables->isSlack(model.state, 0));
  EXPECT_EQ(model.cables->getTension(model.state, 0), 0.0);
  EXPECT_LT(model.cables->getPathLength(model.state, 0), model.cables->getCable(0).length_m)
      << "a slack cable is shorter than its length";
}

TEST(SimbodyComponents, BadCablesAreRejectedByName) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  cddr::simbody::CableSet cables(system, matter, forces);
  SimTK::MobilizedBody::Pin pulley = cddr::simbody::addPulley(matter, forces, kAnchor, cddr::Pulley{});
  cddr::simbody::Cable c;
  c.anchor_G = kAnchor;
  c.body = pulley;  // a body on a pin, anything but Ground
  c.pulley = pulley;
  c.radius_m = -0.05;
  try {
    cables.addCable(c);
    FAIL() << "a negative radius was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cable 1: radius = -0.05 m"), std::string::npos) << e.what();
  }
  c.radius_m = 0.05;
  try {
    cables.addCable(c);
    FAIL() << "a cable pulling its own pulley was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("its own pulley"), std::string::npos) << e.what();
  }
  cddr::CableSetOptions elastic;
  elastic.cable.model = cddr::CableModel::Elastic;
  elastic.cable.stiffness_EA_N = 0;
  EXPECT_THROW(cddr::simbody::CableSet(system, matter, forces, elastic), std::invalid_argument);
}

}  // namespace
