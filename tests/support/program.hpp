#pragma once
/// What the tests of the program share: a temporary folder, reading a file whole, running
/// `kirchhoff` (KIRCHHOFF_PROGRAM, an absolute path) with its output kept in a folder, and
/// signalling a run once it is in a given state, again until the signal wins its race.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

namespace kirchhoff::test_program {

/// A fresh folder in the temporary directory (named with the process id), removed at the end.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TemporaryFolder() { std::filesystem::remove_all(path_); }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The file's text ("" when it cannot be read).
inline std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Runs `program arguments` in `folder` (relative paths are inside it), standard output and
/// error into folder/stdout and folder/stderr; its exit status (-1 when it did not exit).
inline int run_in(const std::string& program, const std::string& arguments, const std::filesystem::path& folder) {
  const std::string command = "cd '" + folder.string() + "' && '" + program + "' " + arguments + " >stdout 2>stderr";
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

#ifdef KIRCHHOFF_PROGRAM
/// run_in for the program under test.
inline int run_program(const std::string& arguments, const std::filesystem::path& folder) {
  return run_in(KIRCHHOFF_PROGRAM, arguments, folder);
}
#endif

/// How a run that was to be signalled ended: its wait status and what it printed.
struct SignalledRun {
  int status = -1;
  bool signalled = false;  ///< false: it ended by itself before `ready` held
  std::string said;
};

/// Runs `program arguments` in `folder` (standard output and error into folder/signalled.out) and
/// sends it `signal_number` once `ready()` holds (polled every 5 ms) or `patience` has passed,
/// unless it ended before.
inline SignalledRun run_and_signal(const std::string& program, const std::string& arguments,
                                   const std::filesystem::path& folder, int signal_number,
                                   const std::function<bool()>& ready, std::chrono::milliseconds patience) {
  const std::filesystem::path log = folder / "signalled.out";
  const std::string command =
      "cd '" + folder.string() + "' && exec '" + program + "' " + arguments + " >'" + log.string() + "' 2>&1";
  SignalledRun run;
  const pid_t child = fork();
  if (child < 0) return run;
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + patience;
  bool ended = false;
  while (!(ended = waitpid(child, &run.status, WNOHANG) == child) && !ready() &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (!ended) {
    run.signalled = kill(child, signal_number) == 0;
    waitpid(child, &run.status, 0);
  }
  run.said = read(log);
  return run;
}

/// A signal races the run it interrupts: on a loaded machine the run can finish the work that
/// was to be cut between two looks at its state. Runs `attempt(k)` for k = 1, 2, ... up to
/// `attempts` times until `reached` holds for its run (the program's own word that the signal
/// came in the state under test), printing each miss; nullopt when every attempt missed (the
/// caller fails, saying so).
inline std::optional<SignalledRun> retry_until(int attempts, const std::function<SignalledRun(int)>& attempt,
                                               const std::function<bool(const SignalledRun&)>& reached) {
  for (int k = 1; k <= attempts; ++k) {
    SignalledRun run = attempt(k);
    if (reached(run)) return run;
    std::printf("attempt %d of %d: the signal missed the state under test (%s, exit status %d): %s\n", k, attempts,
                run.signalled ? "signalled" : "ended before the signal", run.status, run.said.c_str());
    std::fflush(stdout);
  }
  return std::nullopt;
}

}  // namespace kirchhoff::test_program
