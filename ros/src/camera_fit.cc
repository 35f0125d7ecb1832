#include "camera_fit.h"

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "thicket/core/errors.h"

namespace thicket::ros1 {

namespace {

std::string describe(int w, int h, double fx) {
  char b[96];
  std::snprintf(b, sizeof b, "%dx%d, fx %.1f px (%.1f deg wide)", w, h, fx,
                2.0 * std::atan(0.5 * w / fx) * 180.0 / M_PI);
  return b;
}

bool distorted(const sensor_msgs::CameraInfo& info) {
  for (double d : info.D) {
    if (d != 0.0) return true;
  }
  return false;
}

}  // namespace

CameraFit::CameraFit(const sensor_msgs::CameraInfo& info, const core::PinholeIntrinsics& k,
                     const std::string& what)
    : info_(info), what_(what), width_(k.width_px), height_(k.height_px) {
  const double fx = info.K[0], fy = info.K[4], cx = info.K[2], cy = info.K[5];
  if (info.width == 0 || info.height == 0 || !(fx > 0) || !(fy > 0) || !std::isfinite(cx) ||
      !std::isfinite(cy)) {
    throw core::InputError(what + ": no usable intrinsics (width, height and K must be set)");
  }
  if (distorted(info) && info.distortion_model != "plumb_bob" &&
      info.distortion_model != "rational_polynomial") {
    throw core::InputError(what + ": distortion model " + info.distortion_model +
                           " is not supported (plumb_bob or rational_polynomial)");
  }
  const bool same = static_cast<int>(info.width) == k.width_px &&
                    static_cast<int>(info.height) == k.height_px && std::abs(fx - k.fx_px) < 1e-6 &&
                    std::abs(fy - k.fy_px) < 1e-6 && std::abs(cx - k.cx_px) < 1e-6 &&
                    std::abs(cy - k.cy_px) < 1e-6;
  if (same && !distorted(info)) return;
  const cv::Matx33d K_in(fx, 0, cx, 0, fy, cy, 0, 0, 1);
  const cv::Matx33d K_out(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const cv::Mat D = info.D.empty() ? cv::Mat() : cv::Mat(info.D, true);
  cv::initUndistortRectifyMap(K_in, D, cv::Matx33d::eye(), K_out, cv::Size(width_, height_),
                              CV_32FC1, map_x_, map_y_);
  // The wanted view must lie inside the camera's image (its border and centre lines).
  const auto inside = [&](int u, int v) {
    const float x = map_x_.at<float>(v, u), y = map_y_.at<float>(v, u);
    return x >= -0.5f && y >= -0.5f && x <= static_cast<float>(info.width) - 0.5f &&
           y <= static_cast<float>(info.height) - 0.5f;
  };
  bool fits = true;
  for (int u = 0; u < width_; ++u) {
    for (int v : {0, height_ / 2, height_ - 1}) fits &= inside(u, v);
  }
  for (int v = 0; v < height_; ++v) {
    for (int u : {0, width_ / 2, width_ - 1}) fits &= inside(u, v);
  }
  if (!fits) {
    throw core::InputError(
        what + ": this camera (" +
        describe(static_cast<int>(info.width), static_cast<int>(info.height), fx) +
        ") does not see all of what the model's camera (" +
        describe(k.width_px, k.height_px, k.fx_px) +
        ") sees; use a camera at least as wide, or a model trained for it");
  }
}

cv::Mat CameraFit::apply(const cv::Mat& image) const {
  if (image.cols != static_cast<int>(info_.width) || image.rows != static_cast<int>(info_.height)) {
    throw core::InputError(what_ + ": an image of " + std::to_string(image.cols) + "x" +
                           std::to_string(image.rows) + " for a camera_info of " +
                           std::to_string(info_.width) + "x" + std::to_string(info_.height));
  }
  if (!resampled()) return image;
  cv::Mat out;
  cv::remap(image, out, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

bool CameraFit::made_for(const sensor_msgs::CameraInfo& info) const {
  return info.width == info_.width && info.height == info_.height && info.K == info_.K &&
         info.D == info_.D && info.distortion_model == info_.distortion_model;
}

}  // namespace thicket::ros1
