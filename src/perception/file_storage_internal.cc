#include "file_storage_internal.h"

#include <stdexcept>

#include "thicket/core/errors.h"

namespace thicket::perception {

cv::FileStorage open_file_storage(const std::string& path, const std::string& what) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw core::InputError(path + ": not a readable " + what + " (" + e.msg + ")");
  } catch (const std::length_error&) {
    throw core::InputError(path + ": not a readable " + what + " (a damaged string)");
  }
  if (!fs.isOpened()) throw core::InputError(path + ": cannot open the " + what);
  return fs;
}

}  // namespace thicket::perception
