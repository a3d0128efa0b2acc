// The paper's own model as a plant: eq. (11) with N(X, Xd), integrated
// without Simbody. Its cables are bilateral: eq. (4) lets tensions go
// negative, as the paper's simulation does.
#pragma once

#include "cddr/plant.hpp"

#include <memory>

namespace cddr {

class ReducedPlant final : public Plant {
 public:
  explicit ReducedPlant(std::shared_ptr<const CartesianController> controller);
  SimulationResult simulate(const SimulationOptions& options) const override;
  std::string name() const override { return "reduced"; }

 private:
  std::shared_ptr<const CartesianController> m_controller;
};

}  // namespace cddr
