#include "thicket/stack/vehicle_config.h"

#include <filesystem>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::stack {

VehicleConfig load_vehicle_config(const std::string& path) {
  VehicleConfig c;
  core::ConfigSchema schema;
  describe(schema, "stack", c.stack);
  planning::describe(schema, "planning.library", c.library);
  perception::describe(schema, "perception", c.features);
  core::describe(schema, "render.front_camera", c.front_camera);
  core::describe(schema, "render.down_camera", c.down_camera);
  if (!path.empty()) schema.load_file(path);
  schema.validate();
  return c;
}

std::unique_ptr<FlightStack> make_flight_stack(const VehicleConfig& config,
                                               const std::string& model_path) {
  std::shared_ptr<const perception::DepthPredictor> predictor;
  if (config.stack.perception == PerceptionMode::kMonocular) {
    if (model_path.empty() || !std::filesystem::is_regular_file(model_path)) {
      throw core::InputError(
          (model_path.empty() ? std::string("no depth model given")
                              : model_path + ": no such file") +
          ": monocular perception needs a depth model file (thicket depth train)");
    }
    predictor = std::make_shared<const perception::DepthPredictor>(
        perception::DepthModel::load(model_path), config.features);
  }
  return std::make_unique<FlightStack>(config.stack,
                                       planning::TrajectoryLibrary::build(config.library),
                                       core::PinholeCamera(config.down_camera), predictor);
}

}  // namespace thicket::stack
