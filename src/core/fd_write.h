// Whole writes to a file descriptor (not a public header): write(2) or pwrite(2) until every
// byte is down, retrying after EINTR.
#pragma once

#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>

namespace thicket::core::detail {

// Writes n bytes at offset `at` (pwrite), or at the file position when `at` is negative.
// False with errno set when the device refuses (a write of 0 bytes counts as ENOSPC).
inline bool write_fully(int fd, const char* bytes, std::size_t n, off_t at = -1) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t k = at < 0 ? ::write(fd, bytes + done, n - done)
                             : ::pwrite(fd, bytes + done, n - done, at + static_cast<off_t>(done));
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) return false;
    if (k == 0) {
      errno = ENOSPC;
      return false;
    }
    done += static_cast<std::size_t>(k);
  }
  return true;
}

}  // namespace thicket::core::detail
