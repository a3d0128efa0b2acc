// scene.json, part of the run-output contract (run_files.hpp): what the
// renderer needs of a run's model, written by the run from the library's
// objects (scenario::describe), so that the renderer reads it and works
// nothing of the domain out again. Units are SI and in the names.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace cddr::runfiles {

inline const std::string kScene = "scene.json";

using Point = std::array<double, 2>;

struct SceneFile {
  std::string name;         ///< the scenario's name
  std::string description;  ///< its description
  // ---- the robot
  std::vector<Point> anchors_m;        ///< A_i, cable i at anchors_m[i - 1]
  std::vector<double> pulley_radius_m; ///< r_i, one per cable
  /// Where cable i leaves its pulley: 0 at the anchor (a centre exit);
  /// +1 / -1 tangentially off the drum of radius r_i centred on A_i,
  /// wrapped counter-clockwise / clockwise (cddr/pulley_exit.hpp).
  std::vector<int> tangent_wrap;
  /// A platform's attachment points b_i in its frame (empty: the point mass).
  std::vector<Point> attachments_m;
  // ---- the trajectory
  /// Points marked on the drawings (Trajectory::markers(): waypoints,
  /// corners, the ends of a program's moves).
  std::vector<Point> markers_m;
  /// A circle: the time of its half motion, s (when it is at its fastest
  /// under the paper's bang-bang profile); NaN otherwise.
  double half_motion_s = std::numeric_limits<double>::quiet_NaN();
  /// A reference timed from speed, acceleration (and jerk) limits: which
  /// (`timed`), described in words, and the limits (max_jerk_mps3 NaN when
  /// no jerk limit applies; `jerk_note` says why).
  struct Limits {
    bool timed = false;
    std::string what;
    double max_speed_mps = 0, max_acceleration_mps2 = 0;
    double max_jerk_mps3 = std::numeric_limits<double>::quiet_NaN();
    std::string jerk_note;
  } limits;
  // ---- the controller and allocator
  bool feedforward = true;      ///< the M_eq(X_R) Xdd_R term of eq. 14
  bool torque_reading = false;  ///< F_V in N m (eq. 11-14 read literally)
  double min_tension_N = 0, max_tension_N = std::numeric_limits<double>::infinity();
  double tau_min_Nm = -std::numeric_limits<double>::infinity(), tau_max_Nm = std::numeric_limits<double>::infinity();
  std::string plant;            ///< the plant's name (summary.json's `plant`)
  // ---- what the report shows
  struct Parameter {
    std::string label, value, unit;  ///< plain UTF-8 text
  };
  std::vector<Parameter> parameters;
  /// Whether the run is one of the paper's cases (paper.hpp).
  struct PaperCase {
    bool is = false;
    std::string name;                     ///< "3-cable, feedforward (Fig. 9)", when `is`
    std::vector<std::string> mismatches;  ///< "key = value (paper: value)", when not
  } paper;
  // ---- the video
  struct Video {
    bool enabled = true;
    double fps = 60;
    int width = 1280, height = 720;
  } video;
};

/// scene.json's text.
std::string sceneJson(const SceneFile& scene);
/// Reads it back; throws std::runtime_error naming `origin` and the key on
/// bad JSON, a missing key or a value of the wrong type.
SceneFile parseScene(const std::string& json_text, const std::string& origin);
SceneFile loadScene(const std::string& path);

}  // namespace cddr::runfiles
