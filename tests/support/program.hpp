#pragma once
/// What the tests of the program share: a temporary folder, reading a file whole, running
/// `kirchhoff` (KIRCHHOFF_PROGRAM, an absolute path) with its output kept in a folder.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace kirchhoff::test_program
