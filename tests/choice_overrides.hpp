// The overrides that make an empty scenario load with one choice key set to
// `name`: what the other keys must say for that choice to be usable. Shared
// by the loader's and the runner's every-choice tests, so a new choice that
// needs company is taught in one place.
#pragma once

#include <string>
#include <vector>

namespace cddr::test_support {

inline std::vector<std::string> overridesForChoice(const std::string& path, const std::string& name,
                                                   const std::string& source_dir) {
  // differenced rates need a rate; waypoints and lines need points; file
  // and gcode a file (the shipped ones, drawn for the 4-cable square); a
  // sequence at least one piece.
  std::vector<std::string> set{path + "=" + name, "controller.rate_hz=100", "trajectory.points=[[0, 0], [0.1, 0]]"};
  if (name == "file") set.push_back("trajectory.file=" + source_dir + "/scenarios/paths/spiral.csv");
  if (name == "gcode") set.push_back("trajectory.file=" + source_dir + "/scenarios/paths/letter_d.gcode");
  if (name == "file" || name == "gcode") set.push_back("robot.cables=4");
  if (name == "sequence") set.push_back("trajectory.segments=[{type: hold}]");
  // A platform's orientation needs a platform (4 cables, per-axis gains).
  if (path.rfind("trajectory.orientation.", 0) == 0) {
    for (const char* s : {"robot.cables=4", "robot.platform.attachments=[[-0.05, -0.05], [0.05, -0.05], [0.05, 0.05], "
                                            "[-0.05, 0.05]]",
                          "robot.platform.inertia=0.01", "controller.kp=[2000, 2000, 20]", "controller.kd=[10, 10, 0.5]"})
      set.push_back(s);
  }
  return set;
}

}  // namespace cddr::test_support
