// The paper's own model as a plant: eq. (11) with N(X, Xd), integrated
// without Simbody. Its cables are bilateral: eq. (4) lets tensions go
// negative, as the paper's simulation does.
#pragma once

#include "cddr/plant.hpp"

#include <memory>

namespace cddr {

struct ReducedPlantOptions {
  /// Continuous control with an allocator whose `near` saves work
  /// (CartesianController::usesNear, i.e. Ipopt): the allocation at the end
  /// of each Dormand-Prince step (the next step's start, first-same-as-last)
  /// is a full one, and the step's other stages offer it to the allocator
  /// as `near` (SimbodyPlantOptions::anchor_allocations does the same for
  /// the Simbody plant). False: a full allocation at every evaluation.
  bool anchor_allocations = true;
};

class ReducedPlant final : public Plant {
 public:
  explicit ReducedPlant(std::shared_ptr<const CartesianController> controller, ReducedPlantOptions options = {});
  SimulationResult simulate(const SimulationOptions& options) const override;
  std::string name() const override { return "reduced"; }

 private:
  std::shared_ptr<const CartesianController> m_controller;
  ReducedPlantOptions m_options;
};

}  // namespace cddr
