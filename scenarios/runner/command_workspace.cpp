// `cddr workspace`: the wrench-feasible map of a scenario's robot (a
// platform's: at one orientation, and its orientation range).
#include "commands.hpp"
#include "render_module.hpp"
#include "run.hpp"
#include "workspace_map.hpp"
#include "scenario_keys.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace cddr::cli {
namespace {

struct WorkspaceArgs {
  std::string file, out_dir;
  std::vector<std::string> overrides;
  cddr::runner::WorkspaceRequest request;
  // A platform's options, moved into `request` when given (CLI11 2.1 fills
  // plain doubles; an unset option leaves the request's optional empty).
  double theta_deg = 0, moment_Nm = 0, theta_max_deg = 0, theta_step_deg = 0;
  CLI::Option *theta = nullptr, *moment = nullptr, *theta_max = nullptr, *theta_step = nullptr;
};

/// `cddr workspace` for a platform: the two tension cases' figures and files.
void printPlatformWorkspace(const cddr::scenario::Scenario& s, const cddr::runner::WorkspaceMapResult& r,
                            const std::vector<std::string>& pngs) {
  std::printf("%s: platform, %d test wrenches (%g N in %d directions, each with M = +-%g N m)\n", s.name.c_str(),
              r.wrenches, r.force_N, r.directions, r.moment_Nm);
  for (const auto& f : r.maps) {
    char tensions[96];
    if (std::isfinite(f.max_tension_N)) std::snprintf(tensions, sizeof tensions, "T in [%g, %g] N", f.min_tension_N, f.max_tension_N);
    else std::snprintf(tensions, sizeof tensions, "T >= %g N, no upper limit", f.min_tension_N);
    std::printf("  %s (%s):\n", f.tensions.c_str(), tensions);
    std::printf("    at theta = %g deg: %d of %d grid points inside the base polygon are feasible (%.1f %%; "
                "the platform is inside the frame at %d)\n",
                r.theta_deg, f.feasible, f.inside, 100 * f.fraction, f.pose_inside);
    std::printf("    orientation range (largest |theta| with [-|theta|, |theta|] feasible, searched to %g deg in %g "
                "deg steps): mean %.2f deg, median %.2f deg over the %d points feasible at theta = 0 "
                "(%d reach %g deg)\n",
                r.theta_max_deg, r.theta_step_deg, f.range_mean_deg, f.range_median_deg, f.range_defined,
                f.range_at_max, r.theta_max_deg);
    std::printf("    %s\n", f.csv_path.c_str());
  }
  for (const std::string& png : pngs) std::printf("  %s\n", png.c_str());
  std::printf("  %s\n", r.summary_path.c_str());
}

/// What the maps honour beyond the tension limits, and a warning when no
/// cable has an upper limit at all (the map is then wrench closure only).
void printLimits(const cddr::runfiles::WorkspaceFile& w) {
  if (!w.torque_ceilings_N.empty()) {
    std::printf("  %s = %g N m: cable tensions at rest held to tau_max / r_i =", cddr::scenario::keys::controller::tau_max.c_str(),
                w.tau_max_Nm);
    for (std::size_t i = 0; i < w.torque_ceilings_N.size(); ++i)
      std::printf("%s %g", i ? "," : "", w.torque_ceilings_N[i]);
    std::printf(" N (eq. 4)\n");
  }
  const bool bounded = std::any_of(w.maps.begin(), w.maps.end(), [](const auto& m) { return !m.closure_only; });
  if (!bounded)
    std::fprintf(stderr,
                 "cddr workspace: warning: no cable has an upper limit (%s and %s are infinite): the map shows "
                 "wrench closure only, where every force of any size is feasible wherever the cables positively "
                 "span the plane; set %s or %s for a map of the forces the robot can really produce\n",
                 cddr::scenario::keys::allocator::max_tension.c_str(), cddr::scenario::keys::controller::tau_max.c_str(),
                 cddr::scenario::keys::allocator::max_tension.c_str(), cddr::scenario::keys::controller::tau_max.c_str());
}

/// `cddr workspace`: the wrench-feasible map of a scenario's robot.
int runWorkspace(WorkspaceArgs a) {
  try {
    if (a.theta->count() > 0) a.request.theta_deg = a.theta_deg;
    if (a.moment->count() > 0) a.request.moment_Nm = a.moment_Nm;
    if (a.theta_max->count() > 0) a.request.theta_max_deg = a.theta_max_deg;
    if (a.theta_step->count() > 0) a.request.theta_step_deg = a.theta_step_deg;
    const auto m = cddr::scenario::load(a.file, a.overrides);
    const auto& s = m.scenario;
    if (a.out_dir.empty()) a.out_dir = "out/" + s.name + "_workspace";
    const auto r = cddr::runner::writeWorkspaceMap(m, a.request, a.out_dir);
    const auto pngs = cddr::runner::renderModule().write_workspace_plots(a.out_dir, cddr::render::PlotOptions{});
    if (r.platform) {
      printPlatformWorkspace(s, r, pngs);
      printLimits(r.written);
      return 0;
    }
    std::printf("%s: %d of %d grid points inside the base polygon are feasible (%.1f %%)\n  %s\n  %s\n",
                s.name.c_str(), r.feasible, r.inside, 100 * r.fraction, r.csv_path.c_str(), pngs.front().c_str());
    printLimits(r.written);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cddr workspace: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

Subcommand addWorkspace(CLI::App& app) {
  auto args = std::make_shared<WorkspaceArgs>();
  auto* workspace = app.add_subcommand(
      "workspace",
      "Map where a set of forces can be produced with the allocator's tension limits (a platform: wrenches "
      "{F; +-M} at --theta, and the orientation range at each point, with the limits and with T >= T_min only)");
  workspace->add_option("scenario", args->file, "Scenario YAML file (robot and allocator limits)")->required();
  workspace->add_option("--out,-o", args->out_dir, "Output folder (default: out/<scenario name>_workspace)");
  workspace->add_option("--set", args->overrides, "Override a scenario value")->allow_extra_args(false);
  workspace->add_option("--force", args->request.force_N, "Magnitude of each force, N (default 10)");
  workspace->add_option("--directions", args->request.directions, "Number of force directions (default 8)");
  workspace->add_option("--grid", args->request.grid, "Grid points per axis (default 101)");
  args->theta = workspace->add_option("--theta", args->theta_deg,
                                       "A platform: orientation of the feasible map, deg (default 0)");
  args->moment = workspace->add_option(
      "--moment", args->moment_Nm, "A platform: moment M of the test wrenches {F; +M} and {F; -M}, N m (default 0.2)");
  args->theta_max = workspace->add_option(
      "--theta-max", args->theta_max_deg, "A platform: bound of the orientation-range search, deg (default 90)");
  args->theta_step = workspace->add_option(
      "--theta-step", args->theta_step_deg, "A platform: step of the orientation-range search, deg (default 1)");
  return {workspace, [args] { return runWorkspace(*args); }};
}

}  // namespace cddr::cli
