#include "render/encoder.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <stdexcept>

#include "render/render.h"

namespace gaitopt::render {
namespace {

// Single quotes for the shell, with embedded quotes escaped.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The temporary file being written, removed if the process is interrupted (SIGINT, SIGTERM), so
// that a Ctrl-C leaves nothing behind. Fixed storage: the handler may only call unlink().
char pending_path[4096] = "";

void RemovePendingAndReraise(int signal) {
  if (pending_path[0]) ::unlink(pending_path);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void SetPending(const std::string& path) {
  std::snprintf(pending_path, sizeof pending_path, "%s", path.c_str());
  std::signal(SIGINT, RemovePendingAndReraise);
  std::signal(SIGTERM, RemovePendingAndReraise);
}

void ClearPending() {
  pending_path[0] = '\0';
}

}  // namespace

std::string FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string dirs = path;
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = dirs.find(':', start);
    const std::string dir = dirs.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

Encoder::Encoder(const std::string& path, int width, int height, int fps, bool png)
    : path_(path), frame_bytes_(static_cast<size_t>(width) * height * 3) {
  const std::string ffmpeg = FindOnPath("ffmpeg");
  if (ffmpeg.empty()) throw std::runtime_error("ffmpeg not found on PATH (Debian package ffmpeg)");
  tmp_ = path + ".tmp." + std::to_string(::getpid()) + (png ? ".png" : ".mp4");
  // A dying ffmpeg must surface as a failed write, not kill us with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  const std::string command =
      Quote(ffmpeg) + " -hide_banner -loglevel error -nostdin -y -f rawvideo -pix_fmt rgb24 -s " +
      std::to_string(width) + "x" + std::to_string(height) + " -r " + std::to_string(fps) +
      " -i - -vf vflip " +
      (png ? std::string("-frames:v 1 -f image2 ")
           : std::string("-c:v libx264 -pix_fmt yuv420p -movflags +faststart -f mp4 ")) +
      Quote(tmp_);
  SetPending(tmp_);
  pipe_ = ::popen(command.c_str(), "w");
  if (!pipe_) {
    ClearPending();
    throw std::runtime_error("cannot start ffmpeg");
  }
}

Encoder::~Encoder() {
  if (pipe_) {
    ::pclose(pipe_);
    std::remove(tmp_.c_str());
  }
  ClearPending();
}

void Encoder::Write(const std::vector<unsigned char>& rgb) {
  if (rgb.size() != frame_bytes_ || std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size()) {
    throw std::runtime_error(path_ + ": ffmpeg stopped reading frames");
  }
}

void Encoder::Finish() {
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  ClearPending();
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": ffmpeg failed (is the directory writable?)");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": cannot rename the temporary file into place");
  }
}

}  // namespace gaitopt::render
