#pragma once
// `pemrender serve` as its own process on a free loopback port, for what only a process
// shows: signals, exit status, and state that must survive a restart.
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <httplib.h>

namespace pem::testing {

class ServedProcess {
 public:
  // Starts `pemrender serve --listen 127.0.0.1:0 <args>` and reads the port it prints.
  explicit ServedProcess(const std::vector<std::string>& args) {
    int out[2];
    if (::pipe(out) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      ::close(out[1]);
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

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
};

}  // namespace pem::testing
