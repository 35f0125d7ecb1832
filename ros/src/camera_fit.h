// A camera's images fitted to the camera a model or the odometry expects: used as they are
// when the intrinsics agree, otherwise resampled (undistorted, scaled and cropped in one
// remap, cv::initUndistortRectifyMap) when the expected view lies inside the camera's image,
// else refused with a message naming what does not fit.
#pragma once

#include <sensor_msgs/CameraInfo.h>

#include <opencv2/core.hpp>
#include <string>

#include "thicket/core/camera.h"

namespace thicket::ros1 {

class CameraFit {
 public:
  // core::InputError naming `what` (e.g. "front/camera_info") when the camera cannot serve.
  CameraFit(const sensor_msgs::CameraInfo& info, const core::PinholeIntrinsics& wanted,
            const std::string& what);
  bool resampled() const { return !map_x_.empty(); }
  // The image as the wanted camera would have taken it; core::InputError for another size.
  cv::Mat apply(const cv::Mat& image) const;
  // Whether `info` is the camera this fit was made for (size, K, D).
  bool made_for(const sensor_msgs::CameraInfo& info) const;

 private:
  sensor_msgs::CameraInfo info_;
  std::string what_;
  int width_ = 0, height_ = 0;
  cv::Mat map_x_, map_y_;
};

}  // namespace thicket::ros1
