// The ensemble runner (runner.hpp): OpenMP threads inside each MPI rank, a journal per rank.
#include "ensembles/runner.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef KIRCHHOFF_HAVE_MPI
#include <mpi.h>
#endif

namespace kirchhoff::ensembles {

namespace {

bool g_mpi_active = false;

/// Set by SIGINT while an InterruptScope lives; tasks not yet started are then skipped.
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }
int g_interrupt_scopes = 0;  ///< InterruptScopes alive (made and ended on the main thread only)

}  // namespace

InterruptScope::InterruptScope() {
  if (g_interrupt_scopes++ > 0) return;  // nested: the outermost one catches and keeps the signal
  g_interrupted = 0;
  previous_ = std::signal(SIGINT, on_interrupt);
}
InterruptScope::~InterruptScope() {
  if (--g_interrupt_scopes > 0) return;
  std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_);
}
bool InterruptScope::requested() const { return g_interrupted != 0; }

namespace {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else out += c;
  }
  return out;
}

std::string unescape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size()) {
      const char next = text[++i];
      out += next == 'n' ? '\n' : next == 't' ? '\t' : next;
    } else {
      out += text[i];
    }
  }
  return out;
}

TaskState state_from_string(const std::string& name) {
  if (name == "done") return TaskState::Done;
  if (name == "failed") return TaskState::Failed;
  return TaskState::NotRun;
}

/// One record as a line "index<TAB>state<TAB>seconds<TAB>text\n" (the journal's and MPI's format).
std::string to_line(const TaskRecord& record) {
  std::ostringstream line;
  line << record.index << '\t' << to_string(record.state) << '\t' << record.seconds << '\t' << escape(record.text)
       << '\n';
  return line.str();
}

/// Parses complete lines of `text` into records with index < n; a line without its newline (a
/// write cut short by a kill) or with a bad shape is skipped.
void parse_lines(const std::string& text, std::size_t n, std::vector<TaskRecord>& into) {
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) return;
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    const std::size_t t1 = line.find('\t');
    const std::size_t t2 = t1 == std::string::npos ? t1 : line.find('\t', t1 + 1);
    const std::size_t t3 = t2 == std::string::npos ? t2 : line.find('\t', t2 + 1);
    if (t3 == std::string::npos) continue;
    TaskRecord record;
    try {
      std::size_t used = 0;
      const unsigned long long index = std::stoull(line.substr(0, t1), &used);
      if (used != t1 || index >= n) continue;
      record.index = static_cast<std::size_t>(index);
      record.seconds = std::stod(line.substr(t2 + 1, t3 - t2 - 1));
    } catch (const std::exception&) {
      continue;
    }
    record.state = state_from_string(line.substr(t1 + 1, t2 - t1 - 1));
    if (record.state == TaskState::NotRun) continue;
    record.text = unescape(line.substr(t3 + 1));
    into.push_back(std::move(record));
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path rank_journal(const std::string& journal, int rank) {
  return journal + ".rank" + std::to_string(rank);
}

/// Every journal file of `journal` (one per rank of the runs that wrote it).
std::vector<std::filesystem::path> journal_files(const std::string& journal) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path prefix(journal);
  const std::filesystem::path folder = prefix.has_parent_path() ? prefix.parent_path() : ".";
  const std::string stem = prefix.filename().string() + ".rank";
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error))
    if (entry.path().filename().string().rfind(stem, 0) == 0) files.push_back(entry.path());
  return files;
}

/// Cuts a journal back to its last complete line, so that appending starts on a fresh line.
void drop_partial_line(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return;
  const std::string text = read_file(path);
  const std::size_t last = text.rfind('\n');
  std::filesystem::resize_file(path, last == std::string::npos ? 0 : last + 1);
}

/// A progress bar on standard error: "label  done/total  elapsed", redrawn at most 5 times a second.
class Progress {
 public:
  Progress(bool enabled, std::string label, std::size_t total)
      : enabled_(enabled && isatty(STDERR_FILENO) == 1 && total > 0), label_(std::move(label)), total_(total) {}
  void advance() {
    if (!enabled_) return;
    const std::lock_guard lock(mutex_);
    ++done_;
    const auto now = std::chrono::steady_clock::now();
    if (done_ < total_ && now - drawn_ < std::chrono::milliseconds(200)) return;
    drawn_ = now;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done_ / total_);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu  %.1f s", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), done_, total_, elapsed);
    if (done_ == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point drawn_{};
};

/// Rank 0 receives every rank's lines (other ranks get an empty string back).
std::string gather_to_root(const std::string& mine) {
#ifdef KIRCHHOFF_HAVE_MPI
  if (g_mpi_active && mpi_size() > 1) {
    const int size = mpi_size();
    int length = static_cast<int>(mine.size());
    std::vector<int> lengths(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (mpi_rank() == 0) {
      int total = 0;
      for (int r = 0; r < size; ++r) {
        offsets[static_cast<std::size_t>(r)] = total;
        total += lengths[static_cast<std::size_t>(r)];
      }
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    return all;
  }
#endif
  return mine;
}

}  // namespace

std::string to_string(TaskState state) {
  switch (state) {
    case TaskState::Done: return "done";
    case TaskState::Failed: return "failed";
    case TaskState::NotRun: return "not-run";
  }
  return "not-run";
}

void remove_journal(const std::string& journal) {
  for (const auto& file : journal_files(journal)) std::filesystem::remove(file);
}

MpiSession::MpiSession([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef KIRCHHOFF_HAVE_MPI
  // Only under a launcher: a plain run must not pay for (or depend on) a singleton MPI start.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
                        std::getenv("PMIX_RANK") != nullptr;
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  g_mpi_active = true;
#endif
}

MpiSession::~MpiSession() {
#ifdef KIRCHHOFF_HAVE_MPI
  if (g_mpi_active) MPI_Finalize();
  g_mpi_active = false;
#endif
}

int mpi_rank() {
#ifdef KIRCHHOFF_HAVE_MPI
  if (g_mpi_active) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank;
  }
#endif
  return 0;
}

int mpi_size() {
#ifdef KIRCHHOFF_HAVE_MPI
  if (g_mpi_active) {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }
#endif
  return 1;
}

void mpi_barrier() {
#ifdef KIRCHHOFF_HAVE_MPI
  if (g_mpi_active) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

bool mpi_all(bool value) {
#ifdef KIRCHHOFF_HAVE_MPI
  if (g_mpi_active) {
    int mine = value ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
    return all != 0;
  }
#endif
  return value;
}

std::vector<TaskRecord> run(std::size_t n, const Task& task, const RunnerOptions& options) {
  const int rank = mpi_rank();
  const int ranks = mpi_size();
  std::vector<TaskRecord> records(n);
  for (std::size_t i = 0; i < n; ++i) records[i].index = i;

  // The journal: read back what a previous run finished, then append to this rank's file.
  std::ofstream journal;
  if (!options.journal.empty()) {
    if (!options.resume && rank == 0) remove_journal(options.journal);
    mpi_barrier();
    if (options.resume) {
      std::vector<TaskRecord> finished;
      for (const auto& file : journal_files(options.journal)) parse_lines(read_file(file), n, finished);
      for (TaskRecord& record : finished) {
        record.resumed = true;
        records[record.index] = std::move(record);
      }
      mpi_barrier();  // every rank has read every file before any is cut
      drop_partial_line(rank_journal(options.journal, rank));
    }
    journal.open(rank_journal(options.journal, rank), std::ios::app | std::ios::binary);
    const bool opened = mpi_all(static_cast<bool>(journal));
    if (!opened) throw std::runtime_error("cannot write the journal " + options.journal + ".rank*");
  }

  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(rank); i < n; i += static_cast<std::size_t>(ranks))
    if (records[i].state == TaskState::NotRun) mine.push_back(i);

  Progress progress(options.progress && rank == 0, options.label, mine.size());
  std::mutex journal_mutex;
  bool journal_failed = false;
  {
    InterruptScope interrupt;
    const long count = static_cast<long>(mine.size());
#ifdef _OPENMP
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
#endif
    for (long k = 0; k < count; ++k) {
      if (interrupt.requested()) continue;
      TaskRecord& record = records[mine[static_cast<std::size_t>(k)]];
      const auto start = std::chrono::steady_clock::now();
      try {
        record.text = task(record.index);
        record.state = TaskState::Done;
      } catch (const std::exception& error) {
        record.text = error.what();
        record.state = TaskState::Failed;
      } catch (...) {
        record.text = "unknown error";
        record.state = TaskState::Failed;
      }
      record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (journal.is_open()) {
        const std::lock_guard lock(journal_mutex);
        journal << to_line(record);
        journal.flush();
        if (!journal) journal_failed = true;
      }
      progress.advance();
    }
  }
  if (!mpi_all(!journal_failed)) throw std::runtime_error("writing the journal " + options.journal + " failed");

  // Rank 0 collects what the other ranks ran (records from the journal it already holds).
  std::string lines;
  if (rank != 0)
    for (std::size_t i : mine)
      if (records[i].state != TaskState::NotRun) lines += to_line(records[i]);
  const std::string gathered = gather_to_root(lines);
  if (rank != 0) return {};
  std::vector<TaskRecord> received;
  parse_lines(gathered, n, received);
  for (TaskRecord& record : received) records[record.index] = std::move(record);
  return records;
}

}  // namespace kirchhoff::ensembles
