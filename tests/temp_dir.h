// A directory of a test's own, made under the system's temporary directory and removed with all
// it holds when the object goes out of scope, so that a test run leaves nothing behind (an
// assertion that returns early included).
#ifndef CAPFIT_TESTS_TEMP_DIR_H_
#define CAPFIT_TESTS_TEMP_DIR_H_

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace capfit {

class ScopedTempDir {
 public:
  explicit ScopedTempDir(const std::string& prefix = "capfit_test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error("cannot make a temporary directory " + pattern);
    path_ = pattern;
  }
  ~ScopedTempDir() {
    std::error_code ignored;  // a destructor must not throw; leftovers are only untidy
    std::filesystem::remove_all(path_, ignored);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;

  const std::string& path() const { return path_; }
  // path()/name
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace capfit

#endif  // CAPFIT_TESTS_TEMP_DIR_H_
