#include "cddr/plants.hpp"

namespace cddr {

SimbodyIntegrator recommendedIntegrator(double control_rate_hz, double accuracy) {
  const bool tickBound = control_rate_hz >= 1000 && accuracy >= 1e-6;
  return tickBound ? SimbodyIntegrator::RungeKutta3 : SimbodyIntegrator::RungeKuttaMerson;
}

SimbodyIntegrator resolvedIntegrator(const PlantOptions& options, const CartesianController& controller,
                                     double accuracy) {
  return options.integrator ? *options.integrator : recommendedIntegrator(controller.params().rate_hz, accuracy);
}

std::unique_ptr<Plant> makePlant(std::shared_ptr<const CartesianController> controller, const PlantOptions& options,
                                 double accuracy) {
  if (options.model == PlantModel::Reduced) return std::make_unique<ReducedPlant>(controller, options.reduced);
  SimbodyPlantOptions simbody = options.simbody;
  simbody.integrator = resolvedIntegrator(options, *controller, accuracy);
  return std::make_unique<SimbodyPlant>(controller, simbody);
}

}  // namespace cddr
