#include "data/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

namespace capfit {

bool WriteFileAtomically(const std::string& path, const std::string& content, std::string* error) {
  std::string tmpl = path + ".tmp.XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  // errno is saved right after the failing call: close() and remove() may overwrite it.
  auto fail = [&](const char* what, int saved_errno) {
    if (error) *error = path + ": " + what + ": " + std::strerror(saved_errno);
    return false;
  };
  if (fd < 0) return fail("cannot create temporary file", errno);
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      std::remove(name.data());
      return fail("write failed", saved);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;
  if (synced != 0 || closed != 0) {
    std::remove(name.data());
    return fail("flush failed", synced != 0 ? synced : closed);
  }
  ::chmod(name.data(), 0644);
  if (std::rename(name.data(), path.c_str()) != 0) {
    const int saved = errno;
    std::remove(name.data());
    return fail("rename failed", saved);
  }
  return true;
}

int RemoveStaleTemporaries(const std::string& directory) {
  namespace fs = std::filesystem;
  int removed = 0;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(directory, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const std::string name = e.path().filename().string();
    const std::size_t dot = name.rfind(".tmp");
    const bool hdf5 = dot != std::string::npos && dot > 0 && dot + 4 == name.size();
    const bool mkstemp =
        dot != std::string::npos && dot > 0 && dot + 11 == name.size() && name[dot + 4] == '.';
    if ((hdf5 || mkstemp) && fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace capfit
