#pragma once
// `pemrender serve` as its own process on a free loopback port, for what only a process
// shows: signals, exit status, and state that must survive a restart.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <httplib.h>

namespace pem::testing {

class ServedProcess {
 public:
  // Starts `pemrender serve --listen 127.0.0.1:0 <args>` and reads the port it prints;
  // `environment` ("NAME=value") is added to the test's, and stderr (the service's JSON
  // log) goes to `log` when one is named.
  explicit ServedProcess(const std::vector<std::string>& args, const std::vector<std::string>& environment = {},
                         const std::filesystem::path& log = {}) {
    int out[2];
    if (::pipe(out) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      if (!log.empty()) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) ::dup2(fd, STDERR_FILENO);
      }
      for (const std::string& variable : environment) {
        const auto equals = variable.find('=');
        ::setenv(variable.substr(0, equals).c_str(), variable.substr(equals + 1).c_str(), 1);
      }
      // Under LeakSanitizer lavapipe's instance teardown leaks 112 bytes after its module is
      // unloaded, where no suppression can name it, and that would set the exit status; the
      // in-process service tests keep leak checking on for the service's own code.
      ::setenv("ASAN_OPTIONS", "detect_leaks=0", 1);
      std::vector<std::string> all{PEMRENDER_BINARY, "serve", "--listen", "127.0.0.1:0"};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (auto& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    FILE* stream = ::fdopen(out[0], "r");
    char line[512];
    if (stream && std::fgets(line, sizeof line, stream)) {
      const std::string text = line;
      const auto at = text.find("127.0.0.1:");
      if (at != std::string::npos) port_ = std::stoi(text.substr(at + 10));
    }
    if (stream) std::fclose(stream);
  }

  ~ServedProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  bool started() const { return port_ > 0; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(std::chrono::seconds(120));
    return c;
  }

  void signal(int sig) const { ::kill(pid_, sig); }
  // The exit status once the process ends (-1 if it was killed by a signal).
  int wait_exit() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Polls GET /readyz until it answers 200: the time that took from `since`, in seconds,
  // or a negative number when it did not within `limit`.
  double wait_ready(std::chrono::steady_clock::time_point since,
                    std::chrono::seconds limit = std::chrono::seconds(60)) const {
    while (std::chrono::steady_clock::now() - since < limit) {
      auto r = client().Get("/readyz");
      if (r && r->status == 200) return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -1.0;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
};

// A folder of the test's own, empty (unique across test processes running at once).
inline std::filesystem::path fresh_folder(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("pem-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path;
}

// Whether GET /metrics has a line starting with `series` (name, labels and value).
inline bool metric_reads(const ServedProcess& p, const std::string& series) {
  auto r = p.client().Get("/metrics");
  return r && (r->body.rfind(series, 0) == 0 || r->body.find("\n" + series) != std::string::npos);
}

}  // namespace pem::testing
