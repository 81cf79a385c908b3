#include "cli/resources.h"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>
#include <vector>

namespace gaitopt::cli {

std::string DataPath(const std::string& relative) {
  namespace fs = std::filesystem;
  // `cmake --install` puts the data in <prefix>/share/gaitopt, the program in <prefix>/bin and the
  // Python module in <prefix>/lib/python3.X/dist-packages/gaitopt: the prefix is the parent of the
  // nearest bin/ or lib/ above the file this code was loaded from (the program, or the module). A
  // build-tree binary has none and uses the sources it was configured from.
  // (For code in the program itself dladdr may name it only as it was started, hence
  // /proc/self/exe as well.)
  std::vector<fs::path> loaded_from = {"/proc/self/exe"};
  Dl_info info;
  if (::dladdr(reinterpret_cast<void*>(&DataPath), &info) != 0 && info.dli_fname != nullptr)
    loaded_from.insert(loaded_from.begin(), info.dli_fname);
  for (const fs::path& file : loaded_from) {
    std::error_code error;
    const fs::path resolved = fs::canonical(file, error);
    if (error) continue;
    for (fs::path dir = resolved.parent_path(); dir.has_relative_path(); dir = dir.parent_path()) {
      if (dir.filename() != "bin" && dir.filename() != "lib") continue;
      const fs::path installed = dir.parent_path() / "share" / "gaitopt" / relative;
      if (fs::exists(installed, error)) return installed.string();
    }
  }
  return (fs::path(GAITOPT_SOURCE_DIR) / relative).string();
}

}  // namespace gaitopt::cli
