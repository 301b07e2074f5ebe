// Output files (output_file.hpp).
#include "ensembles/output_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "kirchhoff/errors.hpp"

namespace kirchhoff::ensembles {

namespace {

std::string temporary_name(const std::string& path) { return path + ".part" + std::to_string(::getpid()); }

void rename_over(const std::string& from, const std::string& to) {
  std::error_code error;
  std::filesystem::rename(from, to, error);
  if (error) {
    std::filesystem::remove(from, error);
    throw std::runtime_error("cannot write " + to + ": " + error.message());
  }
}

}  // namespace

void prepare_output_folder(const std::string& folder, const std::string& option) {
  if (folder.empty()) throw InvalidInput(option, "an output folder is required");
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder))
    throw InvalidInput(option, "cannot create the folder " + folder + (error ? ": " + error.message() : ""));
  const std::string probe = (std::filesystem::path(folder) / ".kirchhoff-write-test").string();
  std::FILE* file = std::fopen(probe.c_str(), "wb");
  const bool wrote = file != nullptr && std::fputs("ok\n", file) >= 0;
  const bool closed = file != nullptr && std::fclose(file) == 0;
  std::filesystem::remove(probe, error);
  if (!wrote || !closed) throw InvalidInput(option, "cannot write in the folder " + folder);
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = temporary_name(path);
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) throw std::runtime_error("cannot write " + path);
  const bool wrote = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!wrote || !flushed || !closed) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write " + path + " (disk full?)");
  }
  rename_over(temporary, path);
}

void write_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string temporary = temporary_name(path);
  try {
    write(temporary);
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
  rename_over(temporary, path);
}

}  // namespace kirchhoff::ensembles
