#include "thicket/perception/regressor_factory.h"

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, RegressorOptions& o) {
  s.add(p + ".kind", &o.kind, "",
        "patch-depth regressor: linear (ridge) or cls (calibrated least squares)")
      .one_of({"linear", "cls"});
  describe(s, p + ".linear", o.linear);
  describe(s, p + ".cls", o.cls);
}

std::unique_ptr<Regressor> make_regressor(const RegressorOptions& o) {
  if (o.kind == "linear") return std::make_unique<LinearRegressor>(o.linear);
  if (o.kind == "cls") return std::make_unique<CalibratedLeastSquares>(o.cls);
  throw core::InputError("regressor: unknown kind '" + o.kind + "' (linear or cls)");
}

std::unique_ptr<Regressor> read_regressor(const cv::FileNode& node) {
  const std::string t = regressor_type(node);
  std::unique_ptr<Regressor> r;
  if (t == "linear") {
    r = std::make_unique<LinearRegressor>();
  } else if (t == "cls") {
    r = std::make_unique<CalibratedLeastSquares>();
  } else {
    throw core::InputError("regressor: unknown type '" + t + "' in the model (linear or cls)");
  }
  r->read(node);
  return r;
}

}  // namespace thicket::perception
