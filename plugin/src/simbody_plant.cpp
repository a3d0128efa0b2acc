// The Simbody model of the CDDR; see simbody_plant.hpp for the conventions.
//
// This file deliberately does not say `using namespace SimTK`: Simbody's
// catch-all comparison operator templates then capture Eigen expressions.
#include "cddr/simbody_plant.hpp"

#include "cddr/simbody/cable_event_stepper.hpp"
#include "cddr/simbody/cable_set.hpp"
#include "cddr/simbody/cable_time_stepper.hpp"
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
  CableSetOptions cableOptions = options;
  cableOptions.method = options.integrator == SimbodyIntegrator::TimeStepping ? RigidCableMethod::TimeStepping
                                                                             : RigidCableMethod::EventDriven;
  b->cables.emplace(b->system, b->matter, b->forces, cableOptions);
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

// The row of `s`; the tensions and slack flags from `cables` (default: s).
PlantSample sampleOf(const RunSystem& b, const State& s, const State* cables = nullptr) {
  const State& c = cables ? *cables : s;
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
    row.tension_N[i] = b.cables->getTension(c, i);
    row.slack[i] = b.cables->isSlack(c, i) ? 1 : 0;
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
    case SimbodyIntegrator::TimeStepping: break;  // not an integrator: TimeSteppingRun
  }
  throw std::invalid_argument("simbody plant: unknown integrator " + std::to_string(static_cast<int>(which)));
}

// The initial state: at rest on the reference X_R(0) (or the options'
// position), every cable at its length (beta from eq. 7); the held output
// of sampled control at t = 0. The taut set is the method's to decide.
State startState(RunSystem& b, const Robot& robot, const std::shared_ptr<const CartesianController>& controller,
                 const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt) {
  State state = b.system.getDefaultState();
  // Start at rest with every cable at its length: beta from eq. (7).
  const Reference start = controller ? controller->trajectory().at(0) : Reference{};
  const Vec2 X0 = opt.initial_position_m.allFinite() ? opt.initial_position_m : start.X;
  const double theta0 = std::isfinite(opt.initial_theta_rad) ? opt.initial_theta_rad : start.theta;
  const VecQ q0 = robot.pose(X0, theta0);
  if (b.platform) {
    auto& planar = SimTK::MobilizedBody::Planar::updDowncast(b.effector);
    planar.setAngle(state, theta0);
    planar.setTranslation(state, SimTK::Vec2(X0.x(), X0.y()));
  } else {
    SimTK::MobilizedBody::Translation::updDowncast(b.effector).setQToFitTranslation(state, toVec3(X0));
  }
  VecN beta0 = robot.pulleyAngles(q0);
  for (int i = 0; i < robot.numCables(); ++i) b.pulleys[i].setOneQ(state, MobilizerQIndex(0), beta0[i]);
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
      b.system.realize(state, Stage::Velocity);
      const VecN next = b.motors.evaluate(state).tension_cmd_N.cwiseMax(0.0);
      const bool settled = (next - T).cwiseAbs().maxCoeff() < 1e-12 * (1.0 + next.cwiseAbs().maxCoeff());
      T = next;
      for (int i = 0; i < robot.numCables(); ++i) {
        beta0[i] = betaRigid[i] + T[i] * L[i] / (plantOptions.cable.stiffness_EA_N + T[i]) / robot.radii()[i];
        b.pulleys[i].setOneQ(state, MobilizerQIndex(0), beta0[i]);
      }
      if (settled) break;
    }
  }
  if (b.controlled && b.motors.isSampled()) b.motors.initializeHeld(state);
  return state;
}

// One run of the model through the instants of a RunClock (run_clock.hpp).
class SimbodyRun final : public detail::SteppedPlant {
 public:
  SimbodyRun(const Robot& robot, const std::shared_ptr<const CartesianController>& controller, const VecN& tau,
             const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt)
      : m_b(build(robot, controller, tau, plantOptions)),
        m_integ(makeIntegrator(plantOptions.integrator, m_b->system)), m_stepper(m_b->system, *m_integ, *m_b->cables),
        m_options(opt), m_budget(opt.max_steps_per_interval),
        m_anchorAllocations(plantOptions.anchor_allocations && m_b->controlled) {
    State state = startState(*m_b, robot, controller, plantOptions, opt);
    // The cables that cannot start taut (their tension would be negative)
    // start slack: logged as slack events at t = 0.
    m_b->cables->resolve(state);

    m_integ->setAccuracy(opt.accuracy);
    m_integ->setConstraintTolerance(1e-10);
    m_stepper.initialize(state);
  }

  double time() const override { return m_stepper.getTime(); }

  // Steps until the current step [start, advanced time] holds t, never
  // beyond `limit` (the next control tick, or the end). The integrator
  // returns after every internal step and is never asked to stop at a
  // sample: its steps are those it would take anyway (Simbody's step size
  // depends on tMax = limit only), and sample() interpolates within the
  // step itself, as Simbody would, but into a State it keeps rather than a
  // fresh copy of the advanced state per sample (a State copy costs more
  // than a step: 32 % of a continuous paper run's instructions, callgrind).
  // Cable events (simbody::CableEventStepper) are handled as
  // SimTK::TimeStepper does, once the samples before them are out.
  void advanceTo(double t, double limit) override {
    m_sampleT = t;
    m_limit = limit;
    m_budget.start(m_stepper.getTime(), t);
    while (m_stepper.getTime() < t) {
      detail::checkStop(m_options);  // between steps: a stop asked for ends the run within one step
      m_budget.step();
      if (m_stepper.handlePendingEvent()) m_sampleStale = Stale::All;
      if (m_anchorAllocations) m_b->motors.beginStep(m_stepper.getState());
      m_stepper.step(limit);
    }
  }

  // Sample-and-hold control tick at the current state, which is the
  // integrator's advanced state (it stopped exactly at the tick): the held
  // output is written straight into it (ControllerForce::updateHeld, which
  // re-resolves the cables if the torque step makes the taut set
  // inconsistent) and the integrator restarted.
  void controlTick() override {
    if (m_stepper.handlePendingEvent()) m_sampleStale = Stale::All;
    const Stage lowest = m_b->motors.updateHeld(m_stepper.updState());
    m_stepper.reinitialize(lowest);
    // Usually only the held output changed; a re-resolved taut set (Instance)
    // needs the whole State.
    m_sampleStale = std::max(m_sampleStale, lowest <= Stage::Instance ? Stale::All : Stale::Held);
  }

  PlantSample sample() override {
    // (An advanced state that the integrator backed up to a witness's
    // trigger time is realized only through Velocity.)
    const State& advanced = m_stepper.getState();
    m_b->system.realize(advanced, Stage::Acceleration);
    if (m_sampleT >= advanced.getTime()) return sampleOf(*m_b, advanced);
    // Within the step: the discrete variables (slack set, held torques,
    // event log) are the advanced state's, copied only when an event or a
    // tick has changed them: the whole State after an event, only the held
    // output after a tick (a State copy costs ~0.4 M instructions, more than
    // the rest of the sample: output faster than the ticks copied one per
    // tick, callgrind).
    if (m_sampleStale == Stale::All) m_sample = advanced;
    else if (m_sampleStale == Stale::Held) m_b->motors.copyHeld(advanced, m_sample);
    m_sampleStale = Stale::None;
    // A cable inconsistent at the sample is an event before it, which the
    // step has been cut back to: step on, then sample.
    if (!m_stepper.interpolate(m_sampleT, m_sample)) {
      advanceTo(m_sampleT, m_limit);
      return sample();
    }
    return sampleOf(*m_b, m_sample);
  }

  void finish(SimulationResult& result) {
    m_stepper.handlePendingEvent();
    result.events = m_b->cables->getEvents(m_stepper.getState());
    result.control_evaluations = m_b->controlled ? m_b->motors.getNumEvaluations() : 0;
    result.continued_allocations = m_b->controlled ? m_b->motors.getNumContinuedAllocations() : 0;
    result.integrator_steps = m_integ->getNumStepsTaken();
    result.integrator_evaluations = m_integ->getNumRealizations();
  }

 private:
  std::unique_ptr<RunSystem> m_b;
  std::unique_ptr<SimTK::Integrator> m_integ;
  simbody::CableEventStepper m_stepper;
  const SimulationOptions& m_options;  // outlives the run (simulate()'s argument)
  detail::StepBudget m_budget;         // steps between two instants of the run
  double m_sampleT = 0;         // the time asked for by the last advanceTo
  double m_limit = 0;           // and its limit
  State m_sample;               // the interpolated sample's state
  // Which of its discrete variables are out of date (ordered: All > Held).
  enum class Stale { None, Held, All };
  Stale m_sampleStale = Stale::All;
  bool m_anchorAllocations = false;  // SimbodyPlantOptions::anchor_allocations, with a controller
                                     // (beginStep itself does nothing where anchoring cannot help)
};

// The same model stepped by simbody::CableTimeStepper at the fixed step
// SimbodyPlantOptions::time_step_s (cut short at the ticks and the end),
// through the instants of a RunClock. Within a step q moves linearly and u,
// the tensions and the applied torques are the step's: a sample inside a
// step takes them so.
class TimeSteppingRun final : public detail::SteppedPlant {
 public:
  TimeSteppingRun(const Robot& robot, const std::shared_ptr<const CartesianController>& controller, const VecN& tau,
                  const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt)
      : m_b(build(robot, controller, tau, plantOptions)), m_stepper(m_b->system, *m_b->cables),
        m_h(plantOptions.time_step_s), m_options(opt) {
    if (!(m_h > 0) || !std::isfinite(m_h))
      throw std::invalid_argument("simbody plant: time step = " + std::to_string(m_h) + " s must be finite and > 0");
    m_stepper.initialize(startState(*m_b, robot, controller, plantOptions, opt));
    // The sample at t = 0 shows the tensions of a first step of h.
    m_stepper.primeTensions(m_h);
    keepApplied();
  }

  double time() const override { return m_stepper.getTime(); }

  // Steps of h until the last step holds t, never beyond `limit`; a step
  // that would end within round-off short of the limit ends on it.
  void advanceTo(double t, double limit) override {
    m_sampleT = t;
    while (m_stepper.getTime() < t) {
      // Between steps; fixed steps of h cannot stick, so no step bound.
      detail::checkStop(m_options);
      const double t0 = m_stepper.getTime();
      keepApplied();
      if (limit - t0 <= m_h * (1 + 1e-9)) m_stepper.stepTo(limit);
      else m_stepper.stepTo(t0 + m_h);
      m_sampleStale = std::max(m_sampleStale, Stale::Step);
    }
  }

  void controlTick() override {
    const Stage lowest = m_b->motors.updateHeld(m_stepper.updState());
    (void)lowest;  // the cable set decides nothing between steps
    m_b->system.realize(m_stepper.getState(), Stage::Velocity);
    m_sampleStale = Stale::All;
  }

  PlantSample sample() override {
    const State& end = m_stepper.getState();
    PlantSample row;
    if (m_sampleT >= end.getTime() || m_stepper.getNumSteps() == 0) {
      row = sampleOf(*m_b, end);
    } else {
      // Inside the last step: q linear, the rest the step's.
      if (m_sampleStale == Stale::All) m_sample = end;
      m_sampleStale = Stale::None;
      m_sample.updTime() = m_sampleT;
      m_sample.updQ() = m_stepper.getStepStartQ() + (m_sampleT - m_stepper.getStepStartTime()) * m_stepper.getStepQDot();
      m_sample.updU() = end.getU();
      m_b->system.realize(m_sample, Stage::Velocity);
      row = sampleOf(*m_b, m_sample, &end);
    }
    // What the motors applied over the step: under continuous control the
    // output at its start.
    if (m_b->controlled && !m_b->motors.isSampled()) row.control = m_applied;
    return row;
  }

  void finish(SimulationResult& result) {
    result.events = m_b->cables->getEvents(m_stepper.getState());
    result.control_evaluations = m_b->controlled ? m_b->motors.getNumEvaluations() : 0;
    result.continued_allocations = m_b->controlled ? m_b->motors.getNumContinuedAllocations() : 0;
    result.integrator_steps = m_stepper.getNumSteps();
    result.integrator_evaluations = m_stepper.getNumSteps();
  }

 private:
  // The controller's output at the next step's start, applied over it.
  void keepApplied() {
    if (!m_b->controlled) return;
    m_b->system.realize(m_stepper.getState(), Stage::Velocity);
    m_applied = m_b->motors.getOutput(m_stepper.getState());
  }

  std::unique_ptr<RunSystem> m_b;
  simbody::CableTimeStepper m_stepper;
  double m_h;
  const SimulationOptions& m_options;  // outlives the run (simulate()'s argument)
  double m_sampleT = 0;
  ControlOutput m_applied;
  State m_sample;
  // m_sample's discrete variables: All after a tick (the held output);
  // Step: only the tensions changed, which a sample takes from the step.
  enum class Stale { None, Step, All };
  Stale m_sampleStale = Stale::All;
};

SimulationResult run(const Robot& robot, const std::shared_ptr<const CartesianController>& controller,
                     const VecN& tau, const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt) {
  const detail::RunClock clock(opt.duration_s, opt.sample_hz, controller ? controller->params().rate_hz : 0.0);
  SimulationResult result;
  const Trajectory* trajectory = controller ? &controller->trajectory() : nullptr;
  if (plantOptions.integrator == SimbodyIntegrator::TimeStepping) {
    TimeSteppingRun plant(robot, controller, tau, plantOptions, opt);
    detail::driveRun(plant, clock, robot, trajectory, opt, "simbody", result);
    plant.finish(result);
  } else {
    SimbodyRun plant(robot, controller, tau, plantOptions, opt);
    detail::driveRun(plant, clock, robot, trajectory, opt, "simbody", result);
    plant.finish(result);
  }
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
