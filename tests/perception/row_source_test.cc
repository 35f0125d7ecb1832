// Fits from sources of rows (row_source.h) against the same fits in memory: a source hands
// its rows over in blocks of any size, so the regressors must give the same model whatever
// the blocks (up to the order of float sums).
#include "thicket/perception/row_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "thicket/core/errors.h"
#include "thicket/perception/calibrated_least_squares.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/linear_regressor.h"
#include "thicket/perception/standardizer.h"

namespace thicket::perception {
namespace {

// Rows of a matrix in blocks of the sizes given (cycled), empty ones included; counts passes.
class UnevenRows final : public RowSource {
 public:
  UnevenRows(const RowMatrixXf& x, std::vector<Eigen::Index> sizes)
      : x_(x), sizes_(std::move(sizes)) {}
  Eigen::Index rows() const override { return x_.rows(); }
  Eigen::Index cols() const override { return x_.cols(); }
  void for_each_block(const RowBlockFunction& f) const override {
    ++passes;
    std::size_t i = 0;
    for (Eigen::Index r0 = 0; r0 < x_.rows();) {
      const Eigen::Index n = std::min(sizes_[i++ % sizes_.size()], x_.rows() - r0);
      f(r0, x_.middleRows(r0, n));
      r0 += n;
    }
  }
  mutable int passes = 0;

 private:
  const RowMatrixXf& x_;
  std::vector<Eigen::Index> sizes_;
};

// Features of varied means and scales; target a non-linear function of a projection + noise.
void make_rows(int n, int d, std::uint64_t seed, RowMatrixXf& x, Eigen::VectorXf& y) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  x.resize(n, d);
  y.resize(n);
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int j = 0; j < d; ++j) {
      const double v = 10.0 * j + (0.5 + j % 3) * g(rng);
      x(i, j) = static_cast<float>(v);
      s += (v - 10.0 * j) / (0.5 + j % 3) * (j % 2 ? 0.3 : -0.2);
    }
    y[i] = static_cast<float>(std::exp(0.7 * s) + 0.05 * g(rng));
  }
}

const std::vector<Eigen::Index> kUneven{1, 700, 0, 3333, 17, 2048, 5};

TEST(RowSource, MatrixRowsAndRangesHandOverEveryRowOnceInOrder) {
  RowMatrixXf x;
  Eigen::VectorXf y;
  make_rows(5000, 4, 1, x, y);
  const MatrixRows all(x, 1000);
  int blocks = 0;
  all.for_each_block([&](Eigen::Index r0, FeatureRows b) {
    EXPECT_EQ(r0, 1000 * blocks++);
    EXPECT_EQ(b.rows(), 1000);
  });
  EXPECT_EQ(blocks, 5);
  EXPECT_EQ(collect_rows(all), x);
  const UnevenRows uneven(x, kUneven);
  const RowRange range(uneven, 698, 4100);
  EXPECT_EQ(range.rows(), 4100 - 698);
  EXPECT_EQ(collect_rows(range), x.middleRows(698, 4100 - 698));
  EXPECT_EQ(RowRange(uneven, 10, 10).rows(), 0);
  EXPECT_THROW(RowRange(uneven, 10, 5001), core::InputError);
}

TEST(RowSource, StandardizerOfBlocksEqualsTheWholeMatrix) {
  RowMatrixXf x;
  Eigen::VectorXf y;
  make_rows(9000, 7, 2, x, y);
  const Standardizer a = Standardizer::fit(x);
  const Standardizer b = Standardizer::fit(UnevenRows(x, kUneven));
  for (int j = 0; j < 7; ++j) {
    const Eigen::VectorXd col = x.col(j).cast<double>();
    const double mean = col.mean();
    const double sd = std::sqrt((col.array() - mean).square().mean());
    EXPECT_NEAR(a.mean()[j], mean, 1e-12 * std::abs(mean) + 1e-12) << j;
    EXPECT_NEAR(b.mean()[j], mean, 1e-12 * std::abs(mean) + 1e-12) << j;
    EXPECT_NEAR(a.scale()[j], sd, 1e-10 * sd) << j;
    EXPECT_NEAR(b.scale()[j], sd, 1e-10 * sd) << j;
  }
}

TEST(RowSource, ANonFiniteValueIsNamedByItsRowInTheSource) {
  RowMatrixXf x;
  Eigen::VectorXf y;
  make_rows(3000, 3, 3, x, y);
  x(2500, 1) = std::numeric_limits<float>::quiet_NaN();
  try {
    Standardizer::fit(UnevenRows(x, kUneven));
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 2500 column 1"), std::string::npos) << e.what();
  }
  CalibratedLeastSquares cls;
  const Eigen::VectorXf no_y(0);
  const RowMatrixXf none(0, 3);
  try {
    cls.fit(UnevenRows(x, kUneven), y, MatrixRows(none), no_y);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("training features: row 2500 column 1"), std::string::npos)
        << e.what();
  }
}

TEST(RowSource, LinearAndClsFromUnevenBlocksEqualTheInMemoryFits) {
  RowMatrixXf x, x_val;
  Eigen::VectorXf y, y_val;
  make_rows(12000, 9, 4, x, y);
  make_rows(3000, 9, 5, x_val, y_val);
  const UnevenRows src(x, kUneven), src_val(x_val, {999, 1, 250});

  LinearRegressor ridge_mem, ridge_src;
  const FitReport rm = ridge_mem.fit(x, y, x_val, y_val);
  const FitReport rs = ridge_src.fit(src, y, src_val, y_val);
  EXPECT_NEAR(rs.validation_rmse, rm.validation_rmse, 1e-6 * rm.validation_rmse);
  for (int j = 0; j < 9; ++j) EXPECT_NEAR(ridge_src.weights()[j], ridge_mem.weights()[j], 1e-6);
  EXPECT_NEAR(ridge_src.intercept(), ridge_mem.intercept(), 1e-9);

  ClsOptions o;
  o.max_iterations = 8;
  o.patience = 8;
  CalibratedLeastSquares cls_mem(o), cls_src(o);
  const FitReport cm = cls_mem.fit(x, y, x_val, y_val);
  src.passes = 0;
  src_val.passes = 0;
  const FitReport cs = cls_src.fit(src, y, src_val, y_val);
  ASSERT_EQ(cs.iterations.size(), cm.iterations.size());
  EXPECT_GT(cm.iterations.size(), 2u);  // the comparison covers several stages
  EXPECT_EQ(cs.kept_iterations, cm.kept_iterations);
  for (std::size_t t = 0; t < cm.iterations.size(); ++t) {
    EXPECT_NEAR(cs.iterations[t].train_rmse, cm.iterations[t].train_rmse,
                1e-5 * cm.iterations[t].train_rmse)
        << t;
    EXPECT_NEAR(cs.iterations[t].validation_rmse, cm.iterations[t].validation_rmse,
                1e-5 * cm.iterations[t].validation_rmse)
        << t;
  }
  const Eigen::VectorXf pm = cls_mem.predict(x_val), ps = cls_src.predict(src_val);
  EXPECT_LT((pm - ps).cwiseAbs().maxCoeff(), 1e-4 * pm.cwiseAbs().maxCoeff());
  // Passes over the training rows: the finiteness check, the standardisation, the normal
  // equations, then per stage one for the predictions and one for the next right-hand side.
  EXPECT_LE(src.passes, 3 + 2 * static_cast<int>(cs.iterations.size()));
  EXPECT_LE(src_val.passes, 1 + static_cast<int>(cs.iterations.size()) + 1);
}

TEST(RowSource, ClsCarvesItsHeldOutTailFromASource) {
  RowMatrixXf x;
  Eigen::VectorXf y;
  make_rows(10000, 5, 6, x, y);
  CalibratedLeastSquares a, b;
  const RowMatrixXf none(0, 5);
  const Eigen::VectorXf no_y(0);
  const FitReport ra = a.fit(x, y);
  const FitReport rb = b.fit(UnevenRows(x, kUneven), y, MatrixRows(none), no_y);
  EXPECT_TRUE(rb.validation_carved);
  EXPECT_EQ(rb.train_rows, ra.train_rows);
  EXPECT_EQ(rb.kept_iterations, ra.kept_iterations);
  EXPECT_NEAR(rb.validation_rmse, ra.validation_rmse, 1e-5 * ra.validation_rmse);
}

TEST(RowSource, DepthModelFromSourcesEqualsTheInMemoryModel) {
  RowMatrixXf x, x_val;
  Eigen::VectorXf y, y_val;
  make_rows(6000, 4, 7, x, y);
  make_rows(2000, 4, 8, x_val, y_val);
  y = y.array().abs() + 0.6f;
  y_val = y_val.array().abs() + 0.6f;
  FeatureLayout layout;
  layout.width_px = 10;
  layout.height_px = 10;
  layout.patch_px = 10;
  layout.groups = {{"flow", 0, 4}};
  DepthModelOptions o;
  o.regressor.kind = RegressorKind::kCls;
  const DepthModel a = DepthModel::train(layout, x, y, x_val, y_val, o, nullptr);
  const DepthModel b = DepthModel::train(layout, UnevenRows(x, kUneven), y,
                                         UnevenRows(x_val, {77, 3000}), y_val, o, nullptr);
  const Interpretations ia = a.interpret_rows(x_val);
  const Interpretations ib = b.interpret_rows(UnevenRows(x_val, kUneven));
  EXPECT_LT((ia.nominal - ib.nominal).cwiseAbs().maxCoeff(), 1e-3);
  // The LUT is built from the same held-out predictions: its bins agree.
  for (int k = 0; k < a.lut().bin_count(); ++k) {
    EXPECT_NEAR(a.lut().near(k), b.lut().near(k), 1e-3) << k;
    EXPECT_NEAR(a.lut().far(k), b.lut().far(k), 1e-3) << k;
  }
}

}  // namespace
}  // namespace thicket::perception
