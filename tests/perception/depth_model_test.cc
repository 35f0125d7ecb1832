#include "thicket/perception/depth_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("thicket_depth_model_" + name)).string();
}

// A model on the flow group's layout (18 features) fitted to a synthetic law.
DepthModel synthetic_model(const std::string& kind) {
  FeatureLayout layout{320, 240, 16, {{"flow", 0, 18}}};
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 1.0f);
  RowMatrixXf x(3000, 18);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = n(rng);
  Eigen::VectorXf y = (0.4f * x.col(0).array() - 0.3f * x.col(5).array() + 2.0f).exp().matrix();
  DepthModelOptions o;
  o.regressor.kind = core::enum_from_name<RegressorKind>(kind, "kind");
  return DepthModel::train(layout, x.topRows(2400), y.head(2400), x.bottomRows(600), y.tail(600), o,
                           nullptr);
}

TEST(DepthModel, SaveAndLoadGiveIdenticalPredictions) {
  for (const std::string kind : {"linear", "cls"}) {
    const DepthModel m = synthetic_model(kind);
    const std::string path = temp(kind + ".yml");
    m.save(path);
    const DepthModel back = DepthModel::load(path);
    RowMatrixXf x = RowMatrixXf::Random(50, 18);
    const auto a = m.interpret_rows(x), b = back.interpret_rows(x);
    EXPECT_EQ(a.nominal, b.nominal) << kind;
    EXPECT_EQ(a.near, b.near) << kind;
    EXPECT_EQ(a.far, b.far) << kind;
    EXPECT_EQ(back.layout().names(), std::vector<std::string>{"flow"});
    std::filesystem::remove(path);
  }
}

TEST(DepthModel, PredictionsAreClampedAndOrdered) {
  const DepthModel m = synthetic_model("cls");
  RowMatrixXf x = 20.0f * RowMatrixXf::Random(200, 18);
  const auto in = m.interpret_rows(x);
  EXPECT_GE(in.nominal.minCoeff(), 0.5f);
  EXPECT_LE(in.nominal.maxCoeff(), 30.0f);
  EXPECT_TRUE((in.near.array() <= in.nominal.array()).all());
  EXPECT_TRUE((in.far.array() >= in.nominal.array()).all());
}

TEST(DepthModel, WrongImageSizeIsAClearError) {
  const DepthPredictor p(synthetic_model("linear"), FeatureOptions{});
  const cv::Mat small(120, 160, CV_8UC3, cv::Scalar::all(90));
  try {
    p.predict(small, small);
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trained on 320x240 images, got 160x120"),
              std::string::npos)
        << e.what();
  }
  const cv::Mat right(240, 320, CV_8UC3, cv::Scalar::all(90));
  const auto maps = p.predict(right, right);
  EXPECT_EQ(maps.nominal.size(), cv::Size(20, 15));
}

TEST(DepthModel, ChangedGroupOptionsAreRefused) {
  // A model whose radon block is 10 wide cannot run with options giving another width.
  FeatureLayout layout{320, 240, 16, {{"radon", 0, 10}}};
  RowMatrixXf x = RowMatrixXf::Random(400, 10);
  Eigen::VectorXf y = Eigen::VectorXf::Constant(400, 5.0f) + 0.1f * x.col(0);
  const auto m = DepthModel::train(layout, x.topRows(300), y.head(300), x.bottomRows(100),
                                   y.tail(100), {}, nullptr);
  EXPECT_THROW(DepthPredictor(m, FeatureOptions{}), core::InputError);
}

TEST(DepthModel, LoadRejectsForeignAndDamagedFiles) {
  const std::string path = temp("bad.yml");
  std::ofstream(path) << "%YAML:1.0\nkind: something-else\n";
  EXPECT_THROW(DepthModel::load(path), core::InputError);
  const DepthModel m = synthetic_model("linear");
  m.save(path);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto pos = text.find("format_version: 1");
  ASSERT_NE(pos, std::string::npos);
  std::ofstream(path) << text.substr(0, pos) << "format_version: 99" << text.substr(pos + 17);
  try {
    DepthModel::load(path);
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos) << e.what();
  }
  std::ofstream(path) << text.substr(0, text.size() / 2);  // truncated
  EXPECT_THROW(DepthModel::load(path), core::InputError);
  EXPECT_THROW(DepthModel::load(temp("missing.yml")), core::InputError);
  // A feature group without a name: the message names the model file.
  const auto name = text.find("name: ");
  ASSERT_NE(name, std::string::npos);
  const auto eol = text.find('\n', name);
  std::ofstream(path) << text.substr(0, name) << "name: \"\"" << text.substr(eol);
  try {
    DepthModel::load(path);
    FAIL() << "an empty group name was read";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": groups: ''", 0), 0u) << e.what();
  }
  std::filesystem::remove(path);
}

// Numbers that load but cannot predict: depth bounds out of order, a layout whose size is no
// multiple of its patch, a standardizer whose mean overflows (every depth NaN).
TEST(DepthModel, LoadRefusesNumbersThatCannotPredict) {
  const std::string path = temp("numbers.yml");
  synthetic_model("cls").save(path);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  const auto error_of = [&](const std::string& t) {
    std::ofstream(path) << t;
    try {
      DepthModel::load(path);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(replaced("max_depth_m: 30.", "max_depth_m: 0.1")).find("min_depth_m"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("width_px: 320", "width_px: 321")).find("multiples of patch_px"),
            std::string::npos);
  const auto mean = text.find("data: [", text.find("mean:"));
  ASSERT_NE(mean, std::string::npos);
  std::string overflow = text;  // the first mean replaced
  const auto first = mean + 7, end = overflow.find(',', first);
  overflow.replace(first, end - first, " 1.0e+308");
  EXPECT_NE(error_of(overflow).find("not finite"), std::string::npos) << overflow.substr(mean, 80);
  EXPECT_EQ(error_of(text), "");  // the model as saved still loads
  std::filesystem::remove(path);
}

// Texts on which OpenCV 4.6's YAML reader never returns or overflows its stack (found by
// fuzz_depth_model) are refused before it reads them, with the reason; a saved model still
// loads.
TEST(DepthModel, LoadRefusesTextOpenCvCannotReadSafely) {
  const std::string path = temp("unsafe.yml");
  const DepthModel m = synthetic_model("linear");
  m.save(path);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_NO_THROW(DepthModel::load(path));
  if (std::filesystem::exists("/dev/full")) {  // a save that cannot be written says so
    try {
      m.save("/dev/full");
      ADD_FAILURE() << "a model was saved to a full device";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("/dev/full: write failed"), std::string::npos);
    }
  }
  const std::string header = "%YAML:1.0\n---\n";
  ASSERT_EQ(text.rfind(header, 0), 0u);
  const std::string body = text.substr(header.size());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"%YAML:1.\n----i\n-\n", "does not start with"},
      {header + "kind: x\n...\n---\n-\n", "line 4: a second document"},
      {header + body + "-\n", "a '-' at column 0"},
      {header + "a: " + std::string(40, '[') + "\n", "nested over 32 deep"},
      {header + "kind: thicket\xff\n", "line 3: a byte that is not ASCII"},
      {header + std::string("kind: a\0b\n", 11), "not ASCII text"},
  };
  for (const auto& [bad, reason] : cases) {
    std::ofstream(path, std::ios::binary) << bad;
    try {
      DepthModel::load(path);
      ADD_FAILURE() << "read: " << bad.substr(0, 40);
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": not a readable model file (", 0), 0u) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace thicket::perception
