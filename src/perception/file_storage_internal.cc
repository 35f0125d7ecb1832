#include "file_storage_internal.h"

#include <stdexcept>

#include "thicket/core/errors.h"
#include "thicket/core/input_file.h"
#include "thicket/core/output.h"

namespace thicket::perception {

namespace {

constexpr const char* kHeader = "%YAML:1.0\n---\n";
constexpr int kMaxFlowDepth = 32;

}  // namespace

std::string file_storage_text_problem(const std::string& text) {
  const std::string header = kHeader;
  if (text.compare(0, header.size(), header) != 0)
    return "it does not start with \"%YAML:1.0\" and \"---\" on their own lines";
  int depth = 0;
  std::size_t line = 3;
  bool line_start = true;
  for (std::size_t i = header.size(); i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t'))
      return "line " + std::to_string(line) + ": a byte that is not ASCII text";
    if (line_start && (c == '-' || (c == '.' && text.compare(i, 3, "...") == 0)))
      return "line " + std::to_string(line) + ": a second document or a '-' at column 0";
    line_start = c == '\n';
    if (c == '\n') ++line;
    if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth)
        return "line " + std::to_string(line) + ": collections nested over " +
               std::to_string(kMaxFlowDepth) + " deep";
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return "";
}

void save_file_storage(const std::string& path, const std::function<void(cv::FileStorage&)>& fill) {
  cv::FileStorage fs(
      ".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fill(fs);
  core::write_file(path, fs.releaseAndGetString());
}

cv::FileStorage open_file_storage(const std::string& path, const std::string& what) {
  const std::string text = core::read_input_file(path, what);
  const std::string problem = file_storage_text_problem(text);
  if (!problem.empty())
    throw core::InputError(path + ": not a readable " + what + " (" + problem + ")");
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw core::InputError(path + ": not a readable " + what + " (" + e.msg + ")");
  } catch (const std::length_error&) {
    throw core::InputError(path + ": not a readable " + what + " (a damaged string)");
  }
  if (!fs.isOpened()) throw core::InputError(path + ": cannot open the " + what);
  return fs;
}

}  // namespace thicket::perception
