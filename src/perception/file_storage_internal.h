// Model files (OpenCV FileStorage YAML) opened for reading, with the failures of OpenCV's
// parser on a damaged file turned into bad input. Internal to the perception module.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace thicket::perception {

// `path` opened for reading. core::InputError "<path>: cannot open" when it cannot be opened,
// "<path>: not a readable <what> (...)" when OpenCV's parser fails: a cv::Exception, or a
// std::length_error when it sizes a string from the damaged text (found by fuzz_depth_model).
cv::FileStorage open_file_storage(const std::string& path, const std::string& what);

}  // namespace thicket::perception
