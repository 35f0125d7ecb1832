// Choosing a patch-depth regressor by name and loading one by the `type` key of its model
// map (see regressor.h, linear_regressor.h, calibrated_least_squares.h).
#pragma once

#include <memory>
#include <string>

#include "thicket/core/enum_names.h"
#include "thicket/perception/calibrated_least_squares.h"
#include "thicket/perception/linear_regressor.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

// Names: linear, cls (also the `type` text of a regressor's model map, Regressor::type()).
enum class RegressorKind { kLinear, kCls };
const core::EnumNames<RegressorKind>& enum_names(RegressorKind);

struct RegressorOptions {
  RegressorKind kind = RegressorKind::kCls;  // linear (ridge baseline) or cls (calibrated LS)
  RidgeOptions linear;                       // options of the linear baseline
  ClsOptions cls;                            // options of calibrated least squares
};

// Registers prefix.kind, prefix.linear.* and prefix.cls.*.
void describe(core::ConfigSchema& schema, const std::string& prefix, RegressorOptions& opts);

// An unfitted regressor of opts.kind.
std::unique_ptr<Regressor> make_regressor(const RegressorOptions& opts);

// The regressor stored in a model map (Regressor::write), of the type its `type` key names.
std::unique_ptr<Regressor> read_regressor(const cv::FileNode& node);

}  // namespace thicket::perception
