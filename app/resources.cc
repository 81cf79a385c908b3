#include "app/resources.h"

#include <dlfcn.h>
#include <link.h>

#include <filesystem>
#include <system_error>

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// The file this code was loaded from: the gaitopt program, or the Python extension module it is
// linked into. dladdr names the program only as it was started, so the program is /proc/self/exe;
// a shared object is its link-map name, resolved when it is loaded (the name may be relative to
// the working directory of that moment).
fs::path LoadedFrom() {
  Dl_info info;
  link_map* map = nullptr;
  std::error_code error;
  if (::dladdr1(reinterpret_cast<void*>(&LoadedFrom), &info, reinterpret_cast<void**>(&map),
                RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0') {
    const fs::path object = fs::canonical(map->l_name, error);
    return error ? fs::path() : object;
  }
  const fs::path program = fs::canonical("/proc/self/exe", error);
  return error ? fs::path() : program;
}

const fs::path kLoadedFrom = LoadedFrom();

}  // namespace

std::string DataPath(const std::string& relative) {
  // `cmake --install` puts the data in <prefix>/share/gaitopt, the program in <prefix>/bin and the
  // Python module in <prefix>/lib/python3.X/{dist,site}-packages/gaitopt: the prefix is the parent
  // of a bin/ or lib/ above the file this code was loaded from. A build-tree binary has none and
  // uses the sources it was configured from.
  std::error_code error;
  for (fs::path dir = kLoadedFrom.parent_path(); dir.has_relative_path(); dir = dir.parent_path()) {
    if (dir.filename() != "bin" && dir.filename() != "lib") continue;
    const fs::path installed = dir.parent_path() / "share" / "gaitopt" / relative;
    if (fs::exists(installed, error)) return installed.string();
  }
  return (fs::path(GAITOPT_SOURCE_DIR) / relative).string();
}

}  // namespace gaitopt::cli
