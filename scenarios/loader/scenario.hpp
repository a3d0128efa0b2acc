// A scenario: everything one run needs, in the library's own types (SI
// units and the library's enums; names and degrees exist only in the YAML
// file), and the model built from it once.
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
// Each key is declared once (scenario_schema.cpp), bound to the member of
// the library's struct it fills, with its unit and name conversion.
// Loading is strict: an unknown key, a wrong type, a missing file or a
// non-physical value throws ScenarioError with file, line, key and value;
// loading then builds the robot, the trajectory and the controller once,
// and every part of the program (the pre-flight, the run, the workspace
// map, the sweep) uses that one model.
#pragma once

#include <cddr/allocator.hpp>
#include <cddr/controller.hpp>
#include <cddr/plants.hpp>
#include <cddr/robot.hpp>
#include <cddr/trajectory_spec.hpp>

#include <memory>
#include <optional>
#include <functional>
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

/// Thrown when the process's load interrupt (setLoadInterrupt) asked the
/// loader to give up: not a problem of the scenario.
class LoadInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Asked by the loader during its long checks (the reference sampled over
/// the run, every few thousand samples); true abandons the load with
/// LoadInterrupted. Process-wide (a program's stop signals); none by default.
void setLoadInterrupt(std::function<bool()> stop);

/// How a scenario gives its anchors: the regular polygon of `cables` and
/// `side` (regularPolygonAnchors), or an explicit list.
struct FrameSpec {
  int cables = 3;                 ///< n >= 3 of the regular polygon
  double side_m = 1.0;            ///< L_B > 0, m
  std::vector<Vec2> anchors_m;    ///< explicit anchors A_i, m (empty: the regular polygon);
                                  ///< anchors_m[0] is anchor (and cable) 1
};

/// The tension allocation: which allocator, its limits and settings.
struct AllocatorSpec {
  AllocatorMethod method = AllocatorMethod::Ipopt;
  TensionLimits limits;
  IpoptSettings ipopt;
};

/// What the program renders (not the library's: the library knows nothing
/// of rendering).
struct VideoSpec {
  bool enabled = true;            ///< write DIR/video.mp4 (H.264)
  double fps = 60.0;              ///< frames per second of simulated time (> 0, <= 240)
  int width = 1280;               ///< pixels (even, 64..3840)
  int height = 720;               ///< pixels (even, 64..2160)
};

/// A scenario as loaded: the library's parameter structs, resolved (after
/// loading, `robot` is complete: its anchors, one pulley per cable and the
/// platform).
struct Scenario {
  Scenario();

  std::string name = "scenario";  ///< file stem unless `name:` is given; "scenario" for text;
                                  ///< the output folder out/<name>, so one path
                                  ///< component (no / or \, not . or .., no leading
                                  ///< -, no control characters, <= 245 bytes)
  std::string description;        ///< free text from `description:` ("" if absent)
  std::string source_file;        ///< path it was loaded from ("" for defaults;
                                  ///< parse: its `origin`)
  FrameSpec frame;                ///< robot.cables, robot.side, robot.anchors
  /// robot.mass, gravity and external_force; anchors_m (from `frame`),
  /// pulleys (`pulley` for every cable, with `wraps`) and platform (from
  /// `platform` when it has attachments) are filled in by loading.
  RobotParams robot;
  Pulley pulley;                  ///< robot.pulley: every cable's
  std::vector<Wrap> wraps;        ///< robot.pulley.wrap as a list, one per cable (empty: pulley.wrap)
  PlatformParams platform;        ///< robot.platform (no attachments: the point mass)
  TrajectorySpec trajectory;      ///< trajectory (its File and Gcode points read from its file)
  /// controller; gravity_compensation, when the key is absent, is true when
  /// the robot carries a constant load (a note says so), else false.
  ControllerParams controller;
  AllocatorSpec allocator;
  /// simulation.model and integrator (none: auto); robot.cable (simbody.cable);
  /// allocator.anchor_per_step (both plants' anchor_allocations).
  PlantOptions plant;
  /// simulation.duration, accuracy, stop_outside; output.sample_hz;
  /// robot.initial_position (NaN: the trajectory's start).
  SimulationOptions simulation;
  VideoSpec video;                ///< output.video
  std::vector<std::string> notes; ///< what the loader decided for the user that
                                  ///< they may not expect (e.g. a default that
                                  ///< depends on other keys), one line each, in
                                  ///< the messages' form; not errors, not in toYaml
};

/// A loaded scenario and the library objects built from it, once.
struct Model {
  Scenario scenario;
  std::shared_ptr<const Robot> robot;
  std::shared_ptr<const Trajectory> trajectory;
  std::shared_ptr<const CartesianController> controller;
  /// The plant the run simulates, built from scenario.plant.
  std::unique_ptr<Plant> makePlant() const;
  /// The Simbody integrator of the run (`auto` resolved).
  SimbodyIntegrator integrator() const;
};

/// Load, validate and build a scenario file. `overrides` are
/// "key.path=value" strings (the command line's --set), applied on top of
/// the file before validation; value is parsed as YAML (so `[0, 1]`,
/// `.inf`, `true` work).
Model load(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from YAML text; `origin` names the source in error messages, becomes
/// source_file, and its stem is the default name. Empty text = all defaults.
Model parse(const std::string& yaml_text, const std::string& origin,
            const std::vector<std::string>& overrides = {});

/// The checked, resolved values of a scenario text without the model built
/// (no controller, no path file read, the reference not sampled): for
/// callers that compare scenarios, such as the paper-case classifier.
Scenario parseValues(const std::string& yaml_text, const std::string& origin,
                     const std::vector<std::string>& overrides = {});

/// Why `key_path` ("controller.kp") is not a key of a scenario, as the
/// message of a bad `--set` path ("unknown key `controller.kpp` (did you
/// mean `controller.kp`?)"), or "" when it is one (a value or a section).
std::string keyPathProblem(const std::string& key_path);

/// The fully resolved scenario (every key, defaults filled in) as YAML text
/// that parse accepts and that reproduces the same Scenario.
std::string toYaml(const Scenario& scenario);

/// How many controllers this process has built from scenarios: loading
/// builds one, and everything after uses it (test_runner holds a run to one).
long controllersBuilt();

/// The name of the plant and its integrator as summary.json gives them
/// ("simbody" and "rk3", "reduced" and "dormand_prince").
std::string plantName(const Model& model);
std::string integratorName(const Model& model);

}  // namespace cddr::scenario
