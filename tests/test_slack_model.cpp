// The slack/taut/impact model of rigid cables (README, "The slack model"),
// on the public components: the complementarity problems at an event
// (simbody::CableSet::resolve), the Zeno rule, the checks inside a step
// (simbody::CableEventStepper) and the second method
// (simbody::CableTimeStepper).
//
// The rig: a point mass m on a Translation mobilizer in the regular polygon
// of n anchors (side 1 m), one pulley (r, J, c) per anchor, each driven by a
// torque set per State (Force::MobilityDiscreteForce), optional gravity.
// Cable i: d_i = |X - A_i| + r beta_i = L0_i = |A_i|, so G_i u = u_i . Xd +
// r betad_i with u_i = (X - A_i) / |X - A_i|, and M = diag(m, m, m, J, ...).
#include "cddr/simbody/cable_event_stepper.hpp"
#include "cddr/simbody/cable_set.hpp"
#include "cddr/simbody/cable_time_stepper.hpp"
#include "cddr/simbody/pulleys.hpp"
#include "cddr/simbody_plant.hpp"

#include <gtest/gtest.h>

#include <Simbody.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <vector>

namespace {

using cddr::CableEventKind;
using SimTK::Stage;
using SimTK::State;

struct Rig {
  int n;
  double m, r, J, c;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Translation mass;
  std::vector<SimTK::MobilizedBody::Pin> pulleys;
  std::vector<SimTK::Force::MobilityDiscreteForce> torques;
  std::vector<cddr::Vec2> anchors;
  std::unique_ptr<cddr::simbody::CableSet> cables;

  Rig(int n_, const cddr::CableSetOptions& options, double gravity = 0.0, double m_ = 1.0, double r_ = 0.05,
      double J_ = 0.0008, double c_ = 0.01)
      : n(n_), m(m_), r(r_), J(J_), c(c_), anchors(cddr::regularPolygonAnchors(n_, 1.0)) {
    SimTK::Body::Rigid body(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::Inertia(0)));
    mass = SimTK::MobilizedBody::Translation(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
    if (gravity != 0) SimTK::Force::UniformGravity(forces, matter, SimTK::Vec3(0, -gravity, 0));
    cables = std::make_unique<cddr::simbody::CableSet>(system, matter, forces, options);
    for (int i = 0; i < n; ++i) {
      const SimTK::Vec3 A(anchors[i].x(), anchors[i].y(), 0);
      pulleys.push_back(cddr::simbody::addPulley(matter, forces, A, cddr::Pulley{r, J, c}));
      torques.emplace_back(forces, pulleys.back(), SimTK::MobilizerUIndex(0), 0.0);
      cddr::simbody::Cable cable;
      cable.anchor_G = A;
      cable.body = mass;
      cable.pulley = pulleys.back();
      cable.radius_m = r;
      cable.length_m = A.norm();
      cables->addCable(cable);
    }
    system.realizeTopology();
  }

  /// At rest at X with every cable at its length (beta from eq. 7).
  State stateAt(const cddr::Vec2& X) {
    State s = system.getDefaultState();
    mass.setQToFitTranslation(s, SimTK::Vec3(X.x(), X.y(), 0));
    for (int i = 0; i < n; ++i)
      pulleys[i].setOneQ(s, 0, (anchors[i].norm() - (X - anchors[i]).norm()) / r);
    system.realize(s, Stage::Velocity);
    return s;
  }
  double kinetic(const State& s) {
    system.realize(s, Stage::Velocity);
    return matter.calcKineticEnergy(s);
  }
  /// A = G M^-1 G^T over `set` at s, computed here from the geometry.
  Eigen::MatrixXd contactMatrix(const State& s, const std::vector<int>& set) {
    system.realize(s, Stage::Position);
    const SimTK::Vec3 X = mass.getBodyOriginLocation(s);
    const int k = static_cast<int>(set.size());
    Eigen::MatrixXd A(k, k);
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) {
        const SimTK::Vec3 A_a(anchors[set[a]].x(), anchors[set[a]].y(), 0), A_b(anchors[set[b]].x(), anchors[set[b]].y(), 0);
        const SimTK::Vec3 ua = (X - A_a) / (X - A_a).norm(), ub = (X - A_b) / (X - A_b).norm();
        A(a, b) = SimTK::dot(ua, ub) / m + (set[a] == set[b] ? r * r / J : 0.0);
      }
    return A;
  }
};

cddr::CableSetOptions rigid(double capture_mps = cddr::CableSetOptions{}.capture_speed_mps) {
  cddr::CableSetOptions o;
  o.capture_speed_mps = capture_mps;
  return o;
}

/// A random state of `rig` with every cable at its length (all enabled: in
/// contact), random velocities and torques: the input of an impact.
State randomContact(Rig& rig, std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-0.15, 0.15), speed(-1.0, 1.0), rate(-20.0, 20.0), torque(-1.0, 1.0);
  State s = rig.stateAt(cddr::Vec2(pos(rng), pos(rng)));
  rig.mass.setUToFitLinearVelocity(s, SimTK::Vec3(speed(rng), speed(rng), 0));
  for (int i = 0; i < rig.n; ++i) {
    rig.pulleys[i].setOneU(s, 0, rate(rng));
    rig.torques[i].setMobilityForce(s, torque(rng));
  }
  return s;
}

// -------------------------------------------------------------- impacts

TEST(SlackModel, ImpactsArePlasticNeverGainEnergyAndLeaveTheComplementarityConditions) {
  // 600 random impacts on 3-, 4- and 6-cable rigs: every cable at its
  // length, random closing and opening speeds (the mass up to 1 m/s, the
  // pulleys up to 20 rad/s: cable speeds up to 1 m/s) and torques. After
  // resolve(): kinetic energy no higher (round-off: 1e-12 relative of a few
  // joules), every taut cable at zero closing speed and T >= -1e-10 N (the
  // model's tolerances: 1e-9 m/s speeds, 1e-10 N tensions; 1e-8 m/s leaves
  // the projection's round-off), no slack cable closing or stretched
  // beyond the contact distance, and a slack cable still at its length
  // opening (d'' <= 1e-9 m/s^2).
  std::mt19937 rng(27);
  int impacts = 0, mixed = 0, lossFree = 0;
  double largestGain = -1e300;
  for (int n : {3, 4, 6}) {
    Rig rig(n, rigid());
    for (int trial = 0; trial < 200; ++trial) {
      State s = randomContact(rig, rng);
      const double before = rig.kinetic(s);
      rig.cables->resolve(s);
      rig.system.realize(s, Stage::Acceleration);
      const double after = rig.kinetic(s);
      largestGain = std::max(largestGain, (after - before) / before);
      EXPECT_LE(after, before * (1 + 1e-12)) << n << " cables, trial " << trial << ": KE " << before << " -> " << after
                                             << " J (tolerance 1e-12 relative)";
      int taut = 0;
      for (int i = 0; i < n; ++i) {
        const double rate = rig.cables->getPathRate(s, i), gap = rig.cables->getCable(i).length_m -
                                                                 rig.cables->getPathLength(s, i);
        if (!rig.cables->isSlack(s, i)) {
          ++taut;
          EXPECT_NEAR(rate, 0.0, 1e-8) << n << " cables, trial " << trial << ", taut cable " << i + 1;
          EXPECT_GE(rig.cables->getTension(s, i), -1e-10) << n << " cables, trial " << trial << ", cable " << i + 1;
        } else {
          EXPECT_LE(rate, 1e-8) << n << " cables, trial " << trial << ", slack cable " << i + 1 << " closes";
          EXPECT_GE(gap, -1e-9) << n << " cables, trial " << trial << ", slack cable " << i + 1 << " stretched";
        }
      }
      ++impacts;
      if (taut > 0 && taut < n) ++mixed;
      if (after > before * (1 - 1e-9)) ++lossFree;
    }
  }
  std::printf("[ metrics  ] %d impacts: %d leave taut and slack cables, %d lose no energy; largest KE change %.3g "
              "(relative)\n", impacts, mixed, lossFree, largestGain);
  EXPECT_GT(mixed, impacts / 4) << "premise: most impacts split the cables into taut and slack ones";
}

TEST(SlackModel, TheCaptureHoldsOnlyACableThatWouldComeBackAndLosesAtLeastWhatThePlasticImpactLoses) {
  // The same kind of impacts, slowed down 1000 times (cable speeds up to
  // 1 mm/s, where captures happen), resolved with the Zeno rule (capture
  // speed v_c = 1e-3 m/s) and without it (v_c = 0). Where a cable that the
  // plastic impulses leave separating ends taut with the rule, it was
  // captured: held at its length because it carries tension at zero speed
  // (it would have come back); its plastic separation is at most v_c, or a
  // little above where the others' captures slow it below v_c. Where
  // nothing is captured, the two agree to round-off: a slow separation
  // (1e-9 < s <= v_c) that would not come back keeps its speed. The
  // captured impact never gains energy and never keeps more than the
  // plastic one: the velocities are the kinetic-metric projection
  // of the same u onto a smaller cone (round-off 1e-12 relative). How much
  // more it takes, against the captured cables' separation energy
  // 1/2 s^T A^-1 s (A from the geometry here), is printed.
  std::mt19937 rng(2027);
  int captures = 0, slowButReleased = 0;
  double worstRatio = 0;
  for (int n : {3, 4, 6}) {
    Rig with(n, rigid(1e-3)), without(n, rigid(0.0));
    for (int trial = 0; trial < 2000; ++trial) {
      State a = randomContact(with, rng);
      a.updU() *= 1e-3;
      State b = without.system.getDefaultState();
      b.updQ() = a.getQ();
      b.updU() = a.getU();
      for (int i = 0; i < n; ++i) without.torques[i].setMobilityForce(b, with.torques[i].getMobilityForce(a));
      const double before = with.kinetic(a);
      with.cables->resolve(a);
      without.cables->resolve(b);
      std::vector<int> captured, slow;
      std::vector<double> separation;
      for (int i = 0; i < n; ++i) {
        if (!without.cables->isSlack(b, i)) continue;
        const double sep = -without.cables->getPathRate(b, i);
        if (!with.cables->isSlack(a, i)) {
          captured.push_back(i);
          separation.push_back(sep);
        } else if (sep > 1e-9 && sep <= 1e-3) {
          slow.push_back(i);
        }
      }
      const double kWith = with.kinetic(a), kWithout = without.kinetic(b);
      EXPECT_LE(kWith, before * (1 + 1e-12)) << n << " cables, trial " << trial << ": the capture gained energy";
      EXPECT_LE(kWith, kWithout + 1e-12 * before)
          << n << " cables, trial " << trial << ": the capture kept more energy than the plastic impact";
      if (captured.empty()) {
        slowButReleased += static_cast<int>(slow.size());
        EXPECT_NEAR(kWith, kWithout, 1e-12 * before) << n << " cables, trial " << trial;
        for (int i : slow)
          EXPECT_NEAR(with.cables->getPathRate(a, i), without.cables->getPathRate(b, i), 1e-12)
              << n << " cables, trial " << trial << ": released cable " << i + 1 << " lost separation speed";
        continue;
      }
      ++captures;
      const Eigen::MatrixXd A = without.contactMatrix(b, captured);
      const Eigen::VectorXd sK = Eigen::Map<const Eigen::VectorXd>(separation.data(), separation.size());
      worstRatio = std::max(worstRatio, (kWithout - kWith) / (0.5 * sK.dot(A.ldlt().solve(sK))));
    }
  }
  std::printf("[ metrics  ] %d impacts with a capture (it took up to %.3f times the captured cables' separation "
              "energy beyond the plastic impact), %d slow separations released\n", captures, worstRatio,
              slowButReleased);
  EXPECT_GT(captures, 20) << "premise: captures happen";
  EXPECT_GT(slowButReleased, 20) << "premise: slow separations that would not come back happen";
}

}  // namespace

namespace {

// ---------------------------------------------------------- whole runs

/// A robot of scenarios/sweeps/stress (the sweep's base: the regular
/// polygon of side 1 m, static allocation, exact allocator with
/// T_min = 1 N, continuous control, a bang-bang circle about the centre).
struct SweepCase {
  int cables = 4;
  double gravity = 9.81, mass = 1.0, radius = 0.05, inertia = 0.0008, damping = 0.01;
  double kp = 2000, kd = 10, circle = 0.1, period = 1.0, rate_hz = 0;
  cddr::CircleProfile profile = cddr::CircleProfile::BangBang;
};

cddr::SimulationResult runCase(const SweepCase& c, double duration, cddr::SimbodyPlantOptions plant = {},
                               std::function<bool(const cddr::PlantSample&)> on_sample = {}) {
  cddr::RobotParams p;
  p.anchors_m = cddr::regularPolygonAnchors(c.cables, 1.0);
  p.pulleys.assign(static_cast<size_t>(c.cables), cddr::Pulley{c.radius, c.inertia, c.damping});
  p.mass_kg = c.mass;
  p.gravity_mps2 = cddr::Vec2(0, -c.gravity);
  cddr::CircleParams circle;
  circle.radius_m = c.circle;
  circle.period_s = c.period;
  circle.profile = c.profile;
  cddr::ControllerParams gains;
  gains.kp = c.kp;
  gains.kd = c.kd;
  gains.rate_hz = c.rate_hz;
  const auto ctrl = std::make_shared<cddr::CartesianController>(
      std::make_shared<const cddr::Robot>(cddr::Robot(p)), cddr::makeCircle(circle),
      cddr::makeExactAllocator(cddr::TensionLimits{1.0, 1e9}), gains);
  cddr::SimulationOptions opt;
  opt.duration_s = duration;
  opt.sample_hz = 500;
  opt.on_sample = std::move(on_sample);
  return cddr::SimbodyPlant(ctrl, plant).simulate(opt);
}

/// Case 237 of the stress sweep (scenarios/sweeps/stress_rigid.yaml, seed
/// 27): vertical, 6 cables, 250 Hz control, a 3.6 kg mass on a 55 mm
/// bang-bang circle in 2.43 s; the sweep's most slack events (116 in 3 s).
SweepCase case237() {
  SweepCase c;
  c.cables = 6;
  c.rate_hz = 250;
  c.mass = 3.608344496076302;
  c.radius = 0.05427204865478627;
  c.inertia = 0.003844412814534098;
  c.damping = 0.009037923511517016;
  c.kp = 7502.721684745213;
  c.kd = 6.211414765799818;
  c.circle = 0.05533404163774451;
  c.period = 2.430554968859992;
  return c;
}

/// The re-tightenings of `r` and the most of one cable within 1 ms.
std::pair<int, int> retightenings(const cddr::SimulationResult& r) {
  int worst = 0, taut = 0;
  for (size_t a = 0; a < r.events.size(); ++a) {
    if (r.events[a].kind != CableEventKind::Taut) continue;
    ++taut;
    int burst = 0;
    for (size_t b = a; b < r.events.size() && r.events[b].t_s < r.events[a].t_s + 1e-3; ++b)
      burst += r.events[b].kind == CableEventKind::Taut && r.events[b].cable == r.events[a].cable;
    worst = std::max(worst, burst);
  }
  return {taut, worst};
}

TEST(SlackModel, ARattlingCableIsCapturedSoTheImpactsDoNotAccumulate) {
  // Case 237 of the stress sweep, whose cables slacken and tighten again
  // about 40 times a second. With the capture speed of 1 mm/s (the Zeno
  // rule) the run completes with no negative tension, and no cable takes
  // more than kMaxBurst re-tightenings within any 1 ms: a rattle is ended
  // by a capture. kMaxBurst: a cable that tightens, slackens at once and
  // tightens again for good counts 2; 8 leaves room for several genuine
  // re-tightenings in a bang-bang reversal. Premise: without the rule
  // (capture speed 0), the impacts of one cable accumulate far beyond
  // kMaxBurst within a millisecond (measured: 43, and 5942 re-tightenings
  // by kPremiseEnd_s = 1.5 s, where that run is cut; its first event is
  // after 1.3 s, and by 1.58 s it has logged 41271).
  constexpr int kMaxBurst = 8;
  constexpr double kPremiseEnd_s = 1.5;
  {
    cddr::SimbodyPlantOptions o;
    o.capture_speed_mps = 0;
    const auto [taut, worst] = retightenings(runCase(case237(), kPremiseEnd_s, o));
    EXPECT_GT(worst, kMaxBurst) << "premise: without the capture one cable rattles (" << taut
                                << " re-tightenings by t = " << kPremiseEnd_s << " s)";
    std::printf("[ metrics  ] capture speed 0, %.1f s: %d re-tightenings, at most %d of one cable within 1 ms\n",
                kPremiseEnd_s, taut, worst);
  }
  const cddr::SimulationResult r = runCase(case237(), 3.0);
  ASSERT_TRUE(r.completed) << r.failure;
  double lowest = 1e300;
  for (const auto& row : r.samples)
    for (int i = 0; i < row.tension_N.size(); ++i) lowest = std::min(lowest, row.tension_N[i]);
  EXPECT_GE(lowest, -1e-9) << "lowest sampled tension, N";
  const auto [taut, worst] = retightenings(r);
  EXPECT_LE(worst, kMaxBurst) << "most re-tightenings of one cable within 1 ms";
  EXPECT_GT(taut, 50) << "premise: the cables tighten again and again";
  std::printf("[ metrics  ] capture speed 1 mm/s, 3 s: %zu events (%d re-tightenings), at most %d of one cable "
              "within 1 ms, lowest tension %.3g N\n", r.events.size(), taut, worst, lowest);
}

}  // namespace
namespace {

TEST(SlackModel, TwoCablesThatSlackenEachOtherAreCapturedTogether) {
  // Case 35 of scenarios/sweeps/stress_beyond.yaml (seed 27): vertical, 8
  // cables, 1 kHz control, a 3.8 kg mass on an 87 mm circle in 0.83 s. Two
  // cables next to one anchor see-saw: the impact of one, with the other
  // captured, leaves a third separating slowly, which comes back 12 us
  // later and yanks the first open. The capture takes in every cable that
  // the captures leave separating slower than v_c, so the see-saw ends:
  // the 2 s run must complete with fewer than kMaxEvents events, no
  // negative tension. kMaxEvents: 140 measured; capturing only the cables
  // that the plastic impulses alone leave slow gave 27206 (one pair every
  // 12-14 us for 0.4 s), so 1000 is far from both.
  constexpr size_t kMaxEvents = 1000;
  SweepCase c;
  c.cables = 8;
  c.rate_hz = 1000;
  c.mass = 3.791423716081658;
  c.radius = 0.04426119258172503;
  c.inertia = 0.004589366033702886;
  c.damping = 0.0704159517591735;
  c.kp = 9858.230098144388;
  c.kd = 4.8472586589371325;
  c.circle = 0.08682121128568282;
  c.period = 0.8266263062943108;
  const cddr::SimulationResult r = runCase(c, 2.0);
  ASSERT_TRUE(r.completed) << r.failure;
  EXPECT_LT(r.events.size(), kMaxEvents) << "cable events in 2 s";
  double lowest = 1e300;
  for (const auto& row : r.samples)
    for (int i = 0; i < row.tension_N.size(); ++i) lowest = std::min(lowest, row.tension_N[i]);
  EXPECT_GE(lowest, -1e-9) << "lowest sampled tension, N";
  std::printf("[ metrics  ] stress_beyond case 35, 2 s: %zu events, lowest tension %.3g N\n", r.events.size(), lowest);
}

}  // namespace

namespace {

// ------------------------------------------------- events at one instant

TEST(SlackModel, CablesThatSlackenAndTightenAtOneInstantAreResolvedInOneProblem) {
  // 600 random states of 3-, 4- and 6-cable rigs with every cable at its
  // length but a random split into taut (enabled) and slack ones, random
  // speeds (cable speeds up to 1 m/s) and torques: at such an instant some
  // taut cables may have to slacken (a negative multiplier) while slack
  // ones close (an impact) or would close under the tensions of the rest.
  // One resolve() must leave every witness positive (no cable pushing, no
  // slack cable closing or stretched), and a second resolve() must change
  // nothing: no sequence of handlers is needed. The instants where one
  // resolve() logged both a slackening and a tightening are counted.
  std::mt19937 rng(72);
  std::bernoulli_distribution coin(0.5);
  int both = 0, total = 0;
  for (int n : {3, 4, 6}) {
    Rig rig(n, rigid());
    for (int trial = 0; trial < 200; ++trial) {
      State s = randomContact(rig, rng);
      // a random split; the slack cables still at their length
      rig.system.realize(s, Stage::Instance);
      for (int i = 0; i < n; ++i)
        if (coin(rng)) rig.matter.updConstraint(SimTK::ConstraintIndex(i)).disable(s);
      rig.system.realize(s, Stage::Acceleration);
      const size_t logged = rig.cables->getEvents(s).size();
      rig.cables->resolve(s);
      rig.system.realize(s, Stage::Acceleration);
      EXPECT_GE(rig.cables->getLowestWitness(s), 0.0)
          << n << " cables, trial " << trial << ": a cable is inconsistent after one resolve()";
      bool slackened = false, tightened = false;
      for (size_t e = logged; e < rig.cables->getEvents(s).size(); ++e) {
        slackened = slackened || rig.cables->getEvents(s)[e].kind == CableEventKind::Slack;
        tightened = tightened || rig.cables->getEvents(s)[e].kind == CableEventKind::Taut;
      }
      both += slackened && tightened;
      ++total;
      State again = s;
      EXPECT_FALSE(rig.cables->resolve(again)) << n << " cables, trial " << trial << ": a second resolve() changed the state";
    }
  }
  std::printf("[ metrics  ] %d instants, %d with a cable slackening and another tightening\n", total, both);
  EXPECT_GT(both, total / 10) << "premise: cables slacken and tighten at one instant";
}

// --------------------------------------------------- dips within a step

/// A torque on one pulley that dips from tau0 by `depth` N m for about
/// `width` s around t0 (a Gaussian in time): the cable's tension dips with
/// it, within one integrator step.
class DippingTorque final : public SimTK::Force::Custom::Implementation {
 public:
  DippingTorque(SimTK::MobilizedBody pulley, double tau0, double depth, double t0, double width)
      : m_pulley(pulley), m_tau0(tau0), m_depth(depth), m_t0(t0), m_width(width) {}
  double torque(double t) const {
    const double z = (t - m_t0) / m_width;
    return m_tau0 - m_depth * std::exp(-z * z);
  }
  void calcForce(const State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    m_pulley.applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), torque(s.getTime()), mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  SimTK::MobilizedBody m_pulley;
  double m_tau0, m_depth, m_t0, m_width;
};

TEST(SlackModel, AShortTensionDipInsideAStepIsFoundAndNoStepEndOrSampleShowsANegativeTension) {
  // The 3-cable rig at rest at its centre, every pulley holding 1 N m
  // (20 N of tension), pulley 1's torque dipping by 3 N m for a Gaussian of
  // 20, 50 and 100 us width at t0 = 5.5 ms: cable 1's tension, held taut,
  // goes to about -40 N for 40-200 us, inside one integrator step and
  // shorter than the old guard's 0.1 ms step floor (premise below), with
  // the tension at every step end positive. The steps are at most 1 ms (as
  // 1 kHz control ticks bound them in `cddr run`); at rest the Merson
  // integrator takes exactly those, [5, 6] ms among them, whose stage at
  // 5.5 ms sees the dip while neither step end does (and Simbody's retry of
  // the rejected step, [5, 5.1] and [5.1, 5.6] ms, would step over it). The
  // event-driven stepper must find it: cable 1 slack within 3 widths of t0,
  // and no step end and no 1 kHz output sample showing a taut cable below
  // -1e-9 N. (A dip between every evaluation of a step is below the
  // integrator's resolution: it then integrates the forcing itself wrong,
  // and no step end sees the dip either.)
  for (double width : {20e-6, 50e-6, 100e-6}) {
    Rig rig(3, rigid());
    const double t0 = 5.5e-3;
    // the torques: 1 N m on pulleys 2 and 3 (the rig's discrete forces), the dipping one on pulley 1
    SimTK::Force::Custom(rig.forces, new DippingTorque(rig.pulleys[0], 1.0, 3.0, t0, width));
    rig.system.realizeTopology();
    State s = rig.stateAt(cddr::Vec2(0, 0));
    rig.torques[1].setMobilityForce(s, 1.0);
    rig.torques[2].setMobilityForce(s, 1.0);
    {  // premise: with every cable held taut, cable 1 pulls before the dip and negative at t0
      State probe = s;
      probe.updTime() = t0;
      rig.system.realize(probe, Stage::Acceleration);
      EXPECT_LT(rig.cables->getTension(probe, 0), -10.0) << "premise: the dip takes cable 1 below zero";
      State before = s;
      rig.system.realize(before, Stage::Acceleration);
      EXPECT_GT(rig.cables->getTension(before, 0), 10.0) << "premise: cable 1 pulls before the dip";
    }
    rig.cables->resolve(s);
    SimTK::RungeKuttaMersonIntegrator integ(rig.system);
    integ.setAccuracy(1e-6);
    integ.setConstraintTolerance(1e-10);
    integ.setMaximumStepSize(1e-3);
    cddr::simbody::CableEventStepper stepper(rig.system, integ, *rig.cables);
    stepper.initialize(s);
    double lowest = 1e300;
    State sample;
    auto check = [&](const State& at) {
      rig.system.realize(at, Stage::Acceleration);
      for (int i = 0; i < rig.n; ++i)
        if (!rig.cables->isSlack(at, i)) lowest = std::min(lowest, rig.cables->getTension(at, i));
    };
    for (int k = 1; k <= 20; ++k) {
      const double t = k * 1e-3;
      for (;;) {
        while (stepper.getTime() < t) {
          stepper.step(0.02);
          stepper.handlePendingEvent();
          check(stepper.getState());
        }
        if (t >= stepper.getTime()) break;
        sample = stepper.getState();
        if (stepper.interpolate(t, sample)) {
          check(sample);
          break;
        }
      }
    }
    stepper.handlePendingEvent();
    double slackAt = -1;
    for (const auto& e : rig.cables->getEvents(stepper.getState()))
      if (e.cable == 0 && e.kind == CableEventKind::Slack && slackAt < 0) slackAt = e.t_s;
    EXPECT_NEAR(slackAt, t0, 3 * width) << "width " << width << " s: cable 1's slackening (-1: none found)";
    EXPECT_GE(lowest, -1e-9) << "width " << width << " s: a taut cable's tension at a step end or sample";
    std::printf("[ metrics  ] dip of %g us: cable 1 slack at %.9f s (t0 %.4f s), lowest taut tension %.3g N\n",
                width * 1e6, slackAt, t0, lowest);
  }
}

}  // namespace
