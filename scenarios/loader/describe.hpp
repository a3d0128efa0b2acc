// A loaded model described for the renderer (scene.json of the run-output
// contract), and whether it is one of the paper's cases.
#pragma once

#include "scenario.hpp"
#include "scene_file.hpp"

namespace cddr::scenario {

/// What the renderer needs of `model`: the robot's geometry, the
/// trajectory's markers (Trajectory::markers()) and limits, the controller's
/// and allocator's limits, the parameters in words and the paper case.
runfiles::SceneFile describe(const Model& model);

/// Whether `model` is one of the paper's four cases (paper_cases.json), and
/// if not, why not.
runfiles::SceneFile::PaperCase paperCase(const Model& model);

}  // namespace cddr::scenario
