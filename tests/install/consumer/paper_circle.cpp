// The paper's 3-cable case with feedforward (Sec. 5) built from the
// installed library's public headers alone, run on the Simbody plant with
// the exact allocator: prints the peak tracking error and the slack events,
// which must equal `cddr run scenarios/paper/three_cable_feedforward.yaml
// --set allocator.method=exact`.
#include <cddr/reduced_plant.hpp>
#include <cddr/simbody_plant.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>

int main() {
  using namespace cddr;
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);           // L_B = 1 m
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});       // r, J, c
  p.mass_kg = 1.0;
  auto robot = std::make_shared<const Robot>(p);
  auto controller = std::make_shared<CartesianController>(
      robot, makeCircle(CircleParams{}), makeExactAllocator(TensionLimits{1.0}), ControllerParams{});
  const SimulationResult r = SimbodyPlant(controller).simulate(SimulationOptions{});
  if (!r.completed) {
    std::fprintf(stderr, "run failed: %s\n", r.failure.c_str());
    return 1;
  }
  double peak = 0;
  for (const PlantSample& row : r.samples) peak = std::max(peak, (row.ref.X - row.X).norm());
  int slack = 0;
  for (const CableEvent& e : r.events) slack += e.kind == CableEventKind::Slack;
  std::printf("peak_error_m %.12g\nslack_events %d\n", peak, slack);
  return 0;
}
