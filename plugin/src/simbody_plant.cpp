// The Simbody model of the CDDR; see simbody_plant.hpp for the conventions.
//
// This file deliberately does not say `using namespace SimTK`: Simbody's
// catch-all comparison operator templates then capture Eigen expressions.
#include "cddr/simbody_plant.hpp"

#include "cddr/simbody/cable_set.hpp"
#include "cddr/simbody/controller_force.hpp"
#include "cddr/simbody/pulleys.hpp"
#include "run_clock.hpp"

#include <Simbody.h>

#include <Eigen/Dense>

#include <algorithm>
#include <limits>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

using SimTK::MobilizerQIndex;
using SimTK::Stage;
using SimTK::State;
using SimTK::Vec3;

Vec3 toVec3(const Vec2& v) { return Vec3(v.x(), v.y(), 0); }
Vec2 toVec2(const Vec3& v) { return Vec2(v[0], v[1]); }

// The Simbody system of one run, assembled from the public components
// (cddr/simbody/): the point mass, one pulley per cable with its damper
// (and friction), the cable set, the controller force (or constant
// torques). Lives for one simulate() call.
struct RunSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  /// The end effector: the point mass on a Translation mobilizer, or a
  /// platform on a Planar one (q = theta, x, y).
  SimTK::MobilizedBody effector;
  bool platform = false;
  std::vector<SimTK::MobilizedBody::Pin> pulleys;
  simbody::Encoders encoders;
  std::optional<simbody::CableSet> cables;
  simbody::ControllerForce motors;  // empty without a controller
  bool controlled = false;
};

std::unique_ptr<RunSystem> build(const Robot& robot, const std::shared_ptr<const CartesianController>& controller,
                                 const VecN& tau, const SimbodyPlantOptions& options) {
  auto b = std::make_unique<RunSystem>();
  const int n = robot.numCables();
  const auto& p = robot.params();

  if (p.platform) {
    // A platform: a planar rigid body about its centre of mass (the body
    // origin), I_zz = I_G; a lamina's I_xx + I_yy = I_zz (the Planar
    // mobilizer does not use them).
    const double I = p.platform->inertia_kgm2;
    SimTK::Body::Rigid body(SimTK::MassProperties(p.mass_kg, Vec3(0), SimTK::Inertia(I / 2, I / 2, I)));
    b->effector = SimTK::MobilizedBody::Planar(b->matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
    b->platform = true;
  } else {
    // End effector: a point mass (no rotational dofs on a Translation mobilizer).
    SimTK::Body::Rigid massBody(SimTK::MassProperties(p.mass_kg, Vec3(0), SimTK::Inertia(0)));
    b->effector =
        SimTK::MobilizedBody::Translation(b->matter.Ground(), SimTK::Transform(), massBody, SimTK::Transform());
  }
  for (int i = 0; i < n; ++i) b->pulleys.push_back(simbody::addPulley(b->matter, b->forces, toVec3(p.anchors_m[i]), p.pulleys[i]));
  b->encoders = simbody::Encoders(b->pulleys);
  // Added only when some tau_c > 0, so that runs without friction are
  // unchanged bit for bit.
  if (robot.hasFriction()) simbody::PulleyFriction(b->forces, b->pulleys, p.pulleys);
  if (p.gravity_mps2.squaredNorm() > 0)
    SimTK::Force::UniformGravity(b->forces, b->matter, toVec3(p.gravity_mps2));
  // Constant force of the environment on the end effector, F_ext = -F_R
  // (the companion paper's F_R; zero in this paper).
  if (p.external_force_N.squaredNorm() > 0)
    SimTK::Force::ConstantForce(b->forces, b->effector, Vec3(0), toVec3(p.external_force_N));

  // Cable i from anchor A_i to the mass (or to the platform's attachment b_i),
  // wound on pulley i; taut at L0_i = |A_i| (|b_i - A_i|): beta = 0 at q = 0, eq. 7.
  // A tangent exit leaves the drum centred on A_i (the pulley, of radius r_i)
  // on the robot's wrap side, and its path length is the robot's L_i: the
  // same exit, radius, wrap and reference of the wrapped angle, so that
  // L0_i (and with it beta = 0 at q = 0) means the same in both plants.
  b->cables.emplace(b->system, b->matter, b->forces, options);
  for (int i = 0; i < n; ++i) {
    simbody::Cable c;
    c.anchor_G = toVec3(p.anchors_m[i]);
    c.body = b->effector;
    if (p.platform) c.station_B = toVec3(p.platform->attachments_m[i]);
    c.pulley = b->pulleys[i];
    c.radius_m = robot.radii()[i];
    c.length_m = robot.initialLengths()[i];
    const CableExit& exit = robot.cableExit(i);
    c.tangent_exit = exit.exit == Exit::Tangent;
    c.wrap = exit.wrap;
    c.phi_reference_G = toVec3(exit.reference);
    b->cables->addCable(c);
  }
  if (controller) {
    b->motors = simbody::ControllerForce(b->system, b->forces, controller, b->encoders, &*b->cables);
    b->controlled = true;
  } else {
    for (int i = 0; i < n; ++i)
      SimTK::Force::MobilityConstantForce(b->forces, b->pulleys[i], SimTK::MobilizerUIndex(0), tau[i]);
  }
  b->system.realizeTopology();
  return b;
}

PlantSample sampleOf(const RunSystem& b, const State& s) {
  const int n = b.cables->getNumCables();
  PlantSample row;
  row.t_s = s.getTime();
  row.X = toVec2(b.effector.getBodyOriginLocation(s));
  row.Xd = toVec2(b.effector.getBodyOriginVelocity(s));
  if (b.platform) {
    row.theta_rad = SimTK::MobilizedBody::Planar::downcast(b.effector).getAngle(s);
    row.thetad_radps = b.effector.getBodyAngularVelocity(s)[2];
  }
  row.beta_rad = b.encoders.getAngles(s);
  row.betad_radps = b.encoders.getRates(s);
  row.tension_N = VecN::Zero(n);
  row.slack.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    row.tension_N[i] = b.cables->getTension(s, i);
    row.slack[i] = b.cables->isSlack(s, i) ? 1 : 0;
  }
  if (b.controlled) row.control = b.motors.getOutput(s);
  return row;
}

std::unique_ptr<SimTK::Integrator> makeIntegrator(SimbodyIntegrator which, const SimTK::MultibodySystem& system) {
  switch (which) {
    case SimbodyIntegrator::RungeKuttaMerson: return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    case SimbodyIntegrator::RungeKutta3: return std::make_unique<SimTK::RungeKutta3Integrator>(system);
    case SimbodyIntegrator::RungeKuttaFeldberg: return std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
    case SimbodyIntegrator::RungeKutta2: return std::make_unique<SimTK::RungeKutta2Integrator>(system);
    case SimbodyIntegrator::Verlet: return std::make_unique<SimTK::VerletIntegrator>(system);
    case SimbodyIntegrator::SemiExplicitEuler2: return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
    case SimbodyIntegrator::CPodes: return std::make_unique<SimTK::CPodesIntegrator>(system);
  }
  throw std::invalid_argument("simbody plant: unknown integrator " + std::to_string(static_cast<int>(which)));
}

// One run of the model through the instants of a RunClock (run_clock.hpp).
class SimbodyRun final : public detail::SteppedPlant {
 public:
  SimbodyRun(const Robot& robot, const std::shared_ptr<const CartesianController>& controller, const VecN& tau,
             const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt)
      : m_b(build(robot, controller, tau, plantOptions)),
        m_integ(makeIntegrator(plantOptions.integrator, m_b->system)), m_guard(*m_b->cables),
        m_anchorAllocations(plantOptions.anchor_allocations && m_b->controlled) {
    State state = m_b->system.getDefaultState();
    // Start at rest with every cable at its length: beta from eq. (7).
    const Reference start = controller ? controller->trajectory().at(0) : Reference{};
    const Vec2 X0 = opt.initial_position_m.allFinite() ? opt.initial_position_m : start.X;
    const double theta0 = std::isfinite(opt.initial_theta_rad) ? opt.initial_theta_rad : start.theta;
    const VecQ q0 = robot.pose(X0, theta0);
    if (m_b->platform) {
      auto& planar = SimTK::MobilizedBody::Planar::updDowncast(m_b->effector);
      planar.setAngle(state, theta0);
      planar.setTranslation(state, SimTK::Vec2(X0.x(), X0.y()));
    } else {
      SimTK::MobilizedBody::Translation::updDowncast(m_b->effector).setQToFitTranslation(state, toVec3(X0));
    }
    VecN beta0 = robot.pulleyAngles(q0);
    for (int i = 0; i < robot.numCables(); ++i) m_b->pulleys[i].setOneQ(state, MobilizerQIndex(0), beta0[i]);
    // Elastic cables start stretched to the tensions the controller
    // allocates at t = 0 (at rest, so T = EA delta / (l - delta) with
    // l = |X0 - A_i| the free length before winding in delta, the free span
    // l_i = L_i - r_i phi_i for a tangent exit: delta = T l / (EA + T)),
    // rather than at zero tension, flagged slack.
    // The encoders see the wound-in pulleys, which moves the controller's
    // estimate and so its tensions a little: a few fixed-point passes
    // (each shrinks the change by ~T / EA) make the two agree.
    if (controller && plantOptions.cable.model == CableModel::Elastic) {
      const VecN L = robot.freeLengths(q0);
      const VecN betaRigid = beta0;
      VecN T = VecN::Zero(robot.numCables());
      for (int pass = 0; pass < 8; ++pass) {
        m_b->system.realize(state, Stage::Velocity);
        const VecN next = m_b->motors.evaluate(state).tension_cmd_N.cwiseMax(0.0);
        const bool settled = (next - T).cwiseAbs().maxCoeff() < 1e-12 * (1.0 + next.cwiseAbs().maxCoeff());
        T = next;
        for (int i = 0; i < robot.numCables(); ++i) {
          beta0[i] = betaRigid[i] + T[i] * L[i] / (plantOptions.cable.stiffness_EA_N + T[i]) / robot.radii()[i];
          m_b->pulleys[i].setOneQ(state, MobilizerQIndex(0), beta0[i]);
        }
        if (settled) break;
      }
    }
    if (m_b->controlled && m_b->motors.isSampled()) m_b->motors.initializeHeld(state);
    // The cables that cannot start taut (their tension would be negative)
    // start slack: logged as slack events at t = 0.
    m_b->cables->resolve(state);

    m_integ->setAccuracy(opt.accuracy);
    m_integ->setConstraintTolerance(1e-10);
    m_integ->setReturnEveryInternalStep(true);
    m_integ->initialize(state);
  }

  double time() const override { return m_integ->getTime(); }

  // Steps until the current step interval [m_prev.t, advanced time] holds
  // t, never beyond `limit` (the next control tick, or the end). The
  // integrator returns after every internal step (setReturnEveryInternalStep)
  // and is never asked to stop at a sample: its steps are those it would
  // take anyway (Simbody's step size depends on tMax = limit only), and
  // sample() interpolates within the step itself, as Simbody would, but
  // into a State it keeps rather than a fresh copy of the advanced state
  // per sample (a State copy costs more than a step: 32 % of a continuous
  // paper run's instructions, callgrind). Triggered (witness) events are
  // handled as SimTK::TimeStepper does, once the samples before them are out.
  void advanceTo(double t, double limit) override {
    m_sampleT = t;
    while (m_integ->getAdvancedTime() < t) {
      handlePendingEvent();
      keepStepStart();
      const double guarded = m_integ->getAdvancedTime() + m_guard.nextStepLimit(m_integ->getAdvancedState());
      const auto status = m_integ->stepTo(limit, std::min(limit, guarded));
      if (status == SimTK::Integrator::ReachedEventTrigger) m_eventPending = true;
      if (status == SimTK::Integrator::EndOfSimulation)
        throw std::runtime_error(m_integ->getTerminationReasonString(m_integ->getTerminationReason()));
    }
  }

  // Sample-and-hold control tick at the current state, which is the
  // integrator's advanced state (it stopped exactly at the tick): the held
  // output is written straight into it (ControllerForce::updateHeld, which
  // re-resolves the cables if the torque step makes a taut one push) and the
  // integrator restarted.
  void controlTick() override {
    handlePendingEvent();
    const Stage lowest = m_b->motors.updateHeld(m_integ->updAdvancedState());
    m_integ->reinitialize(lowest, false);
    // Usually only the held output changed; a re-resolved taut set (Instance)
    // needs the whole State.
    m_sampleStale = std::max(m_sampleStale, lowest <= Stage::Instance ? Stale::All : Stale::Held);
    m_guard.reset();  // the torque step moves the tensions
  }

  PlantSample sample() override {
    // (An advanced state that the integrator backed up to a witness's
    // trigger time is realized only through Velocity.)
    const State& advanced = m_integ->getAdvancedState();
    m_b->system.realize(advanced, Stage::Acceleration);
    if (m_sampleT >= advanced.getTime()) return sampleOf(*m_b, advanced);
    // Within the step [m_prev.t, advanced time]: Simbody's own interpolation
    // (AbstractIntegratorRep::createInterpolatedState): cubic Hermite in y
    // from the step's end values and derivatives, then the kinematics
    // projected onto the constraint manifold (local only, at the
    // integrator's constraint tolerance). The discrete variables (slack
    // set, held torques, event log) are the advanced state's, copied only
    // when an event or a tick has changed them: the whole State after an
    // event, only the held output after a tick (a State copy costs ~0.4 M
    // instructions, more than the rest of the sample: output faster than
    // the ticks copied one per tick, callgrind).
    if (m_sampleStale == Stale::All) m_sample = advanced;
    else if (m_sampleStale == Stale::Held) m_b->motors.copyHeld(advanced, m_sample);
    m_sampleStale = Stale::None;
    const double t0 = m_prev.t, t1 = advanced.getTime(), h = t1 - t0, d = (m_sampleT - t0) / h;
    const double cy1 = d * d * (3 - 2 * d), cy0 = 1 - cy1;
    const double hdd1 = h * d * (d - 1), cf1 = hdd1 * d, cf0 = cf1 - hdd1;
    m_sample.updY() = cy0 * m_prev.y + cy1 * advanced.getY() + cf0 * m_prev.ydot + cf1 * advanced.getYDot();
    m_sample.updTime() = m_sampleT;
    const SimTK::System& system = m_b->system;
    SimTK::ProjectOptions project(m_integ->getConstraintToleranceInUse());
    project.setOption(SimTK::ProjectOptions::LocalOnly);
    SimTK::ProjectResults results;
    SimTK::Vector noErrorEstimate;
    system.realize(m_sample, Stage::Time);
    system.prescribeQ(m_sample);
    system.realize(m_sample, Stage::Position);
    system.projectQ(m_sample, noErrorEstimate, project, results);
    system.prescribeU(m_sample);
    system.realize(m_sample, Stage::Velocity);
    results.clear();
    system.projectU(m_sample, noErrorEstimate, project, results);
    system.realize(m_sample, Stage::Acceleration);
    return sampleOf(*m_b, m_sample);
  }

  void finish(SimulationResult& result) {
    handlePendingEvent();
    result.events = m_b->cables->getEvents(m_integ->getState());
    result.control_evaluations = m_b->controlled ? m_b->motors.getNumEvaluations() : 0;
    result.continued_allocations = m_b->controlled ? m_b->motors.getNumContinuedAllocations() : 0;
    result.integrator_steps = m_integ->getNumStepsTaken();
    result.integrator_evaluations = m_integ->getNumRealizations();
  }

 private:
  void handlePendingEvent() {
    if (!m_eventPending) return;
    m_eventPending = false;
    SimTK::HandleEventsOptions handleOpts(m_integ->getConstraintToleranceInUse());
    SimTK::HandleEventsResults results;
    m_b->system.handleEvents(m_integ->updAdvancedState(), SimTK::Event::Cause::Triggered,
                             m_integ->getTriggeredEvents(), handleOpts, results);
    m_integ->reinitialize(results.getLowestModifiedStage(),
                         results.getExitStatus() == SimTK::HandleEventsResults::ShouldTerminate);
    m_sampleStale = Stale::All;
    m_guard.reset();
  }
  // The start of the next step: the advanced state's time, y and dy/dt
  // (realized through Acceleration, as the integrator needs it anyway).
  void keepStepStart() {
    const State& s = m_integ->getAdvancedState();
    if (m_anchorAllocations) m_b->motors.beginStep(s);
    m_b->system.realize(s, Stage::Acceleration);
    m_prev.t = s.getTime();
    m_prev.y = s.getY();
    m_prev.ydot = s.getYDot();
  }

  std::unique_ptr<RunSystem> m_b;
  std::unique_ptr<SimTK::Integrator> m_integ;
  struct {
    double t = 0;
    SimTK::Vector y, ydot;
  } m_prev;                     // the current step's start
  double m_sampleT = 0;         // the time asked for by the last advanceTo
  bool m_eventPending = false;  // a witness triggered at the advanced time, not yet handled
  State m_sample;               // the interpolated sample's state
  // Which of its discrete variables are out of date (ordered: All > Held).
  enum class Stale { None, Held, All };
  Stale m_sampleStale = Stale::All;
  simbody::TensionDipGuard m_guard;  // a step limit for rigid cables
  bool m_anchorAllocations = false;  // SimbodyPlantOptions::anchor_allocations, with a controller
                                     // (beginStep itself does nothing where anchoring cannot help)
};

SimulationResult run(const Robot& robot, const std::shared_ptr<const CartesianController>& controller,
                     const VecN& tau, const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt) {
  const detail::RunClock clock(opt.duration_s, opt.sample_hz, controller ? controller->params().rate_hz : 0.0);
  SimulationResult result;
  SimbodyRun plant(robot, controller, tau, plantOptions, opt);
  detail::driveRun(plant, clock, robot, controller ? &controller->trajectory() : nullptr, opt, "simbody", result);
  plant.finish(result);
  return result;
}

}  // namespace

SimbodyPlant::SimbodyPlant(std::shared_ptr<const CartesianController> controller, SimbodyPlantOptions options)
    : m_controller(std::move(controller)), m_options(options) {
  if (!m_controller) throw std::invalid_argument("simbody plant: a controller is required");
  requireValid(options, "simbody plant");
}

SimbodyPlant::~SimbodyPlant() = default;

SimulationResult SimbodyPlant::simulate(const SimulationOptions& options) const {
  return run(m_controller->robot(), m_controller, VecN(), m_options, options);
}

SimulationResult SimbodyPlant::simulateConstantTorques(const Robot& robot, const VecN& tau,
                                                       const SimulationOptions& options,
                                                       SimbodyPlantOptions plantOptions) {
  if (tau.size() != robot.numCables())
    throw std::invalid_argument("simbody plant: " + std::to_string(tau.size()) + " torques for " +
                                std::to_string(robot.numCables()) + " cables");
  requireValid(plantOptions, "simbody plant");
  return run(robot, nullptr, tau, plantOptions, options);
}

}  // namespace cddr
