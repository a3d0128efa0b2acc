// The names a scenario gives to the choices of its keys, declared once. The
// loader accepts exactly these names and the key reference lists them with
// their meaning; the runner maps a name to the library's value through the
// same table, so a name without a value, or a value without a name, is an
// error (ChoiceError) rather than a silent default.
#pragma once

#include <cddr/cable_model.hpp>
#include <cddr/controller.hpp>
#include <cddr/plants.hpp>
#include <cddr/trajectory_spec.hpp>

#include <optional>

#include <stdexcept>
#include <string>
#include <vector>

namespace cddr::scenario {

/// Thrown when a name or a value is not in its table.
class ChoiceError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

template <class E>
struct Choice {
  std::string name;  ///< as written in a scenario
  E value;           ///< the library's value
  std::string doc;   ///< a few words for the key reference ("" = none)
};

template <class E>
using Choices = std::vector<Choice<E>>;

template <class E>
std::vector<std::string> choiceNames(const Choices<E>& table) {
  std::vector<std::string> names;
  for (const Choice<E>& c : table) names.push_back(c.name);
  return names;
}

/// The value of `name` for key `key`.
template <class E>
E choiceValue(const Choices<E>& table, const std::string& key, const std::string& name) {
  for (const Choice<E>& c : table)
    if (c.name == name) return c.value;
  throw ChoiceError(key + ": `" + name + "` has no value in the table of its choices");
}

/// The name of `value` for key `key`.
template <class E>
std::string choiceName(const Choices<E>& table, const std::string& key, E value) {
  for (const Choice<E>& c : table)
    if (c.value == value) return c.name;
  throw ChoiceError(key + ": a value of the library has no name in the table of its choices");
}

inline const Choices<Exit>& pulleyExits() {
  static const Choices<Exit> c{
      {"center", Exit::Center, "the paper: the cable leaves at the anchor A_i"},
      {"tangent", Exit::Tangent, "tangentially off the drum of radius `radius` centred on A_i"}};
  return c;
}
inline const Choices<Wrap>& pulleyWraps() {
  static const Choices<Wrap> c{{"cw", Wrap::Cw, "clockwise round the drum, seen from +z"},
                               {"ccw", Wrap::Ccw, "counter-clockwise"}};
  return c;
}
inline const Choices<CableModel>& cableModels() {
  static const Choices<CableModel> c{{"rigid", CableModel::Rigid, ""}, {"elastic", CableModel::Elastic, ""}};
  return c;
}
inline const Choices<TrajectoryType>& trajectoryTypes() {
  static const Choices<TrajectoryType> c{
      {"circle", TrajectoryType::Circle, ""},
      {"hold", TrajectoryType::Hold, "stay at `center`"},
      {"waypoints", TrajectoryType::Waypoints, "through `points` at `times` (or timed from the limits)"},
      {"lines", TrajectoryType::Lines, "the polyline `points` under the speed, acceleration and jerk limits"},
      {"lissajous", TrajectoryType::Lissajous, "a Lissajous figure (a figure eight for frequency [2 f, f])"},
      {"file", TrajectoryType::File, "the t, x, y rows of the CSV `file`, through a C2 cubic spline"},
      {"gcode", TrajectoryType::Gcode, "the G-code program `file` (G0-G3, F, G90/G91, G20/G21), as `lines`"},
      {"sequence", TrajectoryType::Sequence, "the `segments` one after another, joined with continuous position and velocity"}};
  return c;
}
inline const Choices<WaypointInterpolation>& waypointInterpolations() {
  static const Choices<WaypointInterpolation> c{
      {"cubic", WaypointInterpolation::Cubic, "C2 cubic spline, at rest at the ends"},
      {"quintic_stop", WaypointInterpolation::QuinticStop, "minimum-jerk segments, at rest at every point"},
      {"quintic_pass", WaypointInterpolation::QuinticPass, "quintic segments through the points, C2"}};
  return c;
}
inline const Choices<SpeedProfile>& speedProfiles() {
  static const Choices<SpeedProfile> c{{"trapezoidal", SpeedProfile::Trapezoidal, "acceleration-limited"},
                                       {"s_curve", SpeedProfile::SCurve, "jerk-limited"}};
  return c;
}
inline const Choices<CircleProfile>& circleProfiles() {
  static const Choices<CircleProfile> c{{"bang_bang", CircleProfile::BangBang, "the paper"},
                                        {"smooth", CircleProfile::Smooth, ""},
                                        {"constant", CircleProfile::Constant, ""}};
  return c;
}
inline const Choices<OrientationProfile>& orientationProfiles() {
  static const Choices<OrientationProfile> c{
      {"constant", OrientationProfile::Constant, "θ_R = theta0"},
      {"follow_path", OrientationProfile::FollowPath, "θ_R turns by `amplitude` in step with the path's arc length"}};
  return c;
}
inline const Choices<ControlLaw>& controlLaws() {
  static const Choices<ControlLaw> c{
      {"pd_feedforward", ControlLaw::PdFeedforward, "eq. 14 of the paper"},
      {"computed_torque", ControlLaw::ComputedTorque,
       "M_eq(X)(Ẍ_R + (K_P e + K_D ė)/m) + N(X, Ẋ) at the measured state"}};
  return c;
}
inline const Choices<VirtualInput>& virtualInputs() {
  static const Choices<VirtualInput> c{{"force", VirtualInput::Force, ""}, {"torque", VirtualInput::Torque, ""}};
  return c;
}
inline const Choices<Allocation>& allocations() {
  static const Choices<Allocation> c{{"static", Allocation::Static, ""}, {"dynamic", Allocation::Dynamic, ""}};
  return c;
}
inline const Choices<RateMeasurement>& rateMeasurements() {
  static const Choices<RateMeasurement> c{{"exact", RateMeasurement::Exact, ""},
                                          {"differenced", RateMeasurement::Differenced, "needs `rate_hz` > 0"}};
  return c;
}
inline const Choices<AllocatorMethod>& allocatorMethods() {
  static const Choices<AllocatorMethod> c{{"ipopt", AllocatorMethod::Ipopt, "optimisation with IPOPT"},
                                          {"exact", AllocatorMethod::Exact, ""}};
  return c;
}
/// Simbody's integrators worth offering (README, "Integrators": measured on
/// the paper's cases against a tight reference run); none: `auto`
/// (cddr::recommendedIntegrator).
inline const Choices<std::optional<SimbodyIntegrator>>& integrators() {
  static const Choices<std::optional<SimbodyIntegrator>> c{
      {"auto", std::nullopt,
       "`rk3` under sampled control at `rate_hz` >= 1000 with `accuracy` >= 1e-6, else `rk_merson` (the cheaper "
       "of the two there)"},
      {"rk_merson", SimbodyIntegrator::RungeKuttaMerson, "Runge-Kutta-Merson 4(5): the cheapest under continuous control"},
      {"rk3", SimbodyIntegrator::RungeKutta3,
       "Runge-Kutta 3(2): the cheapest when control ticks bound the step (1 kHz sampled control)"},
      {"rk_feldberg", SimbodyIntegrator::RungeKuttaFeldberg, "Runge-Kutta-Fehlberg 4(5)"},
      {"time_stepping", SimbodyIntegrator::TimeStepping,
       "the other method for rigid cables: fixed steps of `time_step`, each a velocity-level complementarity "
       "problem for the cables' impulses (first order; never stops, never a negative tension)"}};
  return c;
}
inline const Choices<PlantModel>& plantModels() {
  static const Choices<PlantModel> c{{"simbody", PlantModel::Simbody, "Simbody multibody plant"},
                                     {"reduced", PlantModel::Reduced, "reduced-order plant"}};
  return c;
}

}  // namespace cddr::scenario
