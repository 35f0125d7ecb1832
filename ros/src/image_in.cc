// Images received by the flight node, through cv_bridge (any encoding it converts). Apart from
// conversions.cc so that the simulator's side of the adapter does not link cv_bridge.
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <limits>

#include "conversions.h"
#include "thicket/core/errors.h"

namespace thicket::ros1 {

namespace enc = sensor_msgs::image_encodings;

cv::Mat image_of(const sensor_msgs::Image& msg, bool depth, const std::string& what) {
  try {
    if (depth) {
      if (msg.encoding == enc::TYPE_16UC1) {  // millimetres (REP 118)
        cv::Mat mm = cv_bridge::toCvCopy(msg)->image, m;
        mm.convertTo(m, CV_32F, 1e-3);
        m.setTo(std::numeric_limits<float>::quiet_NaN(), mm == 0);
        return m;
      }
      if (msg.encoding != enc::TYPE_32FC1) {
        throw core::InputError(what + ": depth encoding " + msg.encoding +
                               " (32FC1 metres or 16UC1 millimetres)");
      }
      return cv_bridge::toCvCopy(msg)->image;
    }
    const bool grey = msg.encoding == enc::MONO8 || msg.encoding == enc::MONO16;
    return cv_bridge::toCvCopy(msg, grey ? enc::MONO8 : enc::BGR8)->image;
  } catch (const cv_bridge::Exception& e) {
    throw core::InputError(what + ": cannot read encoding " + msg.encoding + " (" + e.what() + ")");
  }
}

}  // namespace thicket::ros1
