#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/perception/calibrated_least_squares.h"
#include "thicket/perception/linear_regressor.h"
#include "thicket/perception/regressor_factory.h"
#include "thicket/perception/standardizer.h"

namespace thicket::perception {
namespace {

struct Problem {
  RowMatrixXf x, x_val;
  Eigen::VectorXf y, y_val;
};

// Gaussian features (with varied means and scales), target f(x . w) + noise.
template <class F>
Problem make_problem(int n, int n_val, int d, double noise, std::uint64_t seed, F f) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::VectorXd w(d), mean(d), scale(d);
  for (int j = 0; j < d; ++j) {
    mean[j] = 3.0 * g(rng);
    scale[j] = 0.5 + j % 4;
    w[j] = g(rng) / std::sqrt(static_cast<double>(d)) / scale[j];
  }
  const auto fill = [&](int rows, RowMatrixXf& x, Eigen::VectorXf& y) {
    x.resize(rows, d);
    y.resize(rows);
    for (int i = 0; i < rows; ++i) {
      double s = 0.0;
      for (int j = 0; j < d; ++j) {
        const double v = mean[j] + scale[j] * g(rng);
        x(i, j) = static_cast<float>(v);
        s += (v - mean[j]) * w[j];
      }
      y[i] = static_cast<float>(f(s) + noise * g(rng));
    }
  };
  Problem p;
  fill(n, p.x, p.y);
  fill(n_val, p.x_val, p.y_val);
  return p;
}

double rmse(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  return std::sqrt((a - b).cast<double>().squaredNorm() / static_cast<double>(a.size()));
}

std::string to_yaml(const Regressor& r) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  r.write(fs, "model");
  return fs.releaseAndGetString();
}

cv::FileStorage from_yaml(const std::string& text) {
  return cv::FileStorage(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
}

TEST(Standardizer, MeanScaleAndConstantColumns) {
  RowMatrixXf x(4, 3);
  x << 1, 5, 7,  //
      2, 5, -1,  //
      3, 5, 7,   //
      4, 5, -1;
  const Standardizer s = Standardizer::fit(x);
  EXPECT_DOUBLE_EQ(s.mean()[0], 2.5);
  EXPECT_DOUBLE_EQ(s.scale()[0], std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.mean()[1], 5.0);
  EXPECT_DOUBLE_EQ(s.scale()[1], 1.0);  // constant column
  EXPECT_DOUBLE_EQ(s.mean()[2], 3.0);
  EXPECT_DOUBLE_EQ(s.scale()[2], 4.0);
  const RowMatrixXf z = s.transform(x);
  EXPECT_FLOAT_EQ(z(0, 2), 1.0f);
  EXPECT_FLOAT_EQ(z(1, 2), -1.0f);
  EXPECT_EQ(z(2, 1), 0.0f);
  EXPECT_THROW(s.transform(RowMatrixXf(2, 4)), core::InputError);
  RowMatrixXf bad = x;
  bad(2, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(Standardizer::fit(bad), core::InputError);
}

TEST(FeatureRows, ViewsOfOpenCvMatrices) {
  cv::Mat m(6, 5, CV_32F);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 5; ++c) m.at<float>(r, c) = static_cast<float>(10 * r + c);
  const cv::Mat roi = m(cv::Rect(1, 2, 3, 4));  // not continuous
  const FeatureMap v = feature_rows(roi);
  ASSERT_EQ(v.rows(), 4);
  ASSERT_EQ(v.cols(), 3);
  EXPECT_EQ(v(0, 0), 21.0f);
  EXPECT_EQ(v(3, 2), 53.0f);
  const FeatureRows ref = v;  // binds without a copy
  EXPECT_EQ(ref.data(), roi.ptr<float>());
  EXPECT_THROW(feature_rows(cv::Mat(2, 2, CV_64F)), core::InputError);
  const cv::Mat col = m.col(0).clone();
  const TargetMap t = target_vector(col);
  ASSERT_EQ(t.size(), 6);
  EXPECT_EQ(t[5], 50.0f);
  EXPECT_THROW(target_vector(m), core::InputError);
}

TEST(LinearRegressor, MatchesHandSolvedRidge) {
  // One feature x = 0..3, y = 2x + 1. Standardised z = (x - 1.5) / sqrt(1.25); sum z^2 = n,
  // so w = 2 sqrt(1.25) / (1 + lambda) and c = mean y = 4:
  // prediction(x) = 4 + 2 (x - 1.5) / (1 + lambda).
  RowMatrixXf x(4, 1);
  x << 0, 1, 2, 3;
  Eigen::VectorXf y(4);
  y << 1, 3, 5, 7;
  RowMatrixXf q(2, 1);
  q << 3.5f, -1.0f;
  LinearRegressor ridge(RidgeOptions{1.0});
  ridge.fit(x, y);
  const Eigen::VectorXf p = ridge.predict(q);
  EXPECT_NEAR(p[0], 6.0, 1e-5);
  EXPECT_NEAR(p[1], 1.5, 1e-5);
  EXPECT_NEAR(ridge.intercept(), 4.0, 1e-12);
  EXPECT_NEAR(ridge.weights()[0], std::sqrt(1.25), 1e-9);

  // Two features, no penalty, exact plane y = 3 a - 2 b + 5 with a constant third column.
  RowMatrixXf x2(5, 3);
  x2 << 0, 0, 9,  //
      1, 0, 9,    //
      0, 1, 9,    //
      2, 3, 9,    //
      -1, 4, 9;
  Eigen::VectorXf y2(5);
  for (int i = 0; i < 5; ++i) y2[i] = 3 * x2(i, 0) - 2 * x2(i, 1) + 5;
  LinearRegressor exact(RidgeOptions{0.0});
  const FitReport r = exact.fit(x2, y2);
  EXPECT_NEAR(r.train_rmse, 0.0, 1e-5);
  RowMatrixXf q2(1, 3);
  q2 << 10, -10, 9;
  EXPECT_NEAR(exact.predict(q2)[0], 55.0, 1e-4);
}

TEST(LinearRegressor, MatchesABruteForceSolutionOverManyBlocks) {
  // 5000 rows span three blocks of the Gram accumulation. Reference: Householder QR of the
  // explicit design [z 1; sqrt(n lambda) I 0] in double.
  const Problem p = make_problem(5000, 0, 8, 0.5, 13, [](double s) { return 3.0 * s - 1.0; });
  const double lambda = 0.01;
  LinearRegressor ridge(RidgeOptions{lambda});
  ridge.fit(p.x, p.y);
  const Standardizer& st = ridge.standardizer();
  const Eigen::MatrixXd z = st.transform(p.x).cast<double>();
  const Eigen::Index n = z.rows(), d = z.cols();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + d, d + 1);
  a.topLeftCorner(n, d) = z;
  a.topRightCorner(n, 1).setOnes();
  a.bottomLeftCorner(d, d).diagonal().setConstant(std::sqrt(n * lambda));
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + d);
  b.head(n) = p.y.cast<double>();
  const Eigen::VectorXd ref = a.householderQr().solve(b);
  for (Eigen::Index j = 0; j < d; ++j) EXPECT_NEAR(ridge.weights()[j], ref[j], 1e-6) << j;
  EXPECT_NEAR(ridge.intercept(), ref[d], 1e-6);
  // The standardisation itself against direct statistics.
  for (Eigen::Index j = 0; j < d; ++j) {
    const Eigen::VectorXd col = p.x.col(j).cast<double>();
    const double mean = col.mean();
    EXPECT_NEAR(st.mean()[j], mean, 1e-9);
    EXPECT_NEAR(st.scale()[j], std::sqrt((col.array() - mean).square().mean()), 1e-9);
  }
}

TEST(CalibratedLeastSquares, FirstStageIsTheRidgeFit) {
  const Problem p = make_problem(3000, 0, 6, 0.1, 17, [](double s) { return std::exp(s); });
  ClsOptions o;
  o.validation_fraction = 0.0;
  o.lambda = 1e-3;
  CalibratedLeastSquares cls(o);
  cls.fit(p.x, p.y);
  LinearRegressor ridge(RidgeOptions{1e-3});
  ridge.fit(p.x, p.y);
  ASSERT_FALSE(cls.stages().empty());
  const auto& first = cls.stages().front();
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(first.weights[j], ridge.weights()[j], 1e-9);
  EXPECT_NEAR(first.intercept, ridge.intercept(), 1e-9);
}

TEST(CalibratedLeastSquares, RecoversANonLinearLinkBetterThanRidge) {
  const Problem p =
      make_problem(20000, 5000, 12, 0.05, 7, [](double s) { return std::exp(0.5 * s); });
  LinearRegressor ridge;
  ridge.fit(p.x, p.y);
  CalibratedLeastSquares cls;
  const FitReport rep = cls.fit(p.x, p.y);
  const double e_ridge = rmse(ridge.predict(p.x_val), p.y_val);
  const double e_cls = rmse(cls.predict(p.x_val), p.y_val);
  std::printf("held-out rmse: ridge %.4f, cls %.4f (%d of %zu stages kept)\n", e_ridge, e_cls,
              rep.kept_iterations, rep.iterations.size());
  EXPECT_LT(e_cls, 0.7 * e_ridge);
  EXPECT_LT(e_cls, 0.07);  // near the noise, 0.05
  EXPECT_TRUE(rep.validation_carved);
  EXPECT_EQ(rep.validation_rows, 2000);
  EXPECT_EQ(rep.train_rows, 18000);
}

TEST(CalibratedLeastSquares, RecoversACubic) {
  const Problem p = make_problem(20000, 5000, 8, 0.1, 11, [](double s) { return s * s * s; });
  LinearRegressor ridge;
  ridge.fit(p.x, p.y);
  CalibratedLeastSquares cls;
  cls.fit(p.x, p.y, p.x_val, p.y_val);
  const double e_ridge = rmse(ridge.predict(p.x_val), p.y_val);
  const double e_cls = rmse(cls.predict(p.x_val), p.y_val);
  std::printf("held-out rmse: ridge %.4f, cls %.4f\n", e_ridge, e_cls);
  EXPECT_LT(e_cls, 0.7 * e_ridge);
  EXPECT_LT(e_cls, 0.15);
}

TEST(CalibratedLeastSquares, NoWorseThanRidgeOnALinearProblem) {
  const Problem p = make_problem(20000, 5000, 20, 0.3, 3, [](double s) { return 2.0 * s + 0.5; });
  LinearRegressor ridge;
  ridge.fit(p.x, p.y);
  CalibratedLeastSquares cls;
  cls.fit(p.x, p.y);
  const double e_ridge = rmse(ridge.predict(p.x_val), p.y_val);
  const double e_cls = rmse(cls.predict(p.x_val), p.y_val);
  EXPECT_LT(e_cls, 1.01 * e_ridge);
  EXPECT_NEAR(e_ridge, 0.3, 0.02);  // the noise
}

TEST(CalibratedLeastSquares, TrainingLossNeverRisesAndTheBestStageIsKept) {
  const Problem p = make_problem(5000, 2000, 6, 0.1, 5, [](double s) { return std::tanh(2 * s); });
  ClsOptions o;
  o.max_iterations = 15;
  o.patience = 15;
  o.min_improvement = 0.0;
  CalibratedLeastSquares cls(o);
  std::vector<IterationLoss> seen;
  const FitReport r =
      cls.fit(p.x, p.y, p.x_val, p.y_val, [&](const IterationLoss& l) { seen.push_back(l); });
  ASSERT_EQ(seen.size(), r.iterations.size());
  ASSERT_GE(r.iterations.size(), 2u);
  double best_val = r.iterations[0].validation_rmse;
  int best_t = 1;
  for (std::size_t i = 1; i < r.iterations.size(); ++i) {
    EXPECT_LE(r.iterations[i].train_rmse, r.iterations[i - 1].train_rmse * (1 + 1e-9));
    if (r.iterations[i].validation_rmse < best_val) {
      best_val = r.iterations[i].validation_rmse;
      best_t = r.iterations[i].iteration;
    }
  }
  EXPECT_EQ(r.kept_iterations, best_t);
  EXPECT_EQ(static_cast<int>(cls.stages().size()), best_t);
  EXPECT_DOUBLE_EQ(r.validation_rmse, best_val);
  // The kept model replays to the reported held-out loss.
  EXPECT_NEAR(rmse(cls.predict(p.x_val), p.y_val), best_val, 1e-5);
}

TEST(CalibratedLeastSquares, StopsWhenTheHeldOutLossStopsFalling) {
  const Problem p = make_problem(3000, 3000, 4, 0.2, 9, [](double s) { return 1.5 * s; });
  ClsOptions o;
  o.max_iterations = 200;
  o.patience = 2;
  CalibratedLeastSquares cls(o);
  const FitReport r = cls.fit(p.x, p.y, p.x_val, p.y_val);
  EXPECT_LT(r.iterations.size(), 200u);
  EXPECT_EQ(r.stop_reason, "held-out loss stopped falling");
  EXPECT_LE(r.kept_iterations, static_cast<int>(r.iterations.size()) - o.patience + 1);
}

TEST(CalibratedLeastSquares, LinkIsATangentLineOutsideTheTrainingRange) {
  CalibratedLeastSquares::Stage st;
  st.link_center = 1.0;
  st.link_scale = 2.0;
  st.link_lo = -1.0;
  st.link_hi = 1.0;
  st.link_coeffs = Eigen::Vector4d(0.5, 1.0, 0.0, 1.0);  // g(u) = 0.5 + u + u^3
  EXPECT_DOUBLE_EQ(CalibratedLeastSquares::apply_link(st, 2.0), 0.5 + 0.5 + 0.125);
  // u = 3 > hi: g(1) + g'(1) (3 - 1) = 2.5 + 4 * 2.
  EXPECT_DOUBLE_EQ(CalibratedLeastSquares::apply_link(st, 7.0), 10.5);
  // u = -2 < lo: g(-1) + g'(-1) (-2 + 1) = -1.5 - 4.
  EXPECT_DOUBLE_EQ(CalibratedLeastSquares::apply_link(st, -3.0), -5.5);
}

TEST(Regressors, ConstantFeaturesPredictTheMean) {
  RowMatrixXf x = RowMatrixXf::Constant(200, 3, 2.5f);
  Eigen::VectorXf y(200);
  for (int i = 0; i < 200; ++i) y[i] = static_cast<float>(i % 10);  // mean 4.5
  for (const std::string kind : {"linear", "cls"}) {
    RegressorOptions o;
    o.kind = core::enum_from_name<RegressorKind>(kind, "kind");
    auto model = make_regressor(o);
    model->fit(x, y);
    const Eigen::VectorXf p = model->predict(RowMatrixXf::Constant(4, 3, 2.5f));
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(p[i], 4.5, 1e-4) << kind;
  }
}

TEST(Regressors, SameDataGiveIdenticalModels) {
  const Problem p = make_problem(4000, 1000, 10, 0.1, 21, [](double s) { return std::exp(s); });
  for (const std::string kind : {"linear", "cls"}) {
    RegressorOptions o;
    o.kind = core::enum_from_name<RegressorKind>(kind, "kind");
    auto a = make_regressor(o), b = make_regressor(o);
    const FitReport ra = a->fit(p.x, p.y), rb = b->fit(p.x, p.y);
    ASSERT_EQ(ra.iterations.size(), rb.iterations.size()) << kind;
    for (std::size_t i = 0; i < ra.iterations.size(); ++i) {
      EXPECT_EQ(ra.iterations[i].train_rmse, rb.iterations[i].train_rmse) << kind;
    }
    const Eigen::VectorXf pa = a->predict(p.x_val), pb = b->predict(p.x_val);
    EXPECT_TRUE((pa.array() == pb.array()).all()) << kind;
    EXPECT_EQ(to_yaml(*a), to_yaml(*b)) << kind;
  }
}

TEST(Regressors, SaveAndLoadGiveIdenticalPredictions) {
  const Problem p = make_problem(4000, 1000, 10, 0.1, 4, [](double s) { return std::exp(s); });
  for (const std::string kind : {"linear", "cls"}) {
    RegressorOptions o;
    o.kind = core::enum_from_name<RegressorKind>(kind, "kind");
    auto model = make_regressor(o);
    model->fit(p.x, p.y);
    const std::string text = to_yaml(*model);
    cv::FileStorage fs = from_yaml(text);
    auto loaded = read_regressor(fs["model"]);
    EXPECT_EQ(loaded->type(), kind);
    EXPECT_EQ(loaded->feature_count(), 10);
    const Eigen::VectorXf a = model->predict(p.x_val), b = loaded->predict(p.x_val);
    EXPECT_TRUE((a.array() == b.array()).all()) << kind;
    EXPECT_EQ(to_yaml(*loaded), text) << kind;
  }
}

TEST(Regressors, WrongColumnCountIsAnInputError) {
  const Problem p = make_problem(500, 10, 10, 0.1, 2, [](double s) { return s; });
  CalibratedLeastSquares cls;
  EXPECT_THROW(cls.predict(p.x), core::InputError);  // before fit
  cls.fit(p.x, p.y);
  try {
    cls.predict(RowMatrixXf::Zero(3, 9));
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 10 features per row, got 9"), std::string::npos)
        << e.what();
  }
  // Bad training input.
  LinearRegressor ridge;
  EXPECT_THROW(ridge.fit(p.x, p.y.head(100)), core::InputError);
  EXPECT_THROW(ridge.fit(p.x, p.y, RowMatrixXf::Zero(5, 9), Eigen::VectorXf::Zero(5)),
               core::InputError);
  RowMatrixXf bad = p.x;
  bad(7, 3) = std::numeric_limits<float>::infinity();
  try {
    ridge.fit(bad, p.y);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 7 column 3"), std::string::npos) << e.what();
  }
}

TEST(Regressors, BrokenModelFilesAreInputErrors) {
  const Problem p = make_problem(500, 10, 4, 0.1, 2, [](double s) { return s; });
  CalibratedLeastSquares cls;
  cls.fit(p.x, p.y);
  const std::string text = to_yaml(cls);
  const auto without = [&](const std::string& key) {
    std::string t = text;
    const auto at = t.find("   " + key + ":");
    EXPECT_NE(at, std::string::npos) << key;
    t.replace(at + 3, key.size(), "renamed_" + key);
    return t;
  };
  for (const std::string key : {"weights", "link_coeffs", "stage_count", "format_version"}) {
    cv::FileStorage fs = from_yaml(without(key));
    CalibratedLeastSquares r;
    try {
      r.read(fs["model"]);
      FAIL() << key;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("missing key '" + key + "'"), std::string::npos)
          << e.what();
    }
  }
  cv::FileStorage fs = from_yaml(text);
  LinearRegressor wrong_type;
  EXPECT_THROW(wrong_type.read(fs["model"]), core::InputError);
  EXPECT_THROW(read_regressor(fs["nothing"]), core::InputError);
  std::string newer = text;
  newer.replace(newer.find("format_version: 1"), 17, "format_version: 2");
  cv::FileStorage fs2 = from_yaml(newer);
  EXPECT_THROW(read_regressor(fs2["model"]), core::InputError);
}

TEST(Regressors, OptionsAreConfigurable) {
  RegressorOptions o;
  core::ConfigSchema schema;
  describe(schema, "perception.regressor", o);
  schema.set("perception.regressor.kind=linear");
  schema.set("perception.regressor.cls.link_degree=2");
  schema.set("perception.regressor.linear.lambda=0.5");
  schema.validate();
  EXPECT_EQ(o.kind, RegressorKind::kLinear);
  EXPECT_EQ(o.cls.link_degree, 2);
  EXPECT_DOUBLE_EQ(o.linear.lambda, 0.5);
  EXPECT_THROW(schema.set("perception.regressor.kind=forest"), core::ConfigError);
  EXPECT_THROW(schema.set("perception.regressor.cls.validation_fraction=1.5"), core::ConfigError);
}

}  // namespace
}  // namespace thicket::perception
