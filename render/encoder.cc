#include "render/encoder.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "render/render.h"

namespace gaitopt::render {
namespace {

// The words of `s`, split at spaces.
std::vector<std::string> Words(const std::string& s) {
  std::vector<std::string> words;
  std::istringstream in(s);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The temporary file being written, removed if the process is interrupted (SIGINT, SIGTERM), so
// that a Ctrl-C leaves nothing behind. Fixed storage: the handler may only call unlink().
char pending_path[4096] = "";
// The handlers ours replaced, restored when no encoder is left. Where one was a program's own (the
// Python interpreter's, which turns SIGINT into KeyboardInterrupt), the signal is passed on to it
// instead: that program stops the work, and the encoder's destructor removes the file.
struct sigaction previous_int, previous_term;
std::atomic<int> encoders_pending{0};

void RemovePendingAndReraise(int signal, siginfo_t* info, void* context) {
  const struct sigaction& previous = signal == SIGINT ? previous_int : previous_term;
  if (previous.sa_flags & SA_SIGINFO) return previous.sa_sigaction(signal, info, context);
  if (previous.sa_handler == SIG_IGN) return;
  if (previous.sa_handler != SIG_DFL) return previous.sa_handler(signal);
  if (pending_path[0]) ::unlink(pending_path);
  ::sigaction(signal, &previous, nullptr);
  std::raise(signal);
}

// `pending` is the encoder's own flag, so that each encoder counts once.
void SetPending(const std::string& path, bool& pending) {
  std::snprintf(pending_path, sizeof pending_path, "%s", path.c_str());
  pending = true;
  if (encoders_pending++ > 0) return;  // installed already, by an encoder still running
  struct sigaction ours = {};
  ours.sa_sigaction = RemovePendingAndReraise;
  ours.sa_flags = SA_SIGINFO;
  sigemptyset(&ours.sa_mask);
  ::sigaction(SIGINT, &ours, &previous_int);
  ::sigaction(SIGTERM, &ours, &previous_term);
}

void ClearPending(bool& pending) {
  if (!pending) return;
  pending = false;
  pending_path[0] = '\0';
  if (--encoders_pending > 0) return;
  ::sigaction(SIGINT, &previous_int, nullptr);
  ::sigaction(SIGTERM, &previous_term, nullptr);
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
  // No shell: ffmpeg gets its argv. It reads any argument that starts with '-' as an option, and a
  // plain output name as a protocol or (image2) a pattern: "file:" names the file whatever it is
  // called, and image2pipe writes one picture without patterns. x264's veryfast preset takes half
  // the encoder's CPU time of its default, with the same look on these flat-shaded frames.
  std::vector<std::string> args =
      Words("-hide_banner -loglevel error -nostdin -y -f rawvideo -pix_fmt rgb24");
  args.insert(args.begin(), ffmpeg);  // a path, perhaps with spaces
  for (const std::string& a : {std::string("-s"), std::to_string(width) + "x" + std::to_string(height),
                               std::string("-r"), std::to_string(fps)}) {
    args.push_back(a);
  }
  for (const std::string& a :
       Words(png ? "-i pipe:0 -vf vflip -frames:v 1 -c:v png -f image2pipe"
                 : "-i pipe:0 -vf vflip -c:v libx264 -preset veryfast -pix_fmt yuv420p "
                   "-movflags +faststart -f mp4")) {
    args.push_back(a);
  }
  args.push_back("file:" + tmp_);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // A dying ffmpeg must surface as a failed write, not kill us with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  // ffmpeg's stdin is the read end of a pipe. Both ends are close-on-exec; dup2 makes the child's
  // stdin inheritable.
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot make a pipe to ffmpeg");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  SetPending(tmp_, pending_);
  const int error = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (error != 0) {
    ::close(fds[1]);
    ClearPending(pending_);
    throw std::runtime_error("cannot start ffmpeg: " + std::string(std::strerror(error)));
  }
  pipe_ = ::fdopen(fds[1], "w");
  if (!pipe_) {
    ::close(fds[1]);
    Wait();
    std::remove(tmp_.c_str());  // ffmpeg may have made it before it read the end of its input
    ClearPending(pending_);
    throw std::runtime_error("cannot open the pipe to ffmpeg");
  }
}

int Encoder::Wait() {
  int status = 0;
  while (::waitpid(pid_, &status, 0) == -1) {
    if (errno != EINTR) return -1;
  }
  pid_ = -1;
  return status;
}

Encoder::~Encoder() {
  if (pid_ > 0) {
    if (pipe_) std::fclose(pipe_);
    ::kill(pid_, SIGTERM);
    Wait();
    std::remove(tmp_.c_str());
  }
  ClearPending(pending_);
}

void Encoder::Write(const std::vector<unsigned char>& rgb) {
  if (rgb.size() != frame_bytes_ || std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size()) {
    throw std::runtime_error(path_ + ": ffmpeg stopped reading frames");
  }
}

void Encoder::Finish() {
  const bool flushed = std::fclose(pipe_) == 0;
  pipe_ = nullptr;
  const int status = Wait();
  ClearPending(pending_);
  if (!flushed || status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": ffmpeg failed (is the directory writable?)");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": cannot rename the temporary file into place");
  }
}

}  // namespace gaitopt::render
