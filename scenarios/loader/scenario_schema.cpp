// The table of scenario_schema.hpp: every key of a scenario, once.
//
// Longer than 600 lines: it declares every key (75, about eight lines
// each, with its binding, unit, meaning and check) in one table, which the
// reader, toYaml and the key reference of scenarios/README.md walk in order;
// split by section it would no longer be one declaration.
#include "scenario_schema.hpp"

#include "scenario_text.hpp"

#include <algorithm>
#include <cstdint>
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
/// 0 < v <= hi, said as "must be > 0" or "must be <= hi" (the bound
/// keeps what follows from the value finite).
std::function<std::string(double)> positiveAtMost(double hi, const std::string& shown) {
  return [=](double v) {
    return !(v > 0) ? std::string("must be > 0") : v <= hi ? std::string() : "must be <= " + shown;
  };
}
/// |v| <= limit (an angle of a few turns: beyond, the pose arithmetic
/// loses its digits).
std::function<std::string(double)> within(double limit, const std::string& shown) {
  return [=](double v) { return std::abs(v) <= limit ? std::string() : "must be within " + shown; };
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

// ---- bindings: a member of the library's structs, read and written as
// the file has it. `at` is the member (CDDR_AT below); several members: the
// key serves several parameter sets, and sets each of them.
template <class T>
using Member = T& (*)(Scenario&);

template <class T, class... More>
Binding<T> member(Member<T> first, More... more) {
  Binding<T> b;
  b.get = [first](const Scenario& s) { return first(const_cast<Scenario&>(s)); };
  b.set = [first, more...](Scenario& s, const T& v) {
    first(s) = v;
    ((more(s) = v), ...);
  };
  return b;
}

/// An angle the file gives in degrees, held in radians.
template <class... More>
Binding<double> degrees(Member<double> first, More... more) {
  Binding<double> b;
  b.get = [first](const Scenario& s) { return text::degreesFromRadians(first(const_cast<Scenario&>(s))); };
  b.set = [first, more...](Scenario& s, const double& deg) {
    first(s) = text::radiansFromDegrees(deg);
    ((more(s) = first(s)), ...);
  };
  return b;
}

/// An integer member of any integral type, read and written as long long.
template <class I>
Binding<long long> integral(Member<I> at) {
  Binding<long long> b;
  b.get = [at](const Scenario& s) { return static_cast<long long>(at(const_cast<Scenario&>(s))); };
  b.set = [at](Scenario& s, const long long& v) { at(s) = static_cast<I>(v); };
  return b;
}

template <class E, class... More>
Field choice(const std::string& path, const Choices<E>& table, const std::string& meaning, Member<E> first,
             More... more) {
  Field f = declared(path, Kind::Choice, "", meaning, "");
  for (const Choice<E>& c : table) {
    f.choices.push_back(c.name);
    f.choice_docs.push_back(c.doc);
  }
  f.text.get = [&table, path, first](const Scenario& s) {
    return choiceName(table, path, first(const_cast<Scenario&>(s)));
  };
  f.text.set = [&table, path, first, more...](Scenario& s, const std::string& name) {
    first(s) = choiceValue(table, path, name);
    ((more(s) = first(s)), ...);
  };
  return f;
}

Field number(const std::string& path, Binding<double> at, const std::string& unit, const std::string& meaning,
             const std::string& allowed, std::function<std::string(double)> check = {}) {
  Field f = declared(path, Kind::Number, unit, meaning, allowed);
  f.check = std::move(check);
  f.number = std::move(at);
  return f;
}

Field infinite(Field f, const std::string& note = "") {
  f.allow_infinity = true;
  f.default_note = note;
  return f;
}

Field integer(const std::string& path, Binding<long long> at, const std::string& meaning, const std::string& allowed,
              std::function<std::string(double)> check, const std::string& unit = "") {
  Field f = declared(path, Kind::Integer, unit, meaning, allowed);
  f.check = std::move(check);
  f.integer = std::move(at);
  return f;
}

/// One number, or a list of numbers (one per pose axis), each >= 0.
Field gains(const std::string& path, Member<double> scalar, Member<std::vector<double>> axes, const std::string& unit,
            const std::string& meaning) {
  Field f = declared(path, Kind::Gains, unit, meaning, "≥ 0 (each)");
  f.check = nonNegative();
  f.number = member(scalar);
  f.numbers = member(axes);
  return f;
}

Field boolean(const std::string& path, Binding<bool> at, const std::string& meaning) {
  Field f = declared(path, Kind::Bool, "", meaning, "`true`, `false`");
  f.boolean = std::move(at);
  return f;
}

Field point(const std::string& path, Binding<Vec2> at, const std::string& unit, const std::string& meaning,
            const std::string& allowed, bool optional = false) {
  Field f = declared(path, optional ? Kind::OptionalPoint : Kind::Point, unit, meaning, allowed);
  f.point = std::move(at);
  return f;
}

Field points(const std::string& path, Binding<std::vector<Vec2>> at, const std::string& unit,
             const std::string& meaning, const std::string& allowed, int min_items) {
  Field f = declared(path, Kind::Points, unit, meaning, allowed);
  f.min_items = min_items;
  f.points = std::move(at);
  return f;
}

Field textField(const std::string& path, Binding<std::string> at, const std::string& meaning,
                const std::string& default_doc, const std::string& allowed) {
  Field f = declared(path, Kind::Text, "", meaning, allowed);
  f.default_doc = default_doc;
  f.text = std::move(at);
  return f;
}

#define CDDR_AT(T, expr) +[](Scenario& s) -> T& { return s.expr; }

namespace k = keys;

// controller.gravity_compensation when the key is absent: on when there is a
// constant load (robot.gravity or robot.external_force non-zero), with a note
// saying so; off, the paper's controller leaves the load to the PD term,
// which holds it only with a steady tracking error.
std::optional<std::string> gravityCompensationDefault(Scenario& s) {
  const auto nonZero = [](const Vec2& p) { return p[0] != 0.0 || p[1] != 0.0; };
  std::vector<std::string> set;
  if (nonZero(s.robot.gravity_mps2)) set.push_back(k::robot::gravity + " is " + shortPoint(s.robot.gravity_mps2));
  if (nonZero(s.robot.external_force_N))
    set.push_back(k::robot::external_force + " is " + shortPoint(s.robot.external_force_N));
  s.controller.gravity_compensation = !set.empty();
  if (set.empty()) return std::nullopt;
  return k::controller::gravity_compensation + ": true by default because " +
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
  if (s.plant.simbody.cable.model != CableModel::Elastic) return std::nullopt;
  s.simulation.accuracy = kElasticAccuracy;
  return k::simulation::accuracy +
         ": 1e-7 by default for elastic cables (1e-6, the rigid cables' default, leaves "
         "their stiff tensions ~0.5 N off)";
}

std::vector<Field> table() {
  std::vector<Field> t;
  // ------------------------------------------------------------- top level
  t.push_back(textField(k::name, member(CDDR_AT(std::string, name)),
                        "name of the run (for the report) and of its output folder `out/<name>`",
                        "the file's stem (`fig5.yaml` → `fig5`)",
                        "one folder name: not empty, not `.` or `..`, no `/` or `\\`, not starting with `-`, no "
                        "control characters, UTF-8, at most 245 bytes; the file's stem is checked the same way "
                        "when there is no `name`"));
  t.push_back(textField(k::description, member(CDDR_AT(std::string, description)), "free text for the report", "`\"\"`",
                        "a string (block scalars `\\|` welcome)"));

  // ----------------------------------------------------------------- robot
  {
    Field f = integer(k::robot::cables, integral(CDDR_AT(int, frame.cables)),
                      "number of cables `n` (= pulleys = anchors) of the regular polygon frame",
                      "integer, 3 ≤ n ≤ 1000", [](double v) {
                        if (v < 3) return std::string("must be >= 3 (a planar robot needs at least 3 cables)");
                        if (v > kMaxCables) return "must be <= " + std::to_string(kMaxCables);
                        return std::string();
                      });
    // With explicit anchors, their count (the relation checks make them agree).
    f.yaml = [](const Scenario& s) {
      return std::to_string(s.frame.anchors_m.empty() ? s.frame.cables : static_cast<int>(s.frame.anchors_m.size()));
    };
    t.push_back(f);
  }
  t.push_back(number(k::robot::side, member(CDDR_AT(double, frame.side_m)), "m",
                     "side length `L_B` of the regular polygon frame", "> 0", positive()));
  {
    Field f = points(k::robot::anchors, member(CDDR_AT(std::vector<Vec2>, frame.anchors_m)), "m",
                     "explicit anchor points `A_i`, one per cable",
                     "a list of ≥ 3 points forming a convex polygon, counter-clockwise; or `~`", 3);
    f.default_doc = "`~` (none: the regular polygon of `cables` and `side`)";
    f.yaml = [](const Scenario& s) {
      if (!s.frame.anchors_m.empty()) return formatPoints(s.frame.anchors_m);
      std::string out = "~  # the regular polygon of `cables` and `side`";
      try {
        std::string list;
        for (const Vec2& p : regularPolygonAnchors(s.frame.cables, s.frame.side_m))
          list += (list.empty() ? "" : ", ") + shortPoint(p);
        out += ": [" + list + "]";
      } catch (const std::invalid_argument&) {
      }
      return out;
    };
    t.push_back(f);
  }
  t.push_back(number(k::robot::mass, member(CDDR_AT(double, robot.mass_kg)), "kg", "end-effector mass `m`", "> 0",
                     positive()));
  t.push_back(point(k::robot::gravity, member(CDDR_AT(Vec2, robot.gravity_mps2)), "m/s²",
                    "gravitational acceleration in the plane (the paper: zero, a horizontal robot)", "a point"));
  t.push_back(point(k::robot::external_force, member(CDDR_AT(Vec2, robot.external_force_N)), "N",
                    "constant force of the environment on the end effector, F_ext = −F_R (the companion paper's "
                    "F_R; zero in this paper)",
                    "a point"));
  t.push_back(number(k::robot::pulley::radius, member(CDDR_AT(double, pulley.radius_m)), "m",
                     "pulley (drum) radius `r_i`", "> 0", positive()));
  t.push_back(number(k::robot::pulley::inertia, member(CDDR_AT(double, pulley.inertia_kgm2)), "kg m²",
                     "pulley + motor rotor inertia `J_i`", "> 0", positive()));
  t.push_back(number(k::robot::pulley::damping, member(CDDR_AT(double, pulley.damping_Nms)), "N m s",
                     "pulley viscous friction `c_i`", "≥ 0", nonNegative()));
  t.push_back(number(k::robot::pulley::coulomb, member(CDDR_AT(double, pulley.coulomb_Nm)), "N m",
                     "pulley Coulomb friction level `τ_c`: τ_f = −τ_c tanh(β̇ / w_s)", "≥ 0", nonNegative()));
  t.push_back(number(k::robot::pulley::coulomb_speed, member(CDDR_AT(double, pulley.coulomb_speed_radps)), "rad/s",
                     "regularisation speed `w_s` of the Coulomb friction (below it the friction acts as a viscous "
                     "law of slope τ_c / w_s)",
                     "> 0", positive()));
  t.push_back(choice(k::robot::pulley::exit, pulleyExits(),
                     "where each cable leaves its pulley. `tangent`: the anchors `A_i` are the drum centres, and a "
                     "cable's length is its free span from the tangent point plus the arc wrapped on the drum "
                     "(beyond the paper)",
                     CDDR_AT(Exit, pulley.exit)));
  {
    Field f = choice(k::robot::pulley::wrap, pulleyWraps(),
                     "`tangent` exits: the sense in which each cable runs round its drum, seen from +z, followed "
                     "from the drum onto the free span (it picks the side of the drum the cable leaves on)",
                     CDDR_AT(Wrap, pulley.wrap));
    f.allowed = "`cw`, `ccw`: one for every pulley, or a list with one per anchor";
    f.texts.get = [](const Scenario& s) {
      std::vector<std::string> names;
      for (Wrap w : s.wraps) names.push_back(choiceName(pulleyWraps(), k::robot::pulley::wrap, w));
      return names;
    };
    f.texts.set = [](Scenario& s, const std::vector<std::string>& names) {
      s.wraps.clear();
      for (const std::string& n : names) s.wraps.push_back(choiceValue(pulleyWraps(), k::robot::pulley::wrap, n));
    };
    t.push_back(f);
  }
  t.push_back(choice(k::robot::cable::model, cableModels(), "cable model", CDDR_AT(CableModel, plant.simbody.cable.model)));
  t.push_back(number(k::robot::cable::stiffness_EA, member(CDDR_AT(double, plant.simbody.cable.stiffness_EA_N)), "N",
                     "axial stiffness `EA` (elastic cables); spring rate = EA / free length",
                     "> 0 (checked even for rigid cables)", positive()));
  t.push_back(number(k::robot::cable::damping, member(CDDR_AT(double, plant.simbody.cable.damping_Nspm)), "N s/m",
                     "axial damping (elastic cables)", "≥ 0", nonNegative()));
  t.push_back(number(k::robot::platform::inertia, member(CDDR_AT(double, platform.inertia_kgm2)), "kg m²",
                     "the platform's rotational inertia `I_G` about its centre of mass (its mass is `" + k::robot::mass + "`)",
                     "≥ 0; > 0 with `attachments`", nonNegative()));
  {
    Field f = points(k::robot::platform::attachments, member(CDDR_AT(std::vector<Vec2>, platform.attachments_m)), "m",
                     "a rigid platform (pose x, y, θ) in place of the point mass: the attachment point `b_i` of "
                     "each cable in the platform frame (origin at the centre of mass)",
                     "one point per anchor, each inside the anchors' polygon at q = 0; or `~`", 3);
    f.default_doc = "`~` (none: the paper's point mass)";
    t.push_back(f);
  }
  {
    Field f = point(k::robot::initial_position, member(CDDR_AT(Vec2, simulation.initial_position_m)), "m",
                    "end-effector position `X(0)`", "a point strictly inside the anchors' polygon, or `~`", true);
    f.default_doc = "`~` (the trajectory's start)";
    f.yaml = [](const Scenario& s) {
      const Vec2& p = s.simulation.initial_position_m;
      return std::isnan(p[0]) || std::isnan(p[1]) ? std::string("~  # the trajectory's start") : text::formatPoint(p);
    };
    t.push_back(f);
  }

  // ------------------------------------------------------------ trajectory
  t.push_back(choice(k::trajectory::type, trajectoryTypes(), "reference path", CDDR_AT(TrajectoryType, trajectory.type)));
  t.push_back(point(k::trajectory::center,
                    member(CDDR_AT(Vec2, trajectory.circle.center_m), CDDR_AT(Vec2, trajectory.hold.point_m),
                         CDDR_AT(Vec2, trajectory.lissajous.center_m), CDDR_AT(Vec2, trajectory.gcode_origin_m)),
                    "m", "circle centre, or the held point", "a point strictly inside the anchors' polygon"));
  t.push_back(number(k::trajectory::radius, member(CDDR_AT(double, trajectory.circle.radius_m)), "m", "circle radius",
                     "> 0, and the circle inside the polygon (below)", positive()));
  t.push_back(number(k::trajectory::period, member(CDDR_AT(double, trajectory.circle.period_s)), "s",
                     "time for one revolution; the whole motion takes `period` × `revolutions`", "> 0", positive()));
  t.push_back(choice(k::trajectory::profile, circleProfiles(), "angle-versus-time profile",
                     CDDR_AT(CircleProfile, trajectory.circle.profile)));
  t.push_back(number(k::trajectory::start_angle_deg, degrees(CDDR_AT(double, trajectory.circle.start_angle_rad)), "deg",
                     "angle `φ(0)` of the start point on the circle", "any finite number"));
  t.push_back(number(k::trajectory::revolutions, member(CDDR_AT(double, trajectory.circle.revolutions)), "",
                     "number of revolutions (the whole motion takes `period` × `revolutions`)",
                     "> 0 (need not be an integer)", positive()));
  {
    Field f = points(k::trajectory::points,
                     member(CDDR_AT(std::vector<Vec2>, trajectory.waypoints.points_m),
                          CDDR_AT(std::vector<Vec2>, trajectory.lines.points_m)),
                     "m", "the waypoints (`waypoints`) or the polyline's corners (`lines`)",
                     "a list of ≥ 2 points inside the anchors' polygon; `~` for the other types", 2);
    f.default_doc = "`~`";
    t.push_back(f);
  }
  {
    Field f = declared(k::trajectory::times, Kind::Numbers, "s", "arrival time at each waypoint (`waypoints`)",
                       "one per point, strictly increasing by at least 1e-6 s, the first 0, at most 1e7; or `~`: "
                       "timed from `max_speed` and `max_acceleration`");
    f.default_doc = "`~`";
    f.numbers = member(CDDR_AT(std::vector<double>, trajectory.waypoints.times_s));
    t.push_back(f);
  }
  t.push_back(choice(k::trajectory::interpolation, waypointInterpolations(), "how `waypoints` joins its points",
                     CDDR_AT(WaypointInterpolation, trajectory.waypoints.interpolation)));
  t.push_back(choice(k::trajectory::speed_profile, speedProfiles(), "speed along each piece of `lines`, from rest to rest",
                     CDDR_AT(SpeedProfile, trajectory.lines.profile), CDDR_AT(SpeedProfile, trajectory.gcode.profile)));
  t.push_back(number(k::trajectory::max_speed,
                     member(CDDR_AT(double, trajectory.lines.limits.max_speed_mps),
                          CDDR_AT(double, trajectory.waypoints.max_speed_mps),
                          CDDR_AT(double, trajectory.gcode.limits.max_speed_mps)),
                     "m/s", "speed limit (`lines`; `waypoints` without `times`)", "> 0, ≤ 1e3", positiveAtMost(kMaxSpeed, "1e3")));
  t.push_back(number(k::trajectory::max_acceleration,
                     member(CDDR_AT(double, trajectory.lines.limits.max_acceleration_mps2),
                          CDDR_AT(double, trajectory.waypoints.max_acceleration_mps2),
                          CDDR_AT(double, trajectory.gcode.limits.max_acceleration_mps2)),
                     "m/s^2", "acceleration limit (as `max_speed`)", "> 0, ≤ 1e6", positiveAtMost(kMaxAcceleration, "1e6")));
  t.push_back(number(k::trajectory::max_jerk,
                     member(CDDR_AT(double, trajectory.lines.limits.max_jerk_mps3),
                          CDDR_AT(double, trajectory.gcode.limits.max_jerk_mps3)),
                     "m/s^3", "jerk limit (`lines` with `s_curve`)", "> 0, ≤ 1e9", positiveAtMost(kMaxJerk, "1e9")));
  t.push_back(number(k::trajectory::blend_radius, member(CDDR_AT(double, trajectory.lines.blend_radius_m)), "m",
                     "corner blend radius of `lines` (needs `trapezoidal`): the path does not stop at corners",
                     "≥ 0; 0 = stop at every corner", nonNegative()));
  t.push_back(point(k::trajectory::amplitude, member(CDDR_AT(Vec2, trajectory.lissajous.amplitude_m)), "m",
                    "half-widths `[A_x, A_y]` of the Lissajous figure about `center`", "≥ 0 each, inside the polygon"));
  t.push_back(point(k::trajectory::frequency, member(CDDR_AT(Vec2, trajectory.lissajous.frequency_hz)), "Hz",
                    "frequencies `[f_x, f_y]` of the Lissajous figure", "> 0 each"));
  t.push_back(number(k::trajectory::phase_deg, degrees(CDDR_AT(double, trajectory.lissajous.phase_rad)), "deg",
                     "phase of the x motion of the Lissajous figure", "any finite number"));
  t.push_back(number(k::trajectory::ramp, member(CDDR_AT(double, trajectory.lissajous.ramp_s)), "s",
                     "smooth start and end of the Lissajous figure (its clock ramps up from rest and back down)", "≥ 0",
                     nonNegative()));
  t.push_back(number(k::trajectory::duration,
                     member(CDDR_AT(double, trajectory.lissajous.duration_s), CDDR_AT(double, trajectory.hold.duration_s)),
                     "s", "how long the Lissajous figure runs (then holds its end point), or a hold in a sequence",
                     "≥ 2 × `ramp`", positive()));
  {
    Field f = declared(k::trajectory::segments, Kind::Segments, "",
                       "the pieces of a `sequence`, each a map of the trajectory keys above (`type` and its own "
                       "keys; a `hold` lasts its `duration`)",
                       "a list of ≥ 1 maps, none of type `sequence`; each piece starts where the one before "
                       "ended, with its velocity (checked when the scenario is loaded, to 1e-9 m and 1e-9 m/s, "
                       "at the join and just beside it on each side); `~` for the other types");
    f.default_doc = "`~`";
    f.segments = member(CDDR_AT(std::vector<TrajectorySpec>, trajectory.pieces));
    t.push_back(f);
  }
  t.push_back(textField(k::trajectory::file, member(CDDR_AT(std::string, trajectory.source_file)),
                        "the path file of `file` (CSV rows t, x, y in s and m) or `gcode` (a G-code program, "
                        "placed with its origin at `center`)",
                        "`\"\"`", "a readable file, relative to the scenario file's folder; resolved to an "
                        "absolute path in the resolved scenario"));
  t.push_back(choice(k::trajectory::orientation::profile, orientationProfiles(),
                     "a platform's orientation reference θ_R(t) beside the path, of the whole trajectory (not "
                     "of a sequence's pieces)",
                     CDDR_AT(OrientationProfile, trajectory.orientation.profile)));
  t.push_back(number(k::trajectory::orientation::theta0_deg, degrees(CDDR_AT(double, trajectory.orientation.theta0_rad)),
                     "deg", "θ_R at the start (platform)", "within ±3600 (ten turns)", within(3600, "±3600")));
  t.push_back(number(k::trajectory::orientation::amplitude_deg,
                     degrees(CDDR_AT(double, trajectory.orientation.amplitude_rad)), "deg",
                     "`follow_path`: the turn of θ_R over the whole path (θ_R = theta0 + amplitude s(t)/s_total, s "
                     "the arc length)",
                     "within ±3600 (ten turns)", within(3600, "±3600")));

  // ------------------------------------------------------------ controller
  t.push_back(choice(k::controller::law, controlLaws(), "control law", CDDR_AT(ControlLaw, controller.law)));
  t.push_back(gains(k::controller::kp, CDDR_AT(double, controller.kp), CDDR_AT(std::vector<double>, controller.kp_axes),
                    "N/m (`force`), N m/m (`torque`); θ: N m/rad (× m under `torque`)",
                    "proportional gain `K_P`: one number for x and y, or one per axis `[kx, ky]` (point mass) or "
                    "`[kx, ky, kθ]` (a platform, which needs the list)"));
  t.push_back(gains(k::controller::kd, CDDR_AT(double, controller.kd), CDDR_AT(std::vector<double>, controller.kd_axes),
                    "N s/m (`force`), N m s/m (`torque`); θ: N m s/rad (× m under `torque`)",
                    "derivative gain `K_D`, as `kp`"));
  t.push_back(boolean(k::controller::feedforward, member(CDDR_AT(bool, controller.feedforward)),
                      "include the `M_eq(X_R) Ẍ_R` term of eq. 14"));
  t.push_back(choice(k::controller::virtual_input, virtualInputs(),
                     "the space the PD term acts in: `force` = a Cartesian force on the end effector, `torque` = "
                     "motor torques (hence the gains' units)",
                     CDDR_AT(VirtualInput, controller.virtual_input)));
  t.push_back(number(k::controller::rate_hz, member(CDDR_AT(double, controller.rate_hz)), "Hz",
                     "controller rate: `0` = continuous, else sample-and-hold at this rate", "≥ 0", nonNegative()));
  t.push_back(choice(k::controller::allocation, allocations(),
                     "how F_V becomes torques: `static` = the paper (S T = F_V, τ = r T); `dynamic` = T for the "
                     "commanded acceleration, τ = r T + J β̈_cmd + C β̇ − τ_f, with the torque limits as constraints "
                     "and the closest feasible acceleration when they bind",
                     CDDR_AT(Allocation, controller.allocation)));
  t.push_back(infinite(number(k::controller::tau_min, member(CDDR_AT(double, controller.tau_min_Nm)), "N m",
                              "lowest motor torque, every motor (`static`: τ is clipped; `dynamic`: a constraint)",
                              "< `tau_max`; `-.inf` allowed")));
  t.push_back(infinite(number(k::controller::tau_max, member(CDDR_AT(double, controller.tau_max_Nm)), "N m",
                              "highest motor torque, every motor", "> `tau_min`; `.inf` allowed")));
  {
    Field f = integer(k::controller::encoder_counts, integral(CDDR_AT(long, controller.encoder_counts_per_rev)),
                      "encoder counts per pulley revolution; angles are rounded to the nearest count", "integer ≥ 0",
                      nonNegative(" (0 = ideal encoder)"));
    f.default_note = "(ideal)";
    t.push_back(f);
  }
  t.push_back(number(k::controller::encoder_noise, member(CDDR_AT(double, controller.encoder_noise_rad)), "rad",
                     "standard deviation of Gaussian noise on each measured angle (before rounding)", "≥ 0, finite",
                     nonNegative()));
  t.push_back(integer(k::controller::noise_seed, integral(CDDR_AT(std::uint64_t, controller.noise_seed)),
                      "seed of the noise; the same seed gives the same run", "integer ≥ 0", nonNegative()));
  t.push_back(choice(k::controller::rate_measurement, rateMeasurements(),
                     "pulley rates fed back: `exact` (an ideal tachometer, the paper) or `differenced` (backward "
                     "difference of successive encoder readings)",
                     CDDR_AT(RateMeasurement, controller.rate_measurement)));
  {
    Field f = boolean(k::controller::gravity_compensation, member(CDDR_AT(bool, controller.gravity_compensation)),
                      "add `−m g − F_ext` (`" + k::robot::gravity + "`, `" + k::robot::external_force +
                          "`) to the cable wrench the "
                      "allocator must produce, so the cables hold the constant load and the PD term is left with "
                      "the tracking");
    f.default_doc = "`true` if `" + k::robot::gravity + "` or `" + k::robot::external_force +
                    "` is non-zero, else `false` (a note says so when it is `true` by default)";
    f.resolve_absent = gravityCompensationDefault;
    t.push_back(f);
  }

  // ------------------------------------------------------------- allocator
  t.push_back(choice(k::allocator::method, allocatorMethods(), "tension distribution (allocation) algorithm",
                     CDDR_AT(AllocatorMethod, allocator.method)));
  t.push_back(number(k::allocator::min_tension, member(CDDR_AT(double, allocator.limits.min_N)), "N",
                     "lower tension bound (cables must stay taut)", "≥ 0, finite", nonNegative()));
  t.push_back(infinite(number(k::allocator::max_tension, member(CDDR_AT(double, allocator.limits.max_N)), "N",
                              "upper tension bound", "> `min_tension`; `.inf` allowed"),
                       "(unbounded)"));
  t.push_back(boolean(k::allocator::ipopt_seed_from_exact, member(CDDR_AT(bool, allocator.ipopt.seed_from_exact)),
                      "`ipopt` only: start Ipopt at the exact solver's optimum (nudged inside the bounds); Ipopt "
                      "then verifies it and iterates on if it is not optimal. `false` = an independent cold start "
                      "(~60x slower, see the README's benchmarks)"));
  t.push_back(boolean(k::allocator::anchor_per_step,
                      member(CDDR_AT(bool, plant.simbody.anchor_allocations), CDDR_AT(bool, plant.reduced.anchor_allocations)),
                      "`ipopt`, static allocation, continuous control, either plant: one full Ipopt "
                      "allocation at the start of each integrator step; the step's other evaluations reuse its "
                      "active set (which cables sit at a bound) where that passes the exact optimality test, "
                      "else solve in full. Same tensions to Ipopt's tolerance, most of its solves saved. No "
                      "effect elsewhere. `false` = a full allocation at every evaluation"));

  // ------------------------------------------------------------ simulation
  t.push_back(choice(k::simulation::model, plantModels(), "plant", CDDR_AT(PlantModel, plant.model)));
  t.push_back(choice(k::simulation::integrator, integrators(),
                     "the Simbody plant's integrator (the reduced plant has its own Dormand-Prince 5(4))",
                     CDDR_AT(std::optional<SimbodyIntegrator>, plant.integrator)));
  t.push_back(number(k::simulation::duration, member(CDDR_AT(double, simulation.duration_s)), "s", "simulated time",
                     "> 0, ≤ 1e7 (about 116 days)", positiveAtMost(kMaxDuration, "1e7")));
  {
    Field f = number(k::simulation::accuracy, member(CDDR_AT(double, simulation.accuracy)), "",
                     "integrator relative accuracy", "in (0, 1e-2]", leftOpen(0, kMaxAccuracy, "(0, 1e-2]"));
    f.default_doc = "`1.0e-6`; `1.0e-7` with `" + k::robot::cable::model + ": " +
                    choiceName(cableModels(), k::robot::cable::model, CableModel::Elastic) + "` (a note says so)";
    f.resolve_absent = accuracyDefault;
    t.push_back(f);
  }
  t.push_back(number(k::simulation::time_step, member(CDDR_AT(double, plant.simbody.time_step_s)), "s",
                     "the fixed step h of `integrator: time_stepping` (a step is cut short at a control tick and at "
                     "the end)",
                     "in (0, 0.01]", leftOpen(0, kMaxTimeStep_s, "(0, 0.01]")));
  t.push_back(boolean(k::simulation::stop_outside, member(CDDR_AT(bool, simulation.stop_outside)),
                      "end the run when the end effector leaves the anchors' polygon (where the cables can no "
                      "longer hold it); the run then counts as failed part-way, with `failure_kind` "
                      "`left_workspace` in the summary. `false`: the run goes on outside"));

  // ---------------------------------------------------------------- output
  t.push_back(number(k::output::sample_hz, member(CDDR_AT(double, simulation.sample_hz)), "Hz",
                     "rows per second of `timeseries.csv`: a row at every t = k / `sample_hz` from 0 up to "
                     "`duration`, and one at t = `duration`",
                     "> 0, ≤ 1e6, ≥ 1 / `" + k::simulation::duration +
                         "` (at least 2 rows on the grid); at most 1e8 rows (`sample_hz` × `duration`) and an "
                         "estimated 2e10 bytes (20 GB) of `timeseries.csv`",
                     positiveAtMost(kMaxSampleHz, "1e6")));
  t.push_back(boolean(k::output::video::enabled, member(CDDR_AT(bool, video.enabled)), "write `video.mp4` (H.264)"));
  t.push_back(number(k::output::video::fps, member(CDDR_AT(double, video.fps)), "Hz",
                     "video frames per second of simulated time", "(0, 240]", leftOpen(0, 240, "(0, 240]")));
  t.push_back(integer(k::output::video::width, integral(CDDR_AT(int, video.width)), "video width", "even, 64..3840",
                      evenPixels(64, 3840), "px"));
  t.push_back(integer(k::output::video::height, integral(CDDR_AT(int, video.height)), "video height", "even, 64..2160",
                      evenPixels(64, 2160), "px"));
  return t;
}

#undef CDDR_AT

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

std::string yamlValue(const Field& f, const Scenario& s) {
  if (f.yaml) return f.yaml(s);
  switch (f.kind) {
    case Kind::Text: return text::quoted(f.text.get(s));
    case Kind::Choice: {
      if (!f.texts || f.texts.get(s).empty()) {
        const std::string name = f.text.get(s);
        return text::isPlainWord(name) ? name : text::quoted(name);
      }
      std::string out;  // names of a choice table are plain words
      for (const std::string& name : f.texts.get(s)) out += (out.empty() ? "" : ", ") + name;
      return "[" + out + "]";
    }
    case Kind::Number: return formatNumber(f.number.get(s));
    case Kind::Integer: return std::to_string(f.integer.get(s));
    case Kind::Bool: return f.boolean.get(s) ? "true" : "false";
    case Kind::Point:
    case Kind::OptionalPoint: {
      const Vec2 p = f.point.get(s);
      return std::isnan(p[0]) || std::isnan(p[1]) ? std::string("~") : text::formatPoint(p);
    }
    case Kind::Points: {
      const std::vector<Vec2> ps = f.points.get(s);
      return ps.empty() ? std::string("~") : formatPoints(ps);
    }
    case Kind::Segments: {
      const std::vector<TrajectorySpec> pieces = f.segments.get(s);
      if (pieces.empty()) return "~";
      // A flow list of flow maps: each piece with every trajectory key.
      const std::string section = k::trajectory::type.substr(0, k::trajectory::type.find('.') + 1);
      const std::string orientation = k::trajectory::orientation::profile.substr(
          0, k::trajectory::orientation::profile.rfind('.') + 1);
      std::string out;
      for (const TrajectorySpec& piece : pieces) {
        Scenario one;
        one.trajectory = piece;
        std::string map;
        for (const Field& g : fields()) {
          if (g.path.rfind(section, 0) != 0 || g.kind == Kind::Segments) continue;
          if (g.path.rfind(orientation, 0) == 0) continue;  // of the whole trajectory
          map += (map.empty() ? "" : ", ") + g.path.substr(section.size()) + ": " + yamlValue(g, one);
        }
        out += (out.empty() ? "" : ",\n    ") + ("{" + map + "}");
      }
      return "[" + out + "]";
    }
    case Kind::Gains:
      if (f.numbers.get(s).empty()) return formatNumber(f.number.get(s));
      [[fallthrough]];
    case Kind::Numbers: {
      const std::vector<double> vs = f.numbers.get(s);
      if (vs.empty()) return "~";
      std::string out;
      for (double v : vs) out += (out.empty() ? "" : ", ") + formatNumber(v);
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
