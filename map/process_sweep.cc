#include "map/process_sweep.h"

#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "util/interrupt.h"

namespace gaitopt {
namespace {

using nlohmann::json;

// Messages, one JSON text a line, on a socket pair per worker (a socket, not a pipe, so that a
// write to a worker that died fails with EPIPE instead of a SIGPIPE that would end this process).
// Out: NextWork's messages (map/schedule.h). Back: {"sweep": s, "cell": line} for each cell as it
// finishes, {"idle": true} after each piece, {"error": what} where the worker failed.
constexpr int kWorkerInterrupted = 3;  // a worker's exit status where its stop flag was set

// Writes all of `text` to socket fd; false where the other end is gone.
bool SendAll(int fd, const std::string& text) {
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// Reads what fd has into `buffer` (blocking until something arrives); false at its end.
bool ReadSome(int fd, std::string& buffer) {
  char chunk[1 << 16];
  ssize_t n;
  do n = read(fd, chunk, sizeof chunk);
  while (n < 0 && errno == EINTR);
  if (n <= 0) return false;
  buffer.append(chunk, static_cast<size_t>(n));
  return true;
}

// Takes the first whole line out of `buffer` into `line`; false where there is none yet.
bool TakeLine(std::string& buffer, std::string& line) {
  const size_t end = buffer.find('\n');
  if (end == std::string::npos) return false;
  line = buffer.substr(0, end);
  buffer.erase(0, end + 1);
  return true;
}

// A worker's life: pieces from fd until {"done": true}, each cell sent back as it finishes.
// Never returns: _exit, so that nothing of the parent's (buffers, destructors) runs twice.
[[noreturn]] void Work(const std::vector<SweepSpec>& sweeps, int fd, pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(1);  // the parent ended before the line above
  int status = 0;
  try {
    std::string buffer, line;
    while (true) {
      while (!TakeLine(buffer, line))
        if (!ReadSome(fd, buffer)) _exit(1);
      const json work = json::parse(line);
      if (work.contains("done")) break;
      const size_t s = work["sweep"].get<size_t>();
      SolveWork(sweeps, work, [&](const SweepCell& cell) {
        if (!SendAll(fd, json{{"sweep", s}, {"cell", SweepCellJson(cell)}}.dump() + "\n")) _exit(1);
      });
      if (!SendAll(fd, "{\"idle\":true}\n")) _exit(1);
    }
  } catch (const Interrupted&) {
    status = kWorkerInterrupted;
  } catch (const std::exception& e) {
    SendAll(fd, json{{"error", e.what()}}.dump() + "\n");
    status = 1;
  }
  _exit(status);
}

// This process's side of one worker.
struct Worker {
  pid_t pid = -1;
  int fd = -1;
  std::string buffer;  // what arrived of its next line
  bool told_done = false;
};

// How a worker's process ended, for an error message.
std::string Ending(int status) {
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

// Forks `count` workers, each with its own socket pair; a worker closes every other worker's end.
std::vector<Worker> StartWorkers(const std::vector<SweepSpec>& sweeps, int count) {
  std::vector<Worker> workers(count);
  const pid_t parent = getpid();
  std::fflush(nullptr);  // nothing buffered for stdio to write twice
  for (int w = 0; w < count; ++w) {
    int pair[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0)
      throw std::system_error(errno, std::generic_category(), "map: socketpair for a worker process");
    const pid_t pid = fork();
    if (pid < 0) throw std::system_error(errno, std::generic_category(), "map: fork of a worker process");
    if (pid == 0) {
      close(pair[0]);
      for (int v = 0; v < w; ++v) close(workers[v].fd);
      Work(sweeps, pair[1], parent);
    }
    close(pair[1]);
    workers[w].pid = pid;
    workers[w].fd = pair[0];
  }
  return workers;
}

// Hands worker w its next piece, or tells it that none is left (also where `stopping`).
void HandOut(SweepSchedule& schedule, Worker& worker, bool stopping) {
  const json work = stopping ? json{{"done", true}} : schedule.NextWork();
  worker.told_done = work.contains("done");
  SendAll(worker.fd, work.dump() + "\n");  // a worker that is gone is found at its end of file
}

// One message of worker w; false where it reported an error.
bool Handle(SweepSchedule& schedule, std::vector<Worker>& workers, int w, const std::string& line,
            bool stopping) {
  const json message = json::parse(line);
  if (message.contains("cell")) {
    schedule.AddCell(message["sweep"].get<size_t>(), message["cell"], w);
  } else if (message.contains("idle")) {
    HandOut(schedule, workers[w], stopping);
  } else {
    schedule.Fail(std::make_exception_ptr(std::runtime_error(message.value("error", line))));
    return false;
  }
  return true;
}

}  // namespace

bool CanForkWorkers() {
  std::error_code error;
  const std::filesystem::directory_iterator tasks("/proc/self/task", error);
  if (error) return false;
  int threads = 0;
  for (auto it = tasks; it != std::filesystem::directory_iterator(); it.increment(error)) {
    if (error) return false;
    ++threads;
  }
  return threads == 1;
}

std::vector<std::vector<SweepCell>> RunSweepsOnProcesses(
    const std::vector<SweepSpec>& sweeps,
    const std::vector<std::function<void(const SweepProgress&)>>& progress, int processes,
    std::vector<std::vector<WorkerLoad>>* load) {
  SweepSchedule schedule(sweeps, processes, progress);
  std::vector<Worker> workers = StartWorkers(sweeps, processes);
  const std::atomic<bool>* stop = sweeps.empty() ? nullptr : sweeps[0].solve.stop;
  bool stopping = false, interrupted = false;
  for (Worker& w : workers) HandOut(schedule, w, false);
  for (int open = processes; open > 0;) {
    std::vector<pollfd> fds;
    std::vector<int> index;
    for (int w = 0; w < processes; ++w) {
      if (workers[w].fd < 0) continue;
      fds.push_back({workers[w].fd, POLLIN, 0});
      index.push_back(w);
    }
    if (poll(fds.data(), fds.size(), 200) < 0 && errno != EINTR)
      throw std::system_error(errno, std::generic_category(), "map: poll of the worker processes");
    if (StopRequested(stop) && !interrupted) {
      interrupted = stopping = true;
      for (const Worker& w : workers) kill(w.pid, SIGTERM);
    }
    for (size_t k = 0; k < fds.size(); ++k) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& worker = workers[index[k]];
      if (ReadSome(worker.fd, worker.buffer)) {
        for (std::string line; TakeLine(worker.buffer, line);)
          stopping |= !Handle(schedule, workers, index[k], line, stopping);
        continue;
      }
      close(worker.fd);
      worker.fd = -1;
      --open;
      int status = 0;
      waitpid(worker.pid, &status, 0);
      if (!worker.told_done && !interrupted && !schedule.error())
        schedule.Fail(
            std::make_exception_ptr(std::runtime_error("map: worker process " + std::to_string(index[k]) +
                                                       " " + Ending(status) + " while solving a piece")));
    }
  }
  if (interrupted) throw Interrupted();
  if (schedule.error()) std::rethrow_exception(schedule.error());
  if (load) *load = schedule.loads();
  return schedule.TakeCells();
}

}  // namespace gaitopt
