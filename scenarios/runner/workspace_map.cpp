#include "workspace_map.hpp"

#include "run.hpp"

#include <cddr/workspace.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cddr::runner {

WorkspaceMapResult writeWorkspaceMap(const scenario::Scenario& s, const WorkspaceRequest& request,
                                     const std::string& dir) {
  if (!(request.force_N > 0) || !std::isfinite(request.force_N))
    throw std::invalid_argument("workspace: --force = " + std::to_string(request.force_N) +
                                " N must be finite and > 0");
  if (request.directions < 1 || request.directions > 360)
    throw std::invalid_argument("workspace: --directions = " + std::to_string(request.directions) +
                                " must be in [1, 360]");
  if (request.grid < 2 || request.grid > 2001)
    throw std::invalid_argument("workspace: --grid = " + std::to_string(request.grid) +
                                " must be in [2, 2001]");
  const auto controller = makeController(s);  // validated robot of the scenario
  const auto allocator = makeExactAllocator({s.allocator.min_tension, s.allocator.max_tension});
  WorkspaceGridParams p;
  p.nx = p.ny = request.grid;
  p.forces_N = forceDirections(request.directions, request.force_N);
  p.static_load_N = staticLoad(controller->robot());  // weight and environment force, always held
  const WorkspaceGrid g = wrenchFeasibleWorkspace(controller->robot(), *allocator, p);

  std::filesystem::create_directories(dir);
  WorkspaceMapResult r;
  r.inside = g.num_inside;
  r.feasible = g.num_feasible;
  r.fraction = g.feasibleFraction();
  r.csv_path = (std::filesystem::path(dir) / "workspace.csv").string();
  const std::string part = r.csv_path + ".part";
  {
    std::ofstream out(part);
    out << "x_m,y_m,inside,feasible,forces_feasible\n";
    char line[128];
    for (size_t k = 0; k < g.points_m.size(); ++k) {
      std::snprintf(line, sizeof line, "%.10g,%.10g,%d,%d,%d\n", g.points_m[k].x(), g.points_m[k].y(),
                    g.inside[k] ? 1 : 0, g.feasible[k] ? 1 : 0, g.forces_feasible[k]);
      out << line;
    }
    if (!out) throw std::runtime_error("cannot write " + part);
  }
  std::filesystem::rename(part, r.csv_path);
  return r;
}

}  // namespace cddr::runner
