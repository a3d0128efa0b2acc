// The two plants behind one choice: the Simbody model (simbody_plant.hpp)
// and the paper's reduced model (reduced_plant.hpp), with the options of
// each, so that a caller picks a plant as a value.
#pragma once

#include "cddr/reduced_plant.hpp"
#include "cddr/simbody_plant.hpp"

#include <memory>
#include <optional>

namespace cddr {

enum class PlantModel {
  Simbody,  ///< SimbodyPlant: unilateral cables, pulleys as bodies (the high-fidelity plant)
  Reduced   ///< ReducedPlant: eq. (11) with N, bilateral cables (the paper's own model)
};

struct PlantOptions {
  PlantModel model = PlantModel::Simbody;
  /// The Simbody plant's options; its `integrator` is used when
  /// `integrator` below is set, else recommendedIntegrator() decides.
  SimbodyPlantOptions simbody;
  ReducedPlantOptions reduced;
  /// The Simbody plant's integrator; none: recommendedIntegrator() for the
  /// controller's rate and the run's accuracy.
  std::optional<SimbodyIntegrator> integrator;
};

/// The cheapest of Simbody's integrators within 1e-6 m of a tight reference
/// on the paper's cases (README, "Integrators"; bench_integrators.cpp):
/// RungeKutta3 when control ticks at 1 kHz or faster bound its steps to
/// 1 ms and the accuracy is 1e-6 or looser (3 evaluations a step against
/// Merson's 5: 3237 against 5044 per simulated second at 1e-6, both within
/// 4 nm of the reference), else RungeKuttaMerson (at 500 Hz already the
/// cheaper: 2546 against 2802; at 1e-7 RK3's own steps are shorter than
/// 1 ms: 5867 against 5044). rate_hz 0 is continuous control.
SimbodyIntegrator recommendedIntegrator(double control_rate_hz, double accuracy);

/// The Simbody integrator `options` runs with for `controller` at `accuracy`.
SimbodyIntegrator resolvedIntegrator(const PlantOptions& options, const CartesianController& controller,
                                     double accuracy);

/// The plant of `options.model` driven by `controller` (the integrator
/// resolved as above). Throws std::invalid_argument from the plants'
/// constructors.
std::unique_ptr<Plant> makePlant(std::shared_ptr<const CartesianController> controller, const PlantOptions& options,
                                 double accuracy);

}  // namespace cddr
