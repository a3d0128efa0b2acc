// A scenario: everything one run needs, as plain data with documented
// defaults (SI units throughout; degrees only where a field's name says so).
//
// The YAML shape (see scenarios/README.md for every key):
//
//   robot: {cables: 3, side: 1.0, mass: 1.0, gravity: [0, 0],
//           pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01, exit: center},
//           cable: {model: rigid}}
//   trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0,
//                profile: bang_bang}
//   controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force,
//                rate_hz: 0}
//   allocator: {method: ipopt, min_tension: 1.0, max_tension: .inf}
//   simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-6}
//   output: {sample_hz: 1000,
//            video: {enabled: true, fps: 60, width: 1280, height: 720}}
//
// Loading is strict: an unknown key, a wrong type, a missing file or a
// non-physical value throws ScenarioError with file, line, key and value.
//
// Defaults: where the library has the same parameter, the default is the
// library's (Pulley{}, ControllerParams{}, CircleParams{}, ...), so the two
// cannot disagree; the scenario's own keys (the regular polygon, the video)
// have theirs here. Choice keys hold the names of choices.hpp.
#pragma once

#include "choices.hpp"

#include <cddr/allocator.hpp>
#include <cddr/plant.hpp>
#include <cddr/robot.hpp>
#include <cddr/simbody_plant.hpp>

#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace cddr::scenario {

/// Thrown for every rejected scenario or override. what() names the file,
/// the line (1-based, when known), the key path and the offending value.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Point = std::array<double, 2>;

/// robot.pulley.exit and robot.pulley.wrap (Pulley::exit, Pulley::wrap):
/// the scenario's names of the library's values.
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

struct PulleyConfig {
  double radius = Pulley{}.radius_m;        ///< r_i, m (> 0)
  double inertia = Pulley{}.inertia_kgm2;   ///< J_i, kg m^2 (> 0)
  double damping = Pulley{}.damping_Nms;    ///< c_i, N m s (>= 0)
  double coulomb = Pulley{}.coulomb_Nm;     ///< Coulomb friction torque tau_c, N m (>= 0):
                             ///< tau_f = -tau_c tanh(betad / coulomb_speed)
  double coulomb_speed = Pulley{}.coulomb_speed_radps;  ///< regularisation speed w_s, rad/s (> 0)
  /// Where each cable leaves its pulley: center (the paper: at the anchor
  /// A_i) | tangent (off the drum of `radius` centred on A_i).
  std::string exit = choiceName(pulleyExits(), "robot.pulley.exit", Pulley{}.exit);
  /// Tangent exits: the side every cable leaves its drum on, cw | ccw ...
  std::string wrap = choiceName(pulleyWraps(), "robot.pulley.wrap", Pulley{}.wrap);
  /// ... or, when the key is a list, one per anchor (anchor 1 first); empty
  /// when it is one name.
  std::vector<std::string> wraps;
  /// The wrap of cable i (0-based): wraps[i] when given, else `wrap`.
  const std::string& wrapOf(std::size_t i) const { return wraps.empty() ? wrap : wraps[i]; }
};

struct CableConfig {
  std::string model = choiceName(cableModels(), "robot.cable.model", CableParams{}.model);  ///< rigid | elastic
  double stiffness_EA = CableParams{}.stiffness_EA_N;  ///< N, axial stiffness EA (elastic only, > 0);
                                 ///< spring rate is EA / free length
  double damping = CableParams{}.damping_Nspm;  ///< N s/m, axial damping (elastic only, >= 0)
};

/// A rigid platform in place of the point mass (beyond the paper): its mass
/// is robot.mass; `attachments` empty = the point mass.
struct PlatformConfig {
  double inertia = 0.0;           ///< I_G, kg m^2, about the centre of mass (> 0 with attachments)
  std::vector<Point> attachments; ///< b_i in the platform frame, m, one per cable
};

struct RobotConfig {
  int cables = 3;                 ///< n >= 3; with `side`, a regular polygon
  double side = 1.0;              ///< L_B, m (> 0): regular polygon side length
  std::vector<Point> anchors;     ///< explicit anchors A_i, m; when given they
                                  ///< override cables/side (n = anchors.size());
                                  ///< anchors[0] is anchor (and cable) 1, named
                                  ///< robot.anchors[1] in messages
  double mass = RobotParams{}.mass_kg;  ///< m, kg (> 0)
  Point gravity{RobotParams{}.gravity_mps2.x(), RobotParams{}.gravity_mps2.y()};  ///< m/s^2, in the plane (paper: zero)
  Point external_force{RobotParams{}.external_force_N.x(), RobotParams{}.external_force_N.y()};
                                  ///< N, constant force of the environment on
                                  ///< the end effector, -F_R (paper: zero)
  PulleyConfig pulley;            ///< the same for every cable (but a list of wraps)
  CableConfig cable;
  PlatformConfig platform;
  Point initial_position{std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::quiet_NaN()};
                                  ///< X(0), m; NaN = the trajectory's start
};

/// A platform's orientation reference theta_R(t) (OrientationParams).
struct OrientationConfig {
  std::string profile = choiceName(orientationProfiles(), "trajectory.orientation.profile",
                                   OrientationParams{}.profile);  ///< constant | follow_path
  double theta0_deg = OrientationParams{}.theta0_rad * 180.0 / 3.14159265358979323846;  ///< theta_R(0), deg
  double amplitude_deg = OrientationParams{}.amplitude_rad * 180.0 / 3.14159265358979323846;
                                  ///< follow_path: the turn over the whole path, deg
};

struct TrajectoryConfig {
  std::string type = "circle";    ///< circle | hold | waypoints | lines | lissajous | file | gcode | sequence (trajectoryTypes())
  Point center{0.0, 0.0};         ///< m (circle centre, or the held point)
  double radius = CircleParams{}.radius_m;  ///< m (> 0, circle)
  double period = CircleParams{}.period_s;  ///< s (> 0): time for ONE revolution; the whole
                                  ///< motion takes period x revolutions
  std::string profile = choiceName(circleProfiles(), "trajectory.profile", CircleParams{}.profile);
                                  ///< bang_bang (paper) | smooth | constant
  double start_angle_deg = CircleParams{}.start_angle_rad * 180.0 / 3.14159265358979323846;  ///< phi(0), degrees
  double revolutions = CircleParams{}.revolutions;  ///< > 0 (need not be an integer)
  // waypoints and lines
  std::vector<Point> points;      ///< m, the waypoints or the polyline's corners
  std::vector<double> times;      ///< s, waypoint arrival times (empty: from the limits)
  std::string interpolation = choiceName(waypointInterpolations(), "trajectory.interpolation",
                                         WaypointParams{}.interpolation);  ///< cubic | quintic_stop | quintic_pass
  std::string speed_profile = choiceName(speedProfiles(), "trajectory.speed_profile", LinesParams{}.profile);
                                  ///< trapezoidal | s_curve (lines)
  double max_speed = 0.5;         ///< m/s (lines; waypoints without times)
  double max_acceleration = 5.0;  ///< m/s^2
  double max_jerk = 100.0;        ///< m/s^3 (s_curve)
  double blend_radius = LinesParams{}.blend_radius_m;  ///< m (lines, trapezoidal): 0 = stop at corners
  // lissajous
  Point amplitude{LissajousParams{}.amplitude_m.x(), LissajousParams{}.amplitude_m.y()};  ///< m
  Point frequency{LissajousParams{}.frequency_hz.x(), LissajousParams{}.frequency_hz.y()};  ///< Hz
  double phase_deg = LissajousParams{}.phase_rad * 180.0 / 3.14159265358979323846;  ///< deg, of x
  double ramp = LissajousParams{}.ramp_s;          ///< s, smooth start
  double duration = LissajousParams{}.duration_s;  ///< s, of the figure (>= 2 ramp), or of a hold in a sequence
  // file and gcode
  std::string file;               ///< the CSV (t, x, y) or G-code program; relative paths are
                                  ///< taken from the scenario file's folder and resolved
                                  ///< (absolute) on loading
  // sequence
  std::vector<TrajectoryConfig> segments;  ///< the pieces, one after another (none nested)
  OrientationConfig orientation;  ///< a platform's theta_R(t) (of the whole trajectory)
};

struct ControllerConfig {
  std::string law = choiceName(controlLaws(), "controller.law", ControllerParams{}.law);
                                  ///< pd_feedforward (eq. 14) | computed_torque
  double kp = ControllerParams{}.kp;  ///< K_P (N/m under `force`, N m/m under `torque`)
  double kd = ControllerParams{}.kd;  ///< K_D (N s/m, or N m s/m)
  /// controller.kp / kd given as lists, one gain per pose axis [x, y(, theta)]
  /// (ControllerParams::kp_axes); empty when given as one number.
  std::vector<double> kp_axes, kd_axes;
  bool feedforward = ControllerParams{}.feedforward;  ///< include M_eq(X_R) Xdd_R of eq. (14)
  std::string virtual_input = choiceName(virtualInputs(), "controller.virtual_input", ControllerParams{}.virtual_input);
                                  ///< force | torque (see README)
  double rate_hz = ControllerParams{}.rate_hz;  ///< 0 = continuous, else sample-and-hold rate
  std::string allocation = choiceName(allocations(), "controller.allocation", ControllerParams{}.allocation);
                                  ///< static (paper: tau = r T) | dynamic
                                  ///< (T for the commanded acceleration, plus
                                  ///< J betadd_cmd + C betad)
  double tau_min = ControllerParams{}.tau_min_Nm;  ///< N m, every motor
  double tau_max = ControllerParams{}.tau_max_Nm;  ///< N m (> tau_min)
  int encoder_counts = static_cast<int>(ControllerParams{}.encoder_counts_per_rev);  ///< per revolution, 0 = ideal
  double encoder_noise = ControllerParams{}.encoder_noise_rad;  ///< rad, std of Gaussian noise on each angle
  int noise_seed = static_cast<int>(ControllerParams{}.noise_seed);  ///< >= 0; same seed, same run
  std::string rate_measurement = choiceName(rateMeasurements(), "controller.rate_measurement", ControllerParams{}.rate_measurement);
                                  ///< exact (ideal tachometer) | differenced
                                  ///< (backward difference of encoder readings; rate_hz > 0)
  bool gravity_compensation = false;
                                  ///< add -m g - F_ext to the cable wrench the
                                  ///< allocator must produce; when the key is absent
                                  ///< the loader resolves it to true if robot.gravity
                                  ///< or robot.external_force is non-zero (with a note).
                                  ///< Not the library's default (true): a default
                                  ///< Scenario has no load, so it resolves to false,
                                  ///< and either value has the same effect there
};

struct AllocatorConfig {
  std::string method = "ipopt";   ///< ipopt | exact (allocatorMethods())
  double min_tension = TensionLimits{}.min_N;  ///< N (>= 0)
  double max_tension = TensionLimits{}.max_N;  ///< N (> min)
  bool ipopt_seed_from_exact = IpoptSettings{}.seed_from_exact;
                                  ///< ipopt only: start Ipopt at the exact
                                  ///< solver's optimum instead of a cold start
                                  ///< (see the README's benchmarks for the cost)
  bool anchor_per_step = SimbodyPlantOptions{}.anchor_allocations;
                                  ///< ipopt, static allocation, continuous
                                  ///< control, either plant: one full
                                  ///< allocation per integrator step, its active
                                  ///< set continued by the step's stages where it
                                  ///< certifies as optimal
};

struct SimulationConfig {
  std::string model = "simbody";  ///< simbody | reduced (plantModels())
  std::string integrator = "auto";  ///< the Simbody plant's integrator (integrators())
  double duration = SimulationOptions{}.duration_s;  ///< s (> 0)
  double accuracy = SimulationOptions{}.accuracy;  ///< integrator relative accuracy (0, 1e-2]
  bool stop_outside = SimulationOptions{}.stop_outside;  ///< end the run (failure_kind "left_workspace")
                                  ///< when the end effector leaves the anchors' polygon
};

struct VideoConfig {
  bool enabled = true;            ///< write DIR/video.mp4 (H.264)
  double fps = 60.0;              ///< frames per second of simulated time (> 0, <= 240)
  int width = 1280;               ///< pixels (even, 64..3840)
  int height = 720;               ///< pixels (even, 64..2160)
};

struct OutputConfig {
  double sample_hz = SimulationOptions{}.sample_hz;  ///< rows per second in timeseries.csv, at
                                  ///< t = k / sample_hz (and t = duration);
                                  ///< >= 1 / simulation.duration
  VideoConfig video;
};

struct Scenario {
  std::string name = "scenario";  ///< file stem unless `name:` is given; "scenario" for text;
                                  ///< the output folder out/<name>, so one path
                                  ///< component (no / or \, not . or .., no leading
                                  ///< -, no control characters, <= 245 bytes)
  std::string description;        ///< free text from `description:` ("" if absent)
  std::string source_file;        ///< path it was loaded from ("" for defaults;
                                  ///< parseScenario: its `origin`)
  RobotConfig robot;
  TrajectoryConfig trajectory;
  ControllerConfig controller;
  AllocatorConfig allocator;
  SimulationConfig simulation;
  OutputConfig output;
  std::vector<std::string> notes; ///< what the loader decided for the user that
                                  ///< they may not expect (e.g. a default that
                                  ///< depends on other keys), one line each, in
                                  ///< the messages' form; not errors, not in toYaml
};

/// Load and validate a scenario file. `overrides` are "key.path=value" strings
/// (the command line's --set), applied on top of the file before validation;
/// value is parsed as YAML (so `[0, 1]`, `.inf`, `true` work).
Scenario loadScenario(const std::string& path,
                      const std::vector<std::string>& overrides = {});

/// Same, from YAML text; `origin` names the source in error messages, becomes
/// source_file, and its stem is the default name. Empty text = all defaults.
Scenario parseScenario(const std::string& yaml_text, const std::string& origin,
                       const std::vector<std::string>& overrides = {});

/// Why `key_path` ("controller.kp") is not a key of a scenario, as the
/// message of a bad `--set` path ("unknown key `controller.kpp` (did you
/// mean `controller.kp`?)"), or "" when it is one (a value or a section).
std::string keyPathProblem(const std::string& key_path);

/// The fully resolved scenario (every key, defaults filled in) as YAML text
/// that parseScenario accepts and that reproduces the same Scenario.
std::string toYaml(const Scenario& scenario);

/// Anchor positions A_i in m: the explicit list, or the regular polygon of
/// `side` with its centroid at the origin and vertices counter-clockwise from
/// the lower left (triangle: (-L/2, -L/(2 sqrt 3)), (L/2, -L/(2 sqrt 3)),
/// (0, L/sqrt 3); square: (+-L/2, +-L/2)).
std::vector<Point> anchorPositions(const RobotConfig& robot);

}  // namespace cddr::scenario
