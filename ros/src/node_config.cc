#include "node_config.h"

#include "thicket/core/config.h"

namespace thicket::ros1 {

NodeConfig load_node_config(const std::string& path) {
  NodeConfig c;
  core::ConfigSchema schema;
  stack::describe(schema, "stack", c.stack);
  planning::describe(schema, "planning.library", c.library);
  perception::describe(schema, "perception", c.features);
  core::describe(schema, "render.front_camera", c.front_camera);
  core::describe(schema, "render.down_camera", c.down_camera);
  if (!path.empty()) schema.load_file(path);
  schema.validate();
  return c;
}

}  // namespace thicket::ros1
