// The public Simbody components (plugin/include/cddr/simbody/) with cables
// that leave their drums tangentially: a plate hanging from three drums.
#include "simbody_components_support.hpp"





// A plate hanging from three drums whose cables leave them tangentially
// (cddr/pulley_exit.hpp): a 0.4 m x 0.2 m plate, m = 2 kg,
// I_zz = m (0.4^2 + 0.2^2) / 12 = 0.0333 kg m^2, on a Planar
// mobilizer (theta, x, y) whose origin is the plate's centre of mass, at
// Ground's origin when q = 0; gravity g along -y.
//   drum i:   centre C_i (m)     radius r_i (m)   wrap   station B_i on the plate (m)
//   1         (-0.8, 0.6)        0.10             ccw    (-0.09, 0.10)
//   2         ( 0.8, 0.6)        0.10             cw     (-0.18, 0.08)
//   3         ( 0.1, 1.0)        0.08             ccw    ( 0.10, 0.03)
// The tangent exit turns each cable by asin(r / d) ~ 7 degrees from the
// centre line, and the statics tensions differ from the centre exit's by
// 0.2-2.3 N: the tests below tell the two apart.
// Pulleys: J = 0.0008 kg m^2, no damping, each driven by a constant torque.
namespace {

using namespace simbody_components_test;

constexpr double kPlateMass = 2.0;                                                    // kg
constexpr double kPlateIxx = kPlateMass * 0.04 / 12, kPlateIyy = kPlateMass * 0.16 / 12;  // kg m^2
constexpr double kPulleyJ = 0.0008;                     // kg m^2
const SimTK::Vec3 kDrumCentre[3] = {{-0.8, 0.6, 0}, {0.8, 0.6, 0}, {0.1, 1.0, 0}};
constexpr double kDrumRadius[3] = {0.10, 0.10, 0.08};
constexpr cddr::Wrap kDrumWrap[3] = {cddr::Wrap::Ccw, cddr::Wrap::Cw, cddr::Wrap::Ccw};
const SimTK::Vec3 kPlateStation[3] = {{-0.09, 0.10, 0}, {-0.18, 0.08, 0}, {0.10, 0.03, 0}};

cddr::Vec2 inPlane(const SimTK::Vec3& v) { return cddr::Vec2(v[0], v[1]); }

// A measured error, in the test's XML report (--gtest_output=xml).
void recordError(const char* key, double value) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << value;
  testing::Test::RecordProperty(key, os.str());
}

cddr::CableExit drumExit(int i) {
  cddr::CableExit e;
  e.exit = cddr::Exit::Tangent;
  e.centre_m = inPlane(kDrumCentre[i]);
  e.radius_m = kDrumRadius[i];
  e.wrap = kDrumWrap[i];
  return e;  // reference: towards the origin, the plate
}

// A tangent-exit cable from the drum (centre C, radius r) on `pulley` to the
// station B of `body`, of length L0 (m).
cddr::simbody::Cable tangentCable(const SimTK::Vec3& C, double r, cddr::Wrap wrap, const SimTK::MobilizedBody& body,
                                  const SimTK::Vec3& B, const SimTK::MobilizedBody::Pin& pulley, double L0_m) {
  cddr::simbody::Cable c;
  c.anchor_G = C;
  c.body = body;
  c.station_B = B;
  c.pulley = pulley;
  c.radius_m = r;
  c.tangent_exit = true;
  c.wrap = wrap;
  c.length_m = L0_m;
  return c;
}

// Statics of the plate at q = 0, by hand: cable i pulls the station B_i
// with -T_i u_i, where u_i (from the tangent point to B_i) is the centre
// line D / |D| (D = B_i - C_i) turned by sigma asin(r_i / |D|) (sigma = +1
// for ccw); the three forces and their moments about the centre of mass
// balance the weight:  sum -T_i u_i = (0, m g),  sum B_i x (-T_i u_i) = 0.
Eigen::Vector3d plateStaticTensions(bool tangent) {
  Eigen::Matrix3d A;
  for (int i = 0; i < 3; ++i) {
    const cddr::Vec2 B = inPlane(kPlateStation[i]), D = B - inPlane(kDrumCentre[i]);
    const double sigma = kDrumWrap[i] == cddr::Wrap::Ccw ? 1.0 : -1.0;
    const double turn = tangent ? sigma * std::asin(kDrumRadius[i] / D.norm()) : 0.0;
    const cddr::Vec2 u = Eigen::Rotation2Dd(turn) * D.normalized();
    A.col(i) << -u.x(), -u.y(), -(B.x() * u.y() - B.y() * u.x());
  }
  return A.lu().solve(Eigen::Vector3d(0, kPlateMass * kG, 0));
}

struct PlateOnDrums {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Planar plate;
  SimTK::MobilizedBody::Pin pulleys[3];
  SimTK::Force::MobilityConstantForce motors[3];
  std::optional<cddr::simbody::CableSet> cables;
  SimTK::State state;

  explicit PlateOnDrums(const Eigen::Vector3d& tau_Nm, double gravity_mps2 = kG) {
    if (gravity_mps2 != 0) SimTK::Force::UniformGravity(forces, matter, SimTK::Vec3(0, -gravity_mps2, 0));
    plate = SimTK::MobilizedBody::Planar(
        matter.Ground(), SimTK::Body::Rigid(SimTK::MassProperties(kPlateMass, SimTK::Vec3(0),
                                                                  SimTK::Inertia(kPlateIxx, kPlateIyy, kPlateIxx + kPlateIyy))));
    cables.emplace(system, matter, forces);
    for (int i = 0; i < 3; ++i) {
      pulleys[i] = cddr::simbody::addPulley(matter, forces, kDrumCentre[i], cddr::Pulley{kDrumRadius[i], kPulleyJ, 0.0});
      motors[i] = SimTK::Force::MobilityConstantForce(forces, pulleys[i], SimTK::MobilizerUIndex(0), tau_Nm[i]);
      // Taut at q = 0 (station i at B_i) with beta = 0.
      const double L0 = cddr::exitGeometry(drumExit(i), inPlane(kPlateStation[i])).L_m;
      cables->addCable(tangentCable(kDrumCentre[i], kDrumRadius[i], kDrumWrap[i], plate, kPlateStation[i], pulleys[i], L0));
    }
    system.realizeTopology();
    state = system.getDefaultState();
    cables->resolve(state);
  }

  SimTK::Vec3 station(int i) const { return plate.findStationLocationInGround(state, kPlateStation[i]); }
  double beta(int i) const { return pulleys[i].getOneQ(state, 0); }

  void runTo(double t_s) { integrate(system, state, t_s); }
};

TEST(SimbodyComponents, TangentExitCablesHoldAHangingPlateWithTheStaticTensions) {
  const Eigen::Vector3d T = plateStaticTensions(true), Tcentre = plateStaticTensions(false);
  ASSERT_GT(T.minCoeff(), 5.0) << "a hanging plate, every cable in tension: " << T.transpose() << " N";
  // The tolerance below is far smaller than what the centre exit would give.
  ASSERT_GT((T - Tcentre).cwiseAbs().maxCoeff(), 1.0) << "centre-exit statics " << Tcentre.transpose() << " N";
  Eigen::Vector3d tau;
  for (int i = 0; i < 3; ++i) tau[i] = kDrumRadius[i] * T[i];  // each pulley in balance: tau = r T
  PlateOnDrums model(tau);
  model.system.realize(model.state, SimTK::Stage::Acceleration);
  // Multipliers at t = 0: round-off of Simbody's solve of the 3 x 3
  // constraint system (cond ~ 10) and of the statics solve, ~1e-14 T
  // (measured 5e-15 N); 1e-12 T. At an exact balance the accelerations, and
  // so the integrator's error, are round-off too: after 1 s the plate and
  // the tensions are still within 1e-11 (m, rad, relative; measured 2e-15
  // m and 7e-15 N). The centre exit's statics would be off by > 1 N.
  const double tolStart_N = 1e-12 * T.maxCoeff(), tolRun_N = 1e-11 * T.maxCoeff();
  double worstStart = 0, worstRun = 0;
  for (int i = 0; i < 3; ++i) worstStart = std::max(worstStart, std::abs(model.cables->getTension(model.state, i) - T[i]));
  recordError("tension_error_start_N", worstStart);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(model.cables->getTension(model.state, i), T[i], tolStart_N)
        << "cable " << i + 1 << " at t = 0: expected the statics tension " << T[i] << " N, tolerance " << tolStart_N
        << " N (centre-exit statics: " << Tcentre[i] << " N)";
  EXPECT_LT(model.plate.getUDotAsVector(model.state).norm(), 1e-9) << "the plate is in balance";
  model.runTo(1.0);
  for (int i = 0; i < 3; ++i) worstRun = std::max(worstRun, std::abs(model.cables->getTension(model.state, i) - T[i]));
  recordError("tension_error_1s_N", worstRun);
  recordError("pose_error_1s", model.plate.getQAsVector(model.state).norm());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(model.cables->getTension(model.state, i), T[i], tolRun_N)
        << "cable " << i + 1 << " at t = 1 s: expected " << T[i] << " N, tolerance " << tolRun_N << " N";
    EXPECT_NEAR(model.cables->getPathLength(model.state, i), model.cables->getCable(i).length_m, 1e-10)
        << "a taut rigid cable keeps d = L0, tolerance 1e-10 m";
  }
  EXPECT_LT(model.plate.getQAsVector(model.state).norm(), 1e-11) << "the plate stays at q = 0, tolerance 1e-11";
  EXPECT_TRUE(model.cables->getEvents(model.state).empty());
}

TEST(SimbodyComponents, TangentExitPathLengthAndRateFollowTheGeometryAsThePlateMoves) {
  // The plate and pulleys follow a prescribed motion (the state is set, not
  // integrated): theta = 0.3 sin 2t, x = 0.1 sin 3t, y = -0.05 + 0.1 cos 2t,
  // beta_i = 0.5 sin(t + i). d_i = L_i(p_i) + r_i beta_i from the geometry
  // module at the station Simbody places (identical arithmetic: 1e-14 m);
  // d(d_i)/dt against central differences of d_i along the motion, step
  // h = 1e-5 s: truncation h^2 / 6 |d'''| ~ 2e-10 (|d'''| < 10 m/s^3 for
  // speeds < 0.6 m/s over l > 0.4 m), round-off eps 1 m / h ~ 2e-11; 1e-8 m/s.
  constexpr double kTolLength_m = 1e-14, kStep_s = 1e-5, kTolRate_mps = 1e-8;
  PlateOnDrums model(Eigen::Vector3d::Zero());
  auto pose = [&](double t) {
    model.plate.setQ(model.state, SimTK::Vec3(0.3 * std::sin(2 * t), 0.1 * std::sin(3 * t), -0.05 + 0.1 * std::cos(2 * t)));
    model.plate.setU(model.state, SimTK::Vec3(0.6 * std::cos(2 * t), 0.3 * std::cos(3 * t), -0.2 * std::sin(2 * t)));
    for (int i = 0; i < 3; ++i) {
      model.pulleys[i].setOneQ(model.state, 0, 0.5 * std::sin(t + i));
      model.pulleys[i].setOneU(model.state, 0, 0.5 * std::cos(t + i));
    }
    model.system.realize(model.state, SimTK::Stage::Velocity);
  };
  double worstLength = 0, worstRate = 0;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.05 * k;
    for (int i = 0; i < 3; ++i) {
      pose(t + kStep_s);
      const double ahead = model.cables->getPathLength(model.state, i);
      pose(t - kStep_s);
      const double behind = model.cables->getPathLength(model.state, i);
      pose(t);
      const double d = model.cables->getPathLength(model.state, i);
      const double expected =
          cddr::exitGeometry(drumExit(i), inPlane(model.station(i))).L_m + kDrumRadius[i] * model.beta(i);
      worstLength = std::max(worstLength, std::abs(d - expected));
      ASSERT_NEAR(d, expected, kTolLength_m) << "cable " << i + 1 << " at t = " << t << " s: path length";
      const double rate = model.cables->getPathRate(model.state, i), fd = (ahead - behind) / (2 * kStep_s);
      worstRate = std::max(worstRate, std::abs(rate - fd));
      ASSERT_NEAR(rate, fd, kTolRate_mps) << "cable " << i + 1 << " at t = " << t << " s: path rate found " << rate
                                          << " m/s, expected (finite differences) " << fd << " m/s, tolerance "
                                          << kTolRate_mps;
    }
  }
  recordError("worst_path_length_error_m", worstLength);
  recordError("worst_path_rate_error_mps", worstRate);
}

TEST(SimbodyComponents, TangentExitRunConservesEnergyWithConstantTorques) {
  // Torques 10-20 % above the statics lift the plate; every cable stays
  // taut and nothing dissipates (no damping, plastic impacts never happen),
  // so the torques' work sum tau_i (beta_i - beta_i(0)) equals the change of
  // kinetic energy (plate and pulleys) plus m g y. The integrator's
  // accuracy 1e-9 (relative, per step; a few hundred steps) and the
  // constraint projection (1e-12 m x ~10 N) bound the imbalance by a few
  // 1e-9 of the 2.5 J exchanged; tolerance 1e-8 J (measured 5e-11 J). A
  // constraint force off the direction u_i would do work of its own, and
  // a wrong d2(d_i)/dt2 would drift the cables off L0_i, both far above this.
  constexpr double kTol_J = 1e-8;
  const Eigen::Vector3d T = plateStaticTensions(true);
  Eigen::Vector3d tau;
  const double boost[3] = {1.15, 1.10, 1.20};
  for (int i = 0; i < 3; ++i) tau[i] = boost[i] * kDrumRadius[i] * T[i];
  PlateOnDrums model(tau);
  const double energy0 = model.system.calcKineticEnergy(model.state) + kPlateMass * kG * model.plate.getQ(model.state)[2];
  const double beta0[3] = {model.beta(0), model.beta(1), model.beta(2)};
  model.runTo(0.4);
  ASSERT_TRUE(model.cables->getEvents(model.state).empty()) << "every cable stays taut";
  const SimTK::Vec3 q = model.plate.getQ(model.state);
  ASSERT_GT(std::hypot(q[1], q[2]), 0.02) << "the plate must have moved for the balance to mean something";
  double work = 0;
  for (int i = 0; i < 3; ++i) work += tau[i] * (model.beta(i) - beta0[i]);
  const double energy = model.system.calcKineticEnergy(model.state) + kPlateMass * kG * q[2];
  EXPECT_NEAR(energy - energy0, work, kTol_J) << "work of the torques " << work << " J, kinetic + potential change "
                                              << energy - energy0 << " J, tolerance " << kTol_J << " J";
  recordError("energy_error_J", energy - energy0 - work);
  recordError("work_J", work);
}

TEST(SimbodyComponents, AnElasticTangentExitCablePullsAlongTheTangent) {
  // One elastic cable, stretched by delta = 1 mm, on a 1 kg point mass at
  // P = (0.1, -0.2) m, no gravity: T = EA / l delta with l = L0 - r phi the
  // unstretched free span; the mass accelerates at -T u / m (u from the
  // tangent point, 10 degrees off the centre line) and the pulley at
  // -r T / J. One force evaluation: round-off, 1e-12 relative.
  const SimTK::Vec3 C(-0.5, 0.4, 0), P(0.1, -0.2, 0);
  constexpr double kR = 0.15, kJ = 0.0008, kDelta = 1e-3, kMassKg = 1.0;
  cddr::CableSetOptions options;
  options.cable.model = cddr::CableModel::Elastic;
  options.cable.stiffness_EA_N = 1e4;
  options.cable.damping_Nspm = 0;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::MobilizedBody::Translation mass(matter.Ground(), SimTK::Transform(P),
                                         SimTK::Body::Rigid(SimTK::MassProperties(kMassKg, SimTK::Vec3(0), SimTK::Inertia(0))),
                                         SimTK::Transform());
  SimTK::MobilizedBody::Pin pulley = cddr::simbody::addPulley(matter, forces, C, cddr::Pulley{kR, kJ, 0.0});
  cddr::simbody::CableSet cables(system, matter, forces, options);
  cddr::CableExit exit;
  exit.exit = cddr::Exit::Tangent;
  exit.centre_m = inPlane(C);
  exit.radius_m = kR;
  exit.wrap = cddr::Wrap::Ccw;
  const cddr::ExitGeometry g = cddr::exitGeometry(exit, inPlane(P));
  const cddr::simbody::Cable c = tangentCable(C, kR, cddr::Wrap::Ccw, mass, SimTK::Vec3(0), pulley, g.L_m - kDelta);
  cables.addCable(c);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  cables.resolve(s);
  system.realize(s, SimTK::Stage::Acceleration);

  const cddr::Vec2 centreLine = (inPlane(P) - inPlane(C)).normalized();
  ASSERT_GT(std::acos(centreLine.dot(g.u)), 0.1) << "the tangent exit must turn the cable measurably";
  const double freeSpan = c.length_m - kR * g.phi_rad;  // = l - delta
  const double T = options.cable.stiffness_EA_N / freeSpan * kDelta;
  const double tol = 1e-12 * T;
  EXPECT_NEAR(cables.getTension(s, 0), T, tol) << "T = EA / l delta with l the unstretched free span";
  const SimTK::Vec3 a = mass.getBodyOriginAcceleration(s);
  recordError("tension_error_N", cables.getTension(s, 0) - T);
  recordError("acceleration_error_mps2", (a - SimTK::Vec3(-T * g.u.x(), -T * g.u.y(), 0) / kMassKg).norm());
  EXPECT_NEAR(a[0], -T * g.u.x() / kMassKg, tol) << "the mass is pulled along -u";
  EXPECT_NEAR(a[1], -T * g.u.y() / kMassKg, tol);
  EXPECT_NEAR(a[2], 0.0, tol);
  EXPECT_NEAR(pulley.getOneUDot(s, 0), -kR * T / kJ, 1e-12 * kR * T / kJ) << "the pulley feels -r T";
}

TEST(SimbodyComponents, ATangentExitCableWhosePulleyPaysOutGoesSlack) {
  // The plate's statics torques, but pulley 1 pays out (-0.5 N m): cable 1
  // goes slack at once (its slack witness follows L(p) + r beta).
  Eigen::Vector3d tau;
  const Eigen::Vector3d T = plateStaticTensions(true);
  for (int i = 0; i < 3; ++i) tau[i] = kDrumRadius[i] * T[i];
  tau[0] = -0.5;
  PlateOnDrums model(tau);
  model.runTo(0.02);
  const auto& events = model.cables->getEvents(model.state);
  ASSERT_FALSE(events.empty()) << "expected a slack event";
  EXPECT_EQ(events.front().cable, 0);
  EXPECT_EQ(events.front().kind, cddr::CableEventKind::Slack);
  EXPECT_LT(events.front().t_s, 1e-3) << "cable 1 goes slack within the first millisecond";
  EXPECT_TRUE(model.cables->isSlack(model.state, 0));
  EXPECT_EQ(model.cables->getTension(model.state, 0), 0.0);
  EXPECT_LT(model.cables->getPathLength(model.state, 0), model.cables->getCable(0).length_m);
}

TEST(SimbodyComponents, ARetighteningTangentExitCableStopsWithAnImpulseAlongU) {
  // Cable 1 goes slack (its pulley pays out), then is put back at its
  // length, d_1 = L0_1, closing at 0.3 m/s, with its statics torque back:
  // resolve() applies one plastic impulse Lambda_i >= 0 per cable that
  // removes every closing speed (a cable whose impulse would be negative
  // leaves the set and opens). The impulse is checked by its effect on
  // each body: pulley i gets J dbetad_i = -r_i Lambda_i, which gives
  // Lambda_i, and the plate must then get m dv = -sum Lambda_i u_i and
  // I_zz domega = -sum ((p_i - o) x Lambda_i u_i)_z with u_i from the
  // tangent points. Round-off of one impulse solve: 1e-12 N s (the
  // impulses are ~0.02 N s; measured 1e-19 N s); impulses along the centre
  // lines would be off by ~2e-3 N s.
  constexpr double kClosing_mps = 0.3, kTolImpulse_Ns = 1e-12, kTolRate_mps = 1e-12;
  const Eigen::Vector3d T = plateStaticTensions(true);
  Eigen::Vector3d tau;
  for (int i = 0; i < 3; ++i) tau[i] = kDrumRadius[i] * T[i];
  Eigen::Vector3d payOut = tau;
  payOut[0] = -0.5;
  PlateOnDrums model(payOut);
  model.runTo(0.005);
  ASSERT_TRUE(model.cables->isSlack(model.state, 0)) << "cable 1 must be slack before the impact";
  SimTK::State& s = model.state;
  model.motors[0].setForce(s, tau[0]);
  const cddr::simbody::Cable& c1 = model.cables->getCable(0);
  const cddr::ExitGeometry g1 = cddr::exitGeometry(drumExit(0), inPlane(model.station(0)));
  const SimTK::Vec3 v1 = model.plate.findStationVelocityInGround(s, kPlateStation[0]);
  model.pulleys[0].setOneQ(s, 0, (c1.length_m - g1.L_m) / c1.radius_m);
  model.pulleys[0].setOneU(s, 0, (kClosing_mps - (g1.u.x() * v1[0] + g1.u.y() * v1[1])) / c1.radius_m);
  model.system.realize(s, SimTK::Stage::Velocity);
  ASSERT_NEAR(model.cables->getPathRate(s, 0), kClosing_mps, 1e-12);
  const SimTK::Vec3 plateBefore = model.plate.getU(s);  // (omega, vx, vy)
  double betadBefore[3];
  for (int i = 0; i < 3; ++i) betadBefore[i] = model.pulleys[i].getOneU(s, 0);

  ASSERT_TRUE(model.cables->resolve(s));
  const auto& events = model.cables->getEvents(s);
  const auto caught = std::find_if(events.begin(), events.end(), [](const cddr::CableEvent& e) {
    return e.cable == 0 && e.kind == cddr::CableEventKind::Taut;
  });
  ASSERT_NE(caught, events.end()) << "cable 1 must be caught taut";
  EXPECT_NEAR(caught->impact_speed_mps, kClosing_mps, 1e-12);
  // The jerk opens cable 3 (its impulse would have to push): taut cables
  // stop closing, slack ones open.
  for (int i = 0; i < 3; ++i) {
    if (model.cables->isSlack(s, i))
      EXPECT_LT(model.cables->getPathRate(s, i), 0.0) << "slack cable " << i + 1 << " must open";
    else
      EXPECT_NEAR(model.cables->getPathRate(s, i), 0.0, kTolRate_mps) << "taut cable " << i + 1 << " still moves";
  }
  EXPECT_FALSE(model.cables->isSlack(s, 0));

  // Impulses from the pulleys, then the plate's momentum change from them.
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();  // (I domega, m dvx, m dvy) from the cables
  for (int i = 0; i < 3; ++i) {
    const double Lambda = -kPulleyJ * (model.pulleys[i].getOneU(s, 0) - betadBefore[i]) / kDrumRadius[i];
    EXPECT_GT(Lambda, -1e-12) << "cable " << i + 1 << " cannot push";
    const SimTK::Vec3 p = model.station(i), o = model.plate.getBodyOriginLocation(s);
    const cddr::Vec2 u = cddr::exitGeometry(drumExit(i), inPlane(p)).u, arm = inPlane(p - o);
    expected += -Lambda * Eigen::Vector3d(arm.x() * u.y() - arm.y() * u.x(), u.x(), u.y());
  }
  const SimTK::Vec3 du = model.plate.getU(s) - plateBefore;
  const Eigen::Vector3d found(kPlateIxx + kPlateIyy, kPlateMass, kPlateMass);
  const Eigen::Vector3d plateImpulse = found.cwiseProduct(Eigen::Vector3d(du[0], du[1], du[2]));
  recordError("impulse_error_Ns", (plateImpulse - expected).norm());
  EXPECT_LT((plateImpulse - expected).norm(), kTolImpulse_Ns)
      << "plate impulse (I domega, m dv) found " << plateImpulse.transpose() << ", expected from the cables along u_i "
      << expected.transpose() << ", tolerance " << kTolImpulse_Ns << " N s";
}

TEST(SimbodyComponents, BadTangentExitsAreRejectedByName) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::MobilizedBody::Translation mass(matter.Ground(), SimTK::Transform(),
                                         SimTK::Body::Rigid(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(0))),
                                         SimTK::Transform());
  cddr::simbody::CableSet cables(system, matter, forces);
  // A pin about Ground's y axis: the drum is not in the x-y plane.
  SimTK::MobilizedBody::Pin tilted(matter.Ground(), SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::XAxis), kAnchor),
                                   SimTK::Body::Rigid(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(1e-3))),
                                   SimTK::Transform());
  cddr::simbody::Cable c;
  c.anchor_G = kAnchor;
  c.body = mass;
  c.pulley = tilted;
  c.tangent_exit = true;
  try {
    cables.addCable(c);
    FAIL() << "a drum out of the x-y plane was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cable 1: tangent exit: the pulley's pin axis"), std::string::npos)
        << e.what();
  }
  // Cable 1 leaves at its centre; cable 2's drum (r = 0.1 m) swallows the
  // mass's start at the origin, 0.05 m from its centre: resolve() says so.
  c.pulley = cddr::simbody::addPulley(matter, forces, kAnchor, cddr::Pulley{});
  c.tangent_exit = false;
  cables.addCable(c);
  const SimTK::Vec3 C(0.05, 0, 0);
  c.anchor_G = C;
  c.pulley = cddr::simbody::addPulley(matter, forces, C, cddr::Pulley{0.1, 0.0008, 0.0});
  c.radius_m = 0.1;
  c.tangent_exit = true;
  c.phi_reference_G = SimTK::Vec3(-1, 0, 0);
  cables.addCable(c);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  try {
    cables.resolve(s);
    FAIL() << "a station inside its drum was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cable 2: tangent exit:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("|P - C| = 0.05 m <= r = 0.1 m"), std::string::npos) << e.what();
  }
}

}  // namespace
