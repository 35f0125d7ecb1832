#include "thicket/stack/vehicle_config.h"

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::stack {

namespace {

// The schema of a vehicle's configuration, bound to `c`, loaded from `path` and validated.
void load_into(VehicleConfig& c, core::ConfigSchema& schema, const std::string& path) {
  describe(schema, "stack", c.stack);
  planning::describe(schema, "planning.library", c.library);
  perception::describe(schema, "perception", c.features);
  core::describe(schema, "render.front_camera", c.front_camera);
  core::describe(schema, "render.down_camera", c.down_camera);
  if (!path.empty()) schema.load_file(path);
  schema.validate();
}

}  // namespace

VehicleConfig load_vehicle_config(const std::string& path) {
  VehicleConfig c;
  core::ConfigSchema schema;
  load_into(c, schema, path);
  return c;
}

std::string vehicle_config_yaml(const std::string& path) {
  VehicleConfig c;
  core::ConfigSchema schema;
  load_into(c, schema, path);
  return schema.dump_yaml();
}

std::unique_ptr<FlightStack> make_flight_stack(const VehicleConfig& config,
                                               PerceptionMode perception, PoseSource pose,
                                               const std::string& model_path) {
  FlightStackOptions opts = config.stack;
  opts.perception = perception;
  opts.pose = pose;
  std::shared_ptr<const perception::DepthPredictor> predictor;
  if (perception == PerceptionMode::kMonocular) {
    if (model_path.empty()) {
      throw core::InputError(
          "no depth model given: monocular perception needs one (thicket depth train)");
    }
    perception::DepthModel model = perception::DepthModel::load(model_path);  // names the file
    const perception::FeatureLayout& layout = model.layout();
    const core::CameraOptions& cam = config.front_camera;
    if (layout.width_px != cam.width_px || layout.height_px != cam.height_px) {
      throw core::InputError(model_path + ": trained on " + std::to_string(layout.width_px) + "x" +
                             std::to_string(layout.height_px) +
                             " images, the front camera (render.front_camera) gives " +
                             std::to_string(cam.width_px) + "x" + std::to_string(cam.height_px));
    }
    try {
      predictor =
          std::make_shared<const perception::DepthPredictor>(std::move(model), config.features);
    } catch (const core::InputError& e) {
      throw core::InputError(model_path + ": " + e.what());
    }
  }
  return std::make_unique<FlightStack>(opts, planning::TrajectoryLibrary::build(config.library),
                                       core::PinholeCamera(config.down_camera), predictor);
}

}  // namespace thicket::stack
