// Model files (OpenCV FileStorage YAML) opened for reading, with the failures of OpenCV's
// parser on a damaged file turned into bad input. Internal to the perception module.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>

namespace thicket::perception {

// `path` opened for reading. core::InputError "<path>: cannot open" when it cannot be read,
// "<path>: not a readable <what> (...)" when the text is not what OpenCV writes or when
// OpenCV's parser fails: a cv::Exception, or a std::length_error when it sizes a string from
// the damaged text (found by fuzz_depth_model).
cv::FileStorage open_file_storage(const std::string& path, const std::string& what);

// What `fill` writes into a YAML FileStorage, written to `path` by core::write_file: every
// write checked and synced, a failure (a full disk) an InputError naming the path.
void save_file_storage(const std::string& path, const std::function<void(cv::FileStorage&)>& fill);

// Why `text` is not a model file as OpenCV writes it, or "" when it is: ASCII text that
// starts "%YAML:1.0\n---\n", holds one document and nests flow collections at most 32
// deep. OpenCV 4.6's YAML reader loops forever on a line starting with '-' after its
// first document, and recurses without a limit on nested '[' and '{' (found by
// fuzz_depth_model; opencv/opencv#29939); what this refuses never reaches it.
std::string file_storage_text_problem(const std::string& text);

}  // namespace thicket::perception
