#pragma once
/// The ensemble runner: many independent tasks (basin starts, continuation sweeps, scene rods)
/// spread over OpenMP threads and MPI ranks, every failure recorded, finished tasks journalled so
/// that a killed run resumes where it stopped. Results are independent of the numbers of threads
/// and ranks: a task's record depends only on its index.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace kirchhoff::ensembles {

/// What became of one task.
enum class TaskState {
  Done,    ///< the task returned its record
  Failed,  ///< the task threw; `text` holds the error message
  NotRun,  ///< the run was interrupted (SIGINT) before the task started
};

struct TaskRecord {
  std::size_t index = 0;
  TaskState state = TaskState::NotRun;
  /// The task's record (one line of text in the format its driver chooses, no newline), or the
  /// message of the exception that stopped it.
  std::string text;
  double seconds = 0;  ///< wall time of the task (0 when it came from the journal)
  bool resumed = false;  ///< read back from the journal instead of run
};

struct RunnerOptions {
  /// OpenMP threads per rank; 0 = OpenMP's default (all cores, or OMP_NUM_THREADS).
  int threads = 0;
  /// Journal of finished tasks (one line each, flushed as it finishes); empty = none. Under MPI
  /// each rank appends to `journal + ".rank<r>"`; resuming reads every rank's file.
  std::string journal;
  /// Read the journal(s) first and run only the tasks they do not hold.
  bool resume = false;
  /// A progress bar on standard error when it is a terminal (rank 0 only).
  bool progress = true;
  /// The bar's label.
  std::string label = "tasks";
};

/// A task: computes the record of task `index`. It runs on any thread of any rank, so it must
/// set its own thread state (MpfrPrecisionGuard) and touch nothing shared without a lock.
using Task = std::function<std::string(std::size_t index)>;

/// Runs task(i) for i in [0, n): task i on MPI rank i % ranks, dynamically scheduled over that
/// rank's OpenMP threads. An exception in one task is recorded (Failed) and never stops the
/// others. SIGINT (Ctrl-C) stops the run after the tasks already started; the rest are NotRun.
/// Returns all n records in index order on rank 0 and an empty vector on the other ranks.
/// Throws std::runtime_error when the journal cannot be written.
std::vector<TaskRecord> run(std::size_t n, const Task& task, const RunnerOptions& options);

/// SIGINT (Ctrl-C) caught while it lives (the previous handler restored after): a long job polls
/// requested() and stops cleanly, writing what it has. Scopes nest (made on the main thread
/// only): the outermost installs the handler, and a SIGINT caught anywhere inside it is seen by
/// every scope until the outermost ends, so a job of several phases stops at the next phase.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  bool requested() const;  ///< true once SIGINT arrived

 private:
  void (*previous_)(int) = nullptr;  ///< the outermost scope's
};

/// Removes every rank's file of `journal` (once the outputs it served are complete).
void remove_journal(const std::string& journal);

/// MPI: initialised by MpiSession when the program was started by mpirun (otherwise, and in
/// builds without MPI, there is one rank and no MPI call is made).
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};
int mpi_rank();  ///< 0 without MPI
int mpi_size();  ///< 1 without MPI
/// Rank 0 writes the outputs.
inline bool is_root_rank() { return mpi_rank() == 0; }
/// Every rank waits for the others (no-op without MPI).
void mpi_barrier();
/// The logical and of `value` over the ranks (the value itself without MPI).
bool mpi_all(bool value);

/// The states in a record's journal line: "done", "failed", "not-run".
std::string to_string(TaskState state);

}  // namespace kirchhoff::ensembles
