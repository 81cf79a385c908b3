#include "app/subprocess.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "app/commands.h"
#include "app/resources.h"

extern char** environ;

namespace gaitopt::cli {

int RunProgram(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int error = ::posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ);
  if (error != 0) throw EnvironmentError(argv[0] + ": cannot start (" + std::strerror(error) + ")");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw EnvironmentError(std::string("waitpid: ") + std::strerror(errno));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

void DrawFigure(const std::string& script, const std::string& dir, const std::string& figure) {
  const std::string path = DataPath("scripts/" + script);
  if (RunProgram({GAITOPT_PYTHON, path, "--", dir}) != 0)
    throw EnvironmentError("the figure script " + path + " failed; it needs python3-matplotlib");
  std::printf("  wrote %s/%s\n", dir.c_str(), figure.c_str());
}

}  // namespace gaitopt::cli
