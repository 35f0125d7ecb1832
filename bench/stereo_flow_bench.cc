// Speed of the stereo matcher and the dense flow backends, single-threaded (OpenCV's own
// threads off). Real images come from THICKET_DATA_DIR (environment; else ../shared/data or
// ../../shared/data from the working folder): BM_StereoSGBM/motorcycle is skipped without it,
// the 320x240 cases fall back to a synthetic texture.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "thicket/core/image_io.h"
#include "thicket/perception/optical_flow.h"
#include "thicket/perception/stereo.h"

namespace {

namespace fs = std::filesystem;
using namespace thicket;

fs::path data_dir() {
  if (const char* env = std::getenv("THICKET_DATA_DIR")) return env;
  for (const char* p : {"../shared/data", "../../shared/data"}) {
    if (fs::exists(p)) return p;
  }
  return {};
}

cv::Mat texture(int width, int height, int seed) {
  cv::Mat m(height, width, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(m, m, cv::Size(0, 0), 1.5);
  return m;
}

void BM_StereoSGBM_Motorcycle(benchmark::State& state) {
  cv::setNumThreads(1);
  const fs::path dir = data_dir() / "middlebury-motorcycle";
  const cv::Mat left = thicket::core::read_color_image((dir / "im0.png").string());
  const cv::Mat right = thicket::core::read_color_image((dir / "im1.png").string());
  if (left.empty() || right.empty()) {
    state.SkipWithError("no middlebury-motorcycle (set THICKET_DATA_DIR)");
    return;
  }
  perception::StereoOptions o;
  o.num_disparities = 80;
  for (auto _ : state) {
    cv::Mat d = perception::compute_disparity(left, right, o);
    benchmark::DoNotOptimize(d.data);
  }
  state.SetLabel("741x500, 80 disparities");
}

// The dataset generator's case: a rendered 320x240 pair.
void BM_StereoSGBM_Qvga(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat wide = texture(320 + 12, 240, 1);
  const cv::Mat left = wide.colRange(0, 320).clone(), right = wide.colRange(12, 332).clone();
  perception::StereoOptions o;
  o.num_disparities = 64;
  for (auto _ : state) {
    cv::Mat d = perception::compute_disparity(left, right, o);
    benchmark::DoNotOptimize(d.data);
  }
  state.SetLabel("synthetic, 64 disparities");
}

void BM_StereoSGBM(benchmark::State& state, bool motorcycle) {
  if (motorcycle) {
    BM_StereoSGBM_Motorcycle(state);
  } else {
    BM_StereoSGBM_Qvga(state);
  }
}
BENCHMARK_CAPTURE(BM_StereoSGBM, motorcycle, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StereoSGBM, 320x240, false)->Unit(benchmark::kMillisecond);

// Sintel alley_1 frames scaled to 320x240 when present, else a shifted synthetic texture.
std::pair<cv::Mat, cv::Mat> qvga_frames() {
  const fs::path dir = data_dir() / "sintel-alley1";
  cv::Mat a =
      thicket::core::read_image((dir / "frame_0002.png").string(), thicket::core::ImageMode::kGrey);
  cv::Mat b =
      thicket::core::read_image((dir / "frame_0003.png").string(), thicket::core::ImageMode::kGrey);
  if (a.empty() || b.empty()) {
    cv::Mat wide;
    cv::cvtColor(texture(324, 242, 2), wide, cv::COLOR_BGR2GRAY);
    return {wide(cv::Rect(0, 0, 320, 240)).clone(), wide(cv::Rect(3, 2, 320, 240)).clone()};
  }
  cv::resize(a, a, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  cv::resize(b, b, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  return {a, b};
}

void BM_Flow(benchmark::State& state, const std::string& method) {
  cv::setNumThreads(1);
  const auto [prev, next] = qvga_frames();
  perception::FlowOptions o;
  o.method = core::enum_from_name<perception::FlowMethod>(method, "method");
  for (auto _ : state) {
    cv::Mat f = perception::compute_flow(prev, next, o);
    benchmark::DoNotOptimize(f.data);
  }
  state.SetLabel("320x240 grey");
}
BENCHMARK_CAPTURE(BM_Flow, farneback, std::string("farneback"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Flow, dis, std::string("dis"))->Unit(benchmark::kMillisecond);

}  // namespace
