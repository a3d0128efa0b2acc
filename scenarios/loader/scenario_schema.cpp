// The table of scenario_schema.hpp: every key of a scenario, once.
#include "scenario_schema.hpp"

#include "scenario_text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace cddr::scenario::schema {
namespace {

using text::formatNumber;
using text::formatPoints;
using text::shortPoint;

// ---- checks of single values: the problem, or "" when the value is fine
std::function<std::string(double)> positive() {
  return [](double v) { return v > 0 ? std::string() : "must be > 0"; };
}
std::function<std::string(double)> nonNegative(const std::string& why = "") {
  return [why](double v) { return v >= 0 ? std::string() : "must be >= 0" + why; };
}
/// lo < v <= hi.
std::function<std::string(double)> leftOpen(double lo, double hi, const std::string& shown) {
  return [=](double v) { return v > lo && v <= hi ? std::string() : "must be in " + shown; };
}
/// An even number of pixels in [lo, hi] (H.264 with 4:2:0 chroma needs even sizes).
std::function<std::string(double)> evenPixels(int lo, int hi) {
  return [=](double v) {
    return v >= lo && v <= hi && std::fmod(v, 2.0) == 0
               ? std::string()
               : "must be an even number of pixels in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
}

/// What every field has: its path, kind and documentation.
Field declared(const std::string& path, Kind kind, const std::string& unit, const std::string& meaning,
               const std::string& allowed) {
  Field f;
  f.path = path;
  f.kind = kind;
  f.unit = unit;
  f.meaning = meaning;
  f.allowed = allowed;
  return f;
}

template <class E>
Field choice(const std::string& path, const Choices<E>& table, std::string& (*member)(Scenario&),
             const std::string& meaning, const std::string& allowed = "") {
  Field f = declared(path, Kind::Choice, "", meaning, allowed);
  for (const Choice<E>& c : table) {
    f.choices.push_back(c.name);
    f.choice_docs.push_back(c.doc);
  }
  f.text = member;
  return f;
}

Field number(const std::string& path, double& (*member)(Scenario&), const std::string& unit,
             const std::string& meaning, const std::string& allowed,
             std::function<std::string(double)> check = {}) {
  Field f = declared(path, Kind::Number, unit, meaning, allowed);
  f.check = std::move(check);
  f.number = member;
  return f;
}

Field infinite(Field f, const std::string& note = "") {
  f.allow_infinity = true;
  f.default_note = note;
  return f;
}

Field integer(const std::string& path, int& (*member)(Scenario&), const std::string& meaning,
              const std::string& allowed, std::function<std::string(double)> check,
              const std::string& unit = "") {
  Field f = declared(path, Kind::Integer, unit, meaning, allowed);
  f.check = std::move(check);
  f.integer = member;
  return f;
}

/// One number, or a list of numbers (one per pose axis), each >= 0.
Field gains(const std::string& path, double& (*scalar)(Scenario&), std::vector<double>& (*axes)(Scenario&),
            const std::string& unit, const std::string& meaning) {
  Field f = declared(path, Kind::Gains, unit, meaning, "≥ 0 (each)");
  f.check = nonNegative();
  f.number = scalar;
  f.numbers = axes;
  return f;
}

Field boolean(const std::string& path, bool& (*member)(Scenario&), const std::string& meaning) {
  Field f = declared(path, Kind::Bool, "", meaning, "`true`, `false`");
  f.boolean = member;
  return f;
}

Field point(const std::string& path, Point& (*member)(Scenario&), const std::string& unit,
            const std::string& meaning, const std::string& allowed, bool optional = false) {
  Field f = declared(path, optional ? Kind::OptionalPoint : Kind::Point, unit, meaning, allowed);
  f.point = member;
  return f;
}

Field textField(const std::string& path, std::string& (*member)(Scenario&), const std::string& meaning,
                const std::string& default_doc, const std::string& allowed) {
  Field f = declared(path, Kind::Text, "", meaning, allowed);
  f.default_doc = default_doc;
  f.text = member;
  return f;
}

#define CDDR_MEMBER(T, expr) +[](Scenario& s) -> T& { return s.expr; }

// controller.gravity_compensation when the key is absent: on when there is a
// constant load (robot.gravity or robot.external_force non-zero), with a note
// saying so; off, the paper's controller leaves the load to the PD term,
// which holds it only with a steady tracking error.
std::optional<std::string> gravityCompensationDefault(Scenario& s) {
  const auto nonZero = [](const Point& p) { return p[0] != 0.0 || p[1] != 0.0; };
  std::vector<std::string> set;
  if (nonZero(s.robot.gravity)) set.push_back("robot.gravity is " + shortPoint(s.robot.gravity));
  if (nonZero(s.robot.external_force)) set.push_back("robot.external_force is " + shortPoint(s.robot.external_force));
  s.controller.gravity_compensation = !set.empty();
  if (set.empty()) return std::nullopt;
  return "controller.gravity_compensation: true by default because " +
         (set.size() == 2 ? set[0] + " and " + set[1] : set[0]) +
         " (the controller adds -m g - F_ext to the cable wrench the allocator must "
         "produce; set it to false to leave the load to the PD term)";
}

// simulation.accuracy when the key is absent: 1e-6 (SimulationOptions'), the
// cheapest within 1e-6 m of a tight reference on the paper's rigid-cable
// cases (README, "Integrators"); for elastic cables 1e-7, with a note:
// beyond/elastic_cables.yaml at 1e-6 is 2.8e-6 m and 0.53 N off a 1e-10 run,
// at 1e-7 8.2e-8 m and 0.066 N.
std::optional<std::string> accuracyDefault(Scenario& s) {
  if (s.robot.cable.model != "elastic") return std::nullopt;
  s.simulation.accuracy = kElasticAccuracy;
  return "simulation.accuracy: 1e-7 by default for elastic cables (1e-6, the rigid cables' default, leaves "
         "their stiff tensions ~0.5 N off)";
}

std::vector<Field> table() {
  std::vector<Field> t;
  // ------------------------------------------------------------- top level
  t.push_back(textField("name", CDDR_MEMBER(std::string, name),
                        "name of the run (for the report) and of its output folder `out/<name>`",
                        "the file's stem (`fig5.yaml` → `fig5`)",
                        "one folder name: not empty, not `.` or `..`, no `/` or `\\`, not starting with `-`, no "
                        "control characters, UTF-8, at most 245 bytes; the file's stem is checked the same way "
                        "when there is no `name`"));
  t.push_back(textField("description", CDDR_MEMBER(std::string, description), "free text for the report", "`\"\"`",
                        "a string (block scalars `\\|` welcome)"));

  // ----------------------------------------------------------------- robot
  {
    Field f = integer("robot.cables", CDDR_MEMBER(int, robot.cables),
                      "number of cables `n` (= pulleys = anchors) of the regular polygon frame",
                      "integer, 3 ≤ n ≤ 1000", [](double v) {
                        if (v < 3) return std::string("must be >= 3 (a planar robot needs at least 3 cables)");
                        if (v > kMaxCables) return "must be <= " + std::to_string(kMaxCables);
                        return std::string();
                      });
    // With explicit anchors, their count (checkRelations makes them agree).
    f.yaml = [](const Scenario& s) {
      return std::to_string(s.robot.anchors.empty() ? s.robot.cables : static_cast<int>(s.robot.anchors.size()));
    };
    t.push_back(f);
  }
  t.push_back(number("robot.side", CDDR_MEMBER(double, robot.side), "m", "side length `L_B` of the regular polygon frame",
                     "> 0", positive()));
  {
    Field f = declared("robot.anchors", Kind::Points, "m", "explicit anchor points `A_i`, one per cable",
                       "a list of ≥ 3 points forming a convex polygon, counter-clockwise; or `~`");
    f.min_items = 3;
    f.default_doc = "`~` (none: the regular polygon of `cables` and `side`)";
    f.points = CDDR_MEMBER(std::vector<Point>, robot.anchors);
    f.yaml = [](const Scenario& s) {
      if (!s.robot.anchors.empty()) return formatPoints(s.robot.anchors);
      std::string out = "~  # the regular polygon of `cables` and `side`";
      try {
        std::string list;
        for (const Point& p : anchorPositions(s.robot)) list += (list.empty() ? "" : ", ") + shortPoint(p);
        out += ": [" + list + "]";
      } catch (const ScenarioError&) {
      }
      return out;
    };
    t.push_back(f);
  }
  t.push_back(number("robot.mass", CDDR_MEMBER(double, robot.mass), "kg", "end-effector mass `m`", "> 0", positive()));
  t.push_back(point("robot.gravity", CDDR_MEMBER(Point, robot.gravity), "m/s²",
                    "gravitational acceleration in the plane (the paper: zero, a horizontal robot)", "a point"));
  t.push_back(point("robot.external_force", CDDR_MEMBER(Point, robot.external_force), "N",
                    "constant force of the environment on the end effector, F_ext = −F_R (the companion paper's "
                    "F_R; zero in this paper)",
                    "a point"));
  t.push_back(number("robot.pulley.radius", CDDR_MEMBER(double, robot.pulley.radius), "m", "pulley (drum) radius `r_i`",
                     "> 0", positive()));
  t.push_back(number("robot.pulley.inertia", CDDR_MEMBER(double, robot.pulley.inertia), "kg m²",
                     "pulley + motor rotor inertia `J_i`", "> 0", positive()));
  t.push_back(number("robot.pulley.damping", CDDR_MEMBER(double, robot.pulley.damping), "N m s",
                     "pulley viscous friction `c_i`", "≥ 0", nonNegative()));
  t.push_back(number("robot.pulley.coulomb", CDDR_MEMBER(double, robot.pulley.coulomb), "N m",
                     "pulley Coulomb friction level `τ_c`: τ_f = −τ_c tanh(β̇ / w_s)", "≥ 0", nonNegative()));
  t.push_back(number("robot.pulley.coulomb_speed", CDDR_MEMBER(double, robot.pulley.coulomb_speed), "rad/s",
                     "regularisation speed `w_s` of the Coulomb friction (below it the friction acts as a viscous "
                     "law of slope τ_c / w_s)",
                     "> 0", positive()));
  t.push_back(choice("robot.pulley.exit", pulleyExits(), CDDR_MEMBER(std::string, robot.pulley.exit),
                     "where each cable leaves its pulley. `tangent`: the anchors `A_i` are the drum centres, and a "
                     "cable's length is its free span from the tangent point plus the arc wrapped on the drum "
                     "(beyond the paper)"));
  {
    Field f = choice("robot.pulley.wrap", pulleyWraps(), CDDR_MEMBER(std::string, robot.pulley.wrap),
                     "`tangent` exits: the sense in which each cable runs round its drum, seen from +z, followed "
                     "from the drum onto the free span (it picks the side of the drum the cable leaves on)",
                     "`cw`, `ccw`: one for every pulley, or a list with one per anchor");
    f.texts = CDDR_MEMBER(std::vector<std::string>, robot.pulley.wraps);
    t.push_back(f);
  }
  t.push_back(choice("robot.cable.model", cableModels(), CDDR_MEMBER(std::string, robot.cable.model), "cable model"));
  t.push_back(number("robot.cable.stiffness_EA", CDDR_MEMBER(double, robot.cable.stiffness_EA), "N",
                     "axial stiffness `EA` (elastic cables); spring rate = EA / free length",
                     "> 0 (checked even for rigid cables)", positive()));
  t.push_back(number("robot.cable.damping", CDDR_MEMBER(double, robot.cable.damping), "N s/m",
                     "axial damping (elastic cables)", "≥ 0", nonNegative()));
  t.push_back(number("robot.platform.inertia", CDDR_MEMBER(double, robot.platform.inertia), "kg m²",
                     "the platform's rotational inertia `I_G` about its centre of mass (its mass is `robot.mass`)",
                     "≥ 0; > 0 with `attachments`", nonNegative()));
  {
    Field f = declared("robot.platform.attachments", Kind::Points, "m",
                       "a rigid platform (pose x, y, θ) in place of the point mass: the attachment point `b_i` of "
                       "each cable in the platform frame (origin at the centre of mass)",
                       "one point per anchor, each inside the anchors' polygon at q = 0; or `~`");
    f.min_items = 3;
    f.default_doc = "`~` (none: the paper's point mass)";
    f.points = CDDR_MEMBER(std::vector<Point>, robot.platform.attachments);
    t.push_back(f);
  }
  {
    Field f = point("robot.initial_position", CDDR_MEMBER(Point, robot.initial_position), "m",
                    "end-effector position `X(0)`", "a point strictly inside the anchors' polygon, or `~`", true);
    f.default_doc = "`~` (the trajectory's start)";
    f.yaml = [](const Scenario& s) {
      const Point& p = s.robot.initial_position;
      return std::isnan(p[0]) || std::isnan(p[1]) ? std::string("~  # the trajectory's start") : text::formatPoint(p);
    };
    t.push_back(f);
  }

  // ------------------------------------------------------------ trajectory
  t.push_back(choice("trajectory.type", trajectoryTypes(), CDDR_MEMBER(std::string, trajectory.type), "reference path"));
  t.push_back(point("trajectory.center", CDDR_MEMBER(Point, trajectory.center), "m", "circle centre, or the held point",
                    "a point strictly inside the anchors' polygon"));
  t.push_back(number("trajectory.radius", CDDR_MEMBER(double, trajectory.radius), "m", "circle radius",
                     "> 0, and the circle inside the polygon (below)", positive()));
  t.push_back(number("trajectory.period", CDDR_MEMBER(double, trajectory.period), "s",
                     "time for one revolution; the whole motion takes `period` × `revolutions`", "> 0", positive()));
  t.push_back(choice("trajectory.profile", circleProfiles(), CDDR_MEMBER(std::string, trajectory.profile),
                     "angle-versus-time profile"));
  t.push_back(number("trajectory.start_angle_deg", CDDR_MEMBER(double, trajectory.start_angle_deg), "deg",
                     "angle `φ(0)` of the start point on the circle", "any finite number"));
  t.push_back(number("trajectory.revolutions", CDDR_MEMBER(double, trajectory.revolutions), "",
                     "number of revolutions (the whole motion takes `period` × `revolutions`)",
                     "> 0 (need not be an integer)", positive()));
  {
    Field f = declared("trajectory.points", Kind::Points, "m", "the waypoints (`waypoints`) or the polyline's corners (`lines`)",
                       "a list of ≥ 2 points inside the anchors' polygon; `~` for the other types");
    f.min_items = 2;
    f.default_doc = "`~`";
    f.points = CDDR_MEMBER(std::vector<Point>, trajectory.points);
    t.push_back(f);
  }
  {
    Field f = declared("trajectory.times", Kind::Numbers, "s", "arrival time at each waypoint (`waypoints`)",
                       "one per point, strictly increasing, the first 0; or `~`: timed from `max_speed` and "
                       "`max_acceleration`");
    f.default_doc = "`~`";
    f.numbers = CDDR_MEMBER(std::vector<double>, trajectory.times);
    t.push_back(f);
  }
  t.push_back(choice("trajectory.interpolation", waypointInterpolations(),
                     CDDR_MEMBER(std::string, trajectory.interpolation), "how `waypoints` joins its points"));
  t.push_back(choice("trajectory.speed_profile", speedProfiles(), CDDR_MEMBER(std::string, trajectory.speed_profile),
                     "speed along each piece of `lines`, from rest to rest"));
  t.push_back(number("trajectory.max_speed", CDDR_MEMBER(double, trajectory.max_speed), "m/s",
                     "speed limit (`lines`; `waypoints` without `times`)", "> 0", positive()));
  t.push_back(number("trajectory.max_acceleration", CDDR_MEMBER(double, trajectory.max_acceleration), "m/s^2",
                     "acceleration limit (as `max_speed`)", "> 0", positive()));
  t.push_back(number("trajectory.max_jerk", CDDR_MEMBER(double, trajectory.max_jerk), "m/s^3",
                     "jerk limit (`lines` with `s_curve`)", "> 0", positive()));
  t.push_back(number("trajectory.blend_radius", CDDR_MEMBER(double, trajectory.blend_radius), "m",
                     "corner blend radius of `lines` (needs `trapezoidal`): the path does not stop at corners",
                     "≥ 0; 0 = stop at every corner", nonNegative()));
  t.push_back(point("trajectory.amplitude", CDDR_MEMBER(Point, trajectory.amplitude), "m",
                    "half-widths `[A_x, A_y]` of the Lissajous figure about `center`", "≥ 0 each, inside the polygon"));
  t.push_back(point("trajectory.frequency", CDDR_MEMBER(Point, trajectory.frequency), "Hz",
                    "frequencies `[f_x, f_y]` of the Lissajous figure", "> 0 each"));
  t.push_back(number("trajectory.phase_deg", CDDR_MEMBER(double, trajectory.phase_deg), "deg",
                     "phase of the x motion of the Lissajous figure", "any finite number"));
  t.push_back(number("trajectory.ramp", CDDR_MEMBER(double, trajectory.ramp), "s",
                     "smooth start and end of the Lissajous figure (its clock ramps up from rest and back down)", "≥ 0", nonNegative()));
  t.push_back(number("trajectory.duration", CDDR_MEMBER(double, trajectory.duration), "s",
                     "how long the Lissajous figure runs (then holds its end point)", "≥ 2 × `ramp`", positive()));
  {
    Field f = declared("trajectory.segments", Kind::Segments, "",
                       "the pieces of a `sequence`, each a map of the trajectory keys above (`type` and its own "
                       "keys; a `hold` lasts its `duration`)",
                       "a list of ≥ 1 maps, none of type `sequence`; each piece starts where the one before "
                       "ended, with its velocity (checked to 1e-9 m, 1e-9 m/s when the run is built); `~` for "
                       "the other types");
    f.default_doc = "`~`";
    f.segments = CDDR_MEMBER(std::vector<TrajectoryConfig>, trajectory.segments);
    t.push_back(f);
  }
  t.push_back(textField("trajectory.file", CDDR_MEMBER(std::string, trajectory.file),
                        "the path file of `file` (CSV rows t, x, y in s and m) or `gcode` (a G-code program, "
                        "placed with its origin at `center`)",
                        "`\"\"`", "a readable file, relative to the scenario file's folder; resolved to an "
                        "absolute path in the resolved scenario"));
  t.push_back(choice("trajectory.orientation.profile", orientationProfiles(),
                     CDDR_MEMBER(std::string, trajectory.orientation.profile),
                     "a platform's orientation reference θ_R(t) beside the path, of the whole trajectory (not "
                     "of a sequence's pieces)"));
  t.push_back(number("trajectory.orientation.theta0_deg", CDDR_MEMBER(double, trajectory.orientation.theta0_deg),
                     "deg", "θ_R at the start (platform)", "any finite number"));
  t.push_back(number("trajectory.orientation.amplitude_deg",
                     CDDR_MEMBER(double, trajectory.orientation.amplitude_deg), "deg",
                     "`follow_path`: the turn of θ_R over the whole path (θ_R = theta0 + amplitude s(t)/s_total, s "
                     "the arc length)",
                     "any finite number"));

  // ------------------------------------------------------------ controller
  t.push_back(choice("controller.law", controlLaws(), CDDR_MEMBER(std::string, controller.law), "control law"));
  t.push_back(gains("controller.kp", CDDR_MEMBER(double, controller.kp),
                     CDDR_MEMBER(std::vector<double>, controller.kp_axes),
                     "N/m (`force`), N m/m (`torque`); θ: N m/rad (× m under `torque`)",
                     "proportional gain `K_P`: one number for x and y, or one per axis `[kx, ky]` (point mass) or "
                     "`[kx, ky, kθ]` (a platform, which needs the list)"));
  t.push_back(gains("controller.kd", CDDR_MEMBER(double, controller.kd),
                     CDDR_MEMBER(std::vector<double>, controller.kd_axes),
                     "N s/m (`force`), N m s/m (`torque`); θ: N m s/rad (× m under `torque`)",
                     "derivative gain `K_D`, as `kp`"));
  t.push_back(boolean("controller.feedforward", CDDR_MEMBER(bool, controller.feedforward),
                      "include the `M_eq(X_R) Ẍ_R` term of eq. 14"));
  t.push_back(choice("controller.virtual_input", virtualInputs(), CDDR_MEMBER(std::string, controller.virtual_input),
                     "the space the PD term acts in: `force` = a Cartesian force on the end effector, `torque` = "
                     "motor torques (hence the gains' units)"));
  t.push_back(number("controller.rate_hz", CDDR_MEMBER(double, controller.rate_hz), "Hz",
                     "controller rate: `0` = continuous, else sample-and-hold at this rate", "≥ 0", nonNegative()));
  t.push_back(choice("controller.allocation", allocations(), CDDR_MEMBER(std::string, controller.allocation),
                     "how F_V becomes torques: `static` = the paper (S T = F_V, τ = r T); `dynamic` = T for the "
                     "commanded acceleration, τ = r T + J β̈_cmd + C β̇ − τ_f, with the torque limits as constraints "
                     "and the closest feasible acceleration when they bind"));
  t.push_back(infinite(number("controller.tau_min", CDDR_MEMBER(double, controller.tau_min), "N m",
                              "lowest motor torque, every motor (`static`: τ is clipped; `dynamic`: a constraint)",
                              "< `tau_max`; `-.inf` allowed")));
  t.push_back(infinite(number("controller.tau_max", CDDR_MEMBER(double, controller.tau_max), "N m",
                              "highest motor torque, every motor", "> `tau_min`; `.inf` allowed")));
  {
    Field f = integer("controller.encoder_counts", CDDR_MEMBER(int, controller.encoder_counts),
                      "encoder counts per pulley revolution; angles are rounded to the nearest count", "integer ≥ 0",
                      nonNegative(" (0 = ideal encoder)"));
    f.default_note = "(ideal)";
    t.push_back(f);
  }
  t.push_back(number("controller.encoder_noise", CDDR_MEMBER(double, controller.encoder_noise), "rad",
                     "standard deviation of Gaussian noise on each measured angle (before rounding)", "≥ 0, finite",
                     nonNegative()));
  t.push_back(integer("controller.noise_seed", CDDR_MEMBER(int, controller.noise_seed),
                      "seed of the noise; the same seed gives the same run", "integer ≥ 0", nonNegative()));
  t.push_back(choice("controller.rate_measurement", rateMeasurements(),
                     CDDR_MEMBER(std::string, controller.rate_measurement),
                     "pulley rates fed back: `exact` (an ideal tachometer, the paper) or `differenced` (backward "
                     "difference of successive encoder readings)"));
  {
    Field f = boolean("controller.gravity_compensation", CDDR_MEMBER(bool, controller.gravity_compensation),
                      "add `−m g − F_ext` (`robot.gravity`, `robot.external_force`) to the cable wrench the "
                      "allocator must produce, so the cables hold the constant load and the PD term is left with "
                      "the tracking");
    f.default_doc = "`true` if `robot.gravity` or `robot.external_force` is non-zero, else `false` (a note says so "
                    "when it is `true` by default)";
    f.resolve_absent = gravityCompensationDefault;
    t.push_back(f);
  }

  // ------------------------------------------------------------- allocator
  t.push_back(choice("allocator.method", allocatorMethods(), CDDR_MEMBER(std::string, allocator.method),
                     "tension distribution (allocation) algorithm"));
  t.push_back(number("allocator.min_tension", CDDR_MEMBER(double, allocator.min_tension), "N",
                     "lower tension bound (cables must stay taut)", "≥ 0, finite", nonNegative()));
  t.push_back(infinite(number("allocator.max_tension", CDDR_MEMBER(double, allocator.max_tension), "N",
                              "upper tension bound", "> `min_tension`; `.inf` allowed"),
                       "(unbounded)"));
  t.push_back(boolean("allocator.ipopt_seed_from_exact", CDDR_MEMBER(bool, allocator.ipopt_seed_from_exact),
                      "`ipopt` only: start Ipopt at the exact solver's optimum (nudged inside the bounds); Ipopt "
                      "then verifies it and iterates on if it is not optimal. `false` = an independent cold start "
                      "(~60x slower, see the README's benchmarks)"));
  t.push_back(boolean("allocator.anchor_per_step", CDDR_MEMBER(bool, allocator.anchor_per_step),
                      "`ipopt`, static allocation, continuous control, either plant: one full Ipopt "
                      "allocation at the start of each integrator step; the step's other evaluations reuse its "
                      "active set (which cables sit at a bound) where that passes the exact optimality test, "
                      "else solve in full. Same tensions to Ipopt's tolerance, most of its solves saved. No "
                      "effect elsewhere. `false` = a full allocation at every evaluation"));

  // ------------------------------------------------------------ simulation
  t.push_back(choice("simulation.model", plantModels(), CDDR_MEMBER(std::string, simulation.model), "plant"));
  t.push_back(choice("simulation.integrator", integrators(), CDDR_MEMBER(std::string, simulation.integrator),
                     "the Simbody plant's integrator (the reduced plant has its own Dormand-Prince 5(4))"));
  t.push_back(number("simulation.duration", CDDR_MEMBER(double, simulation.duration), "s", "simulated time", "> 0",
                     positive()));
  {
    Field f = number("simulation.accuracy", CDDR_MEMBER(double, simulation.accuracy), "",
                     "integrator relative accuracy", "in (0, 1e-2]", leftOpen(0, kMaxAccuracy, "(0, 1e-2]"));
    f.default_doc = "`1.0e-6`; `1.0e-7` with `robot.cable.model: elastic` (a note says so)";
    f.resolve_absent = accuracyDefault;
    t.push_back(f);
  }
  t.push_back(boolean("simulation.stop_outside", CDDR_MEMBER(bool, simulation.stop_outside),
                      "end the run when the end effector leaves the anchors' polygon (where the cables can no "
                      "longer hold it); the run then counts as failed part-way, with `failure_kind` "
                      "`left_workspace` in the summary. `false`: the run goes on outside"));

  // ---------------------------------------------------------------- output
  t.push_back(number("output.sample_hz", CDDR_MEMBER(double, output.sample_hz), "Hz",
                     "rows per second of `timeseries.csv`: a row at every t = k / `sample_hz` from 0 up to "
                     "`duration`, and one at t = `duration`",
                     "≥ 1 / `simulation.duration` (at least 2 rows on the grid)", positive()));
  t.push_back(boolean("output.video.enabled", CDDR_MEMBER(bool, output.video.enabled), "write `video.mp4` (H.264)"));
  t.push_back(number("output.video.fps", CDDR_MEMBER(double, output.video.fps), "Hz",
                     "video frames per second of simulated time", "(0, 240]", leftOpen(0, 240, "(0, 240]")));
  t.push_back(integer("output.video.width", CDDR_MEMBER(int, output.video.width), "video width", "even, 64..3840",
                      evenPixels(64, 3840), "px"));
  t.push_back(integer("output.video.height", CDDR_MEMBER(int, output.video.height), "video height", "even, 64..2160",
                      evenPixels(64, 2160), "px"));
  return t;
}

#undef CDDR_MEMBER

}  // namespace

const std::vector<Field>& fields() {
  static const std::vector<Field> t = table();
  return t;
}

const Field* find(const std::string& path) {
  static const std::map<std::string, const Field*> index = [] {
    std::map<std::string, const Field*> m;
    for (const Field& f : fields()) m[f.path] = &f;
    return m;
  }();
  const auto it = index.find(path);
  return it == index.end() ? nullptr : it->second;
}

std::string yamlValue(const Field& f, const Scenario& scenario) {
  if (f.yaml) return f.yaml(scenario);
  Scenario& s = const_cast<Scenario&>(scenario);  // the member accessors only read here
  switch (f.kind) {
    case Kind::Text: return text::quoted(f.text(s));
    case Kind::Choice: {
      if (!f.texts || f.texts(s).empty())
        return text::isPlainWord(f.text(s)) ? f.text(s) : text::quoted(f.text(s));
      std::string out;  // names of a choice table are plain words
      for (const std::string& name : f.texts(s)) out += (out.empty() ? "" : ", ") + name;
      return "[" + out + "]";
    }
    case Kind::Number: return formatNumber(f.number(s));
    case Kind::Integer: return std::to_string(f.integer(s));
    case Kind::Bool: return f.boolean(s) ? "true" : "false";
    case Kind::Point:
    case Kind::OptionalPoint: {
      const Point& p = f.point(s);
      return std::isnan(p[0]) || std::isnan(p[1]) ? std::string("~") : text::formatPoint(p);
    }
    case Kind::Points: return f.points(s).empty() ? std::string("~") : formatPoints(f.points(s));
    case Kind::Segments: {
      if (f.segments(s).empty()) return "~";
      // A flow list of flow maps: each piece with every trajectory key.
      std::string out;
      for (const TrajectoryConfig& piece : f.segments(s)) {
        Scenario one;
        one.trajectory = piece;
        std::string map;
        for (const Field& g : fields()) {
          if (g.path.rfind("trajectory.", 0) != 0 || g.kind == Kind::Segments) continue;
          if (g.path.rfind("trajectory.orientation.", 0) == 0) continue;  // of the whole trajectory
          map += (map.empty() ? "" : ", ") + g.path.substr(11) + ": " + yamlValue(g, one);
        }
        out += (out.empty() ? "" : ",\n    ") + ("{" + map + "}");
      }
      return "[" + out + "]";
    }
    case Kind::Gains:
      if (f.numbers(s).empty()) return formatNumber(f.number(s));
      [[fallthrough]];
    case Kind::Numbers: {
      if (f.numbers(s).empty()) return "~";
      std::string out;
      for (double v : f.numbers(s)) out += (out.empty() ? "" : ", ") + formatNumber(v);
      return "[" + out + "]";
    }
  }
  return "";
}

std::vector<std::string> referenceSections() {
  std::vector<std::string> sections;
  for (const Field& f : fields()) {
    const std::size_t dot = f.path.find('.');
    const std::string section = dot == std::string::npos ? "" : f.path.substr(0, dot);
    if (std::find(sections.begin(), sections.end(), section) == sections.end()) sections.push_back(section);
  }
  return sections;
}

std::string referenceTable(const std::string& section) {
  const Scenario defaults;
  std::string out = "| key | meaning | unit | default | allowed |\n|---|---|---|---|---|\n";
  for (const Field& f : fields()) {
    const std::size_t dot = f.path.find('.');
    if ((dot == std::string::npos ? "" : f.path.substr(0, dot)) != section) continue;
    std::string def = f.default_doc.empty() ? "`" + yamlValue(f, defaults) + "`" : f.default_doc;
    if (!f.default_note.empty()) def += " " + f.default_note;
    std::string allowed = f.allowed;
    if (allowed.empty())
      for (size_t i = 0; i < f.choices.size(); ++i)
        allowed += (i ? ", `" : "`") + f.choices[i] + "`" +
                   (f.choice_docs[i].empty() ? "" : " (" + f.choice_docs[i] + ")");
    out += "| `" + f.path + "` | " + f.meaning + " | " + (f.unit.empty() ? "—" : f.unit) + " | " + def + " | " +
           allowed + " |\n";
  }
  return out;
}

std::string withReferenceTables(const std::string& readme) {
  const std::string open = "<!-- keys: ", close = "<!-- /keys -->";
  std::string out;
  std::vector<std::string> seen;
  std::size_t at = 0;
  while (true) {
    const std::size_t begin = readme.find(open, at);
    if (begin == std::string::npos) break;
    const std::size_t nameEnd = readme.find(" -->", begin);
    const std::size_t end = readme.find(close, begin);
    if (nameEnd == std::string::npos || end == std::string::npos)
      throw std::runtime_error("a `" + open + "...` block is not closed by `" + close + "`");
    const std::string name = readme.substr(begin + open.size(), nameEnd - begin - open.size());
    const std::string section = name == "top" ? "" : name;
    const auto sections = referenceSections();
    if (std::find(sections.begin(), sections.end(), section) == sections.end())
      throw std::runtime_error("`" + open + name + " -->` names no section of the scenario");
    seen.push_back(section);
    out += readme.substr(at, nameEnd + 4 - at) + "\n" + referenceTable(section);
    at = end;
  }
  out += readme.substr(at);
  for (const std::string& section : referenceSections())
    if (std::find(seen.begin(), seen.end(), section) == seen.end())
      throw std::runtime_error("no `" + open + (section.empty() ? "top" : section) + " -->` block for its keys");
  return out;
}

}  // namespace cddr::scenario::schema
