// Choosing a patch-depth regressor by name and loading one by the `type` key of its model
// map (see regressor.h, linear_regressor.h, calibrated_least_squares.h).
#pragma once

#include <memory>
#include <string>

#include "thicket/perception/calibrated_least_squares.h"
#include "thicket/perception/linear_regressor.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct RegressorOptions {
  std::string kind = "cls";  // linear (ridge baseline) or cls (calibrated least squares)
  RidgeOptions linear;       // options of the linear baseline
  ClsOptions cls;            // options of calibrated least squares
};

// Registers prefix.kind, prefix.linear.* and prefix.cls.*.
void describe(core::ConfigSchema& schema, const std::string& prefix, RegressorOptions& opts);

// An unfitted regressor of opts.kind (core::InputError for an unknown kind).
std::unique_ptr<Regressor> make_regressor(const RegressorOptions& opts);

// The regressor stored in a model map (Regressor::write), of the type its `type` key names.
std::unique_ptr<Regressor> read_regressor(const cv::FileNode& node);

}  // namespace thicket::perception
