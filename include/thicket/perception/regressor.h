// The interface of the patch-depth regressors (Dey, Shankar, Zeng et al., "Vision and Learning
// for Deliberative Monocular Cluttered Flight", sec. "Monocular Depth Prediction"): a ridge
// linear baseline (linear_regressor.h) and calibrated least squares (Agarwal, Kakade,
// Karampatziakis, Song, Valiant 2013, "Least squares revisited", Algorithm 2;
// calibrated_least_squares.h). They regress whatever target they are given (metres or log
// depth is the caller's choice); a fitted model holds its standardisation.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/perception/row_source.h"
#include "thicket/perception/standardizer.h"

namespace thicket::perception {

// The loss after one iteration (stage) of a fit; the linear baseline has one.
struct IterationLoss {
  int iteration = 0;                                                  // 1-based stage count
  double train_rmse = 0.0;                                            // on the rows fitted
  double validation_rmse = std::numeric_limits<double>::quiet_NaN();  // NaN: no validation
};

// What a fit did, for the command line to print.
struct FitReport {
  std::string type;                       // "linear" or "cls"
  int feature_count = 0;                  // columns of the feature rows
  int train_rows = 0;                     // rows the model was fitted on
  int validation_rows = 0;                // held-out rows (0: none)
  bool validation_carved = false;         // the held-out rows were the tail of the training rows
  std::vector<IterationLoss> iterations;  // every iteration run, in order
  int kept_iterations = 0;                // stages the model keeps (the best on validation)
  double train_rmse = 0.0;                // of the kept model
  double validation_rmse = std::numeric_limits<double>::quiet_NaN();  // of the kept model
  std::string stop_reason;                                            // why the iterations stopped
  double gram_s = 0.0;   // wall time of standardisation and normal equations
  double total_s = 0.0;  // wall time of the whole fit
};

// Called after every iteration of a fit (progress output).
using IterationCallback = std::function<void(const IterationLoss&)>;

class Regressor {
 public:
  virtual ~Regressor() = default;

  // "linear" or "cls": the `type` key of the model file.
  virtual std::string type() const = 0;

  // Fits on (x, y); (x_val, y_val) is the held-out split (0 rows: none; CLS then carves
  // one out of the training rows when its options ask for it). Checks the input first:
  // no rows, y of another length, validation with other columns, or a non-finite value is
  // a core::InputError. Refitting replaces the model.
  FitReport fit(FeatureRows x, TargetVector y, FeatureRows x_val, TargetVector y_val,
                const IterationCallback& on_iteration = {});
  FitReport fit(FeatureRows x, TargetVector y, const IterationCallback& on_iteration = {});
  // The same fit from sources of rows, which it passes over a few times (the standardisation,
  // the normal equations, then per iteration the predictions of x and x_val and, for CLS, the
  // next right-hand side), holding only blocks of rows and per-row vectors of predictions:
  // memory does not grow with the features of the rows. Equal to the in-memory fit up to the
  // order of float sums. The finiteness check is one more pass over both sources.
  FitReport fit(const RowSource& x, TargetVector y, const RowSource& x_val, TargetVector y_val,
                const IterationCallback& on_iteration = {});

  bool fitted() const { return feature_count() > 0; }
  // Columns the model was fitted on (0 before fit or read).
  int feature_count() const { return standardizer_.feature_count(); }
  const Standardizer& standardizer() const { return standardizer_; }

  // One prediction per row. Throws core::InputError before fit, or when the column count
  // differs from feature_count() ("expected N features, got M").
  Eigen::VectorXf predict(FeatureRows x) const;
  Eigen::VectorXf predict(const RowSource& x) const;  // block by block

  // A map `name` in the open FileStorage: type, format_version, feature_count, the
  // standardisation and the type's parameters.
  virtual void write(cv::FileStorage& fs, const std::string& name) const = 0;
  // Replaces the model by the map `node`. A node that is not a map, of another type or
  // format version, with a missing key or inconsistent sizes is a core::InputError.
  virtual void read(const cv::FileNode& node) = 0;

 protected:
  // Called with checked input (sizes, finite values).
  virtual FitReport do_fit(const RowSource& x, TargetVector y, const RowSource& x_val,
                           TargetVector y_val, const IterationCallback& on_iteration) = 0;
  // Called with rows already checked against feature_count().
  virtual Eigen::VectorXf do_predict(FeatureRows x) const = 0;

  Standardizer standardizer_;

 private:
  // Checks everything but the finiteness of the features, then fits.
  FitReport fit_checked(const RowSource& x, TargetVector y, const RowSource& x_val,
                        TargetVector y_val, const IterationCallback& on_iteration);
};

// The `type` key of a model map written by Regressor::write (core::InputError when absent).
std::string regressor_type(const cv::FileNode& node);

}  // namespace thicket::perception
