#include "thicket/perception/regressor_factory.h"

#include <algorithm>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

const core::EnumNames<RegressorKind>& enum_names(RegressorKind) {
  static const core::EnumNames<RegressorKind> names{{"linear", RegressorKind::kLinear},
                                                    {"cls", RegressorKind::kCls}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, RegressorOptions& o) {
  s.add_enum(p + ".kind", &o.kind,
             "patch-depth regressor: linear (ridge) or cls (calibrated least squares)");
  describe(s, p + ".linear", o.linear);
  describe(s, p + ".cls", o.cls);
}

std::unique_ptr<Regressor> make_regressor(const RegressorOptions& o) {
  core::validate(o, "perception.depth.regressor");
  switch (o.kind) {
    case RegressorKind::kLinear:
      return std::make_unique<LinearRegressor>(o.linear);
    case RegressorKind::kCls:
      return std::make_unique<CalibratedLeastSquares>(o.cls);
  }
  throw core::InputError("perception.depth.regressor.kind: not linear or cls");
}

std::unique_ptr<Regressor> read_regressor(const cv::FileNode& node) {
  const std::string t = regressor_type(node);
  std::unique_ptr<Regressor> r;
  const auto& names = enum_names(RegressorKind{});
  const auto named =
      std::find_if(names.begin(), names.end(), [&t](const auto& n) { return n.first == t; });
  if (named == names.end()) {
    throw core::InputError("regressor: unknown type '" + t + "' in the model (" +
                           core::joined_names(names) + ")");
  }
  switch (named->second) {
    case RegressorKind::kLinear:
      r = std::make_unique<LinearRegressor>();
      break;
    case RegressorKind::kCls:
      r = std::make_unique<CalibratedLeastSquares>();
      break;
  }
  r->read(node);
  return r;
}

}  // namespace thicket::perception
