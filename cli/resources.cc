#include "cli/resources.h"

#include <filesystem>
#include <system_error>

namespace gaitopt::cli {

std::string DataPath(const std::string& relative) {
  namespace fs = std::filesystem;
  // `cmake --install` puts the binary in <prefix>/bin and the data in <prefix>/share/gaitopt; a
  // build-tree binary has no such neighbour and uses the sources it was configured from.
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "gaitopt" / relative;
    if (fs::exists(installed, error)) return installed.string();
  }
  return (fs::path(GAITOPT_SOURCE_DIR) / relative).string();
}

}  // namespace gaitopt::cli
