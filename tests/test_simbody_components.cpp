// The public Simbody components (plugin/include/cddr/simbody/) on bodies
// other than cddr's point mass: one cable lifting a pendulum bob
// (test_simbody_tangent_exits.cpp: a plate on tangent exits).
//
//   pivot O = (0, 0) (a Pin on Ground), bob m = 0.3 kg at p = l (sin th, -cos th),
//   l = 0.5 m, th = 0.4 rad; gravity g = 9.81 m/s^2 along -y;
//   the cable runs from the anchor A = (1.0, 0.3) m to the bob, wound on a
//   pulley at A (r = 0.05 m, J = 0.0008 kg m^2, no damping) that a constant
//   motor torque tau drives.
// Statics about O: the cable force -T u (u = (p - A)/|p - A|) balances the
// bob's weight, -T (p x u)_z - m g p_x = 0, so T = m g p_x / (p x (A - p)/|A - p|)_z;
// the pulley is in balance when tau = r T.
#include "simbody_components_support.hpp"





namespace {

using namespace simbody_components_test;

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

  void runTo(double t_s) { integrate(system, state, t_s); }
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

TEST(SimbodyComponents, ACableToABodyOnItsOwnPulleyHoldsItWithTheStaticTension) {
  // The cable set's constraint is written in Ground, so its ancestor frame
  // must be Ground. Here the pulley (pin at the origin, r = 0.05 m) carries
  // a welded arm, a point mass m = 0.2 kg at p = (0.3, 0) m, and the cable
  // runs from A = (1.0, 0.5) m to that point: the arm is mounted on the
  // cable's own pulley, so the arm and the pulley alone would make the
  // pulley the ancestor. The taut cable leaves no degree of freedom
  // (d(beta) = |p(beta) - A| + r beta = L0), so its multiplier balances the
  // generalized force on beta: dd/dbeta = r + (p x u)_z, u = (p - A)/|p - A|,
  // and T = (p x m g)_z / (r + (p x u)_z) (no motor torque). Round-off of
  // one constraint solve: 1e-9 relative.
  constexpr double m = 0.2, r = 0.05;
  const SimTK::Vec3 p(0.3, 0, 0), A(1.0, 0.5, 0), g(0, -kG, 0);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::UniformGravity(forces, matter, g);
  auto pulley = cddr::simbody::addPulley(matter, forces, SimTK::Vec3(0), cddr::Pulley{r, 0.0008, 0.0});
  SimTK::MobilizedBody::Weld arm(pulley, SimTK::Transform(p),
                                       SimTK::Body::Rigid(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::Inertia(0))),
                                       SimTK::Transform());
  cddr::simbody::CableSet cables(system, matter, forces);
  cddr::simbody::Cable c;
  c.anchor_G = A;
  c.body = arm;
  c.pulley = pulley;
  c.radius_m = r;
  c.length_m = (p - A).norm();  // taut at beta = 0
  cables.addCable(c);
  system.realizeTopology();
  SimTK::State state = system.getDefaultState();
  cables.resolve(state);
  const SimTK::Vec3 u = (p - A) / (p - A).norm();
  const double expected = SimTK::cross(p, m * g)[2] / (r + SimTK::cross(p, u)[2]);
  ASSERT_GT(expected, 0) << "the case should pull the cable taut";
  ASSERT_FALSE(cables.isSlack(state, 0)) << "expected the cable taut with T = " << expected << " N";
  const double tol = 1e-9 * expected;
  EXPECT_NEAR(cables.getTension(state, 0), expected, tol)
      << "expected the statics tension " << expected << " N, tolerance " << tol << " N";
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
