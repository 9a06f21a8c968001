#pragma once
/// A sweep as a Slurm job array: one array task per shard (`mrio sweep --shard K/N`, each into its own
/// folder), a merge job that depends on the array (`mrio sweep-merge`), resume that resubmits only the
/// shards with missing cells, and the status of a submitted sweep read back from its folder and squeue.
/// The code behind `mrio sweep --slurm` and `mrio sweep-status`.
///
/// Layout of a Slurm sweep folder DIR:
///   DIR/slurm/sweep.sbatch, merge.sbatch   the scripts (rewritten at each submission)
///   DIR/slurm/state                       spec, shard count, job ids, submission time (key value lines)
///   DIR/slurm/task-I.log, merge.log        the jobs' output (array task I runs shard I+1)
///   DIR/shard-K/cells.csv, exit_status     what shard K (1-based) ran, and its exit code once it ended
///   DIR/cells.csv, summary.md, report.md   the merge

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tools/sweep/sweep.hpp"

namespace mrio::sweep::slurm {

/// What `--slurm` takes from the command line.
struct Options {
  int array_size = 0;  ///< shards (array tasks); 0: one per cell up to 16
  std::string partition, time, mem;
  int cpus_per_task = 1;  ///< each task runs its cells on this many threads
  std::string mrio;       ///< absolute path of the mrio the tasks run (this one)
  std::string cache_dir;  ///< the dataset cache every task shares (absolute); empty: none
  /// cache_dir was asked for (--cache or --no-cache). If not, a resubmission keeps the first submission's.
  bool cache_given = false;
};

/// One shard as the folder and the queue show it.
struct ShardStatus {
  int index = 0;  ///< 1-based
  std::size_t cells = 0, done = 0;
  std::optional<int> exit_status;  ///< written by the task's script when mrio returned
  std::string queue_state;         ///< squeue's (PENDING, RUNNING, ...) or empty when not queued
  std::string state;               ///< complete, running, pending, failed, stopped, not started
  std::string last_log_line;       ///< of a failed shard: its error
};

struct Status {
  std::string dir, spec;
  int shards = 0;
  std::string array_job, merge_job;
  std::size_t cells = 0, done = 0, done_at_submission = 0;
  double submitted_unix_s = 0, now_unix_s = 0;
  std::vector<ShardStatus> shard;
  std::string merge_queue_state;  ///< empty when not queued
  bool merged = false;            ///< DIR/cells.csv holds every cell
  bool queue_known = false;       ///< squeue answered
  /// Whether any of the sweep's jobs is still pending or running.
  bool active() const;
};

/// What a submission will run: the scripts written and the shards (0-based array task ids) with cells
/// missing. Refuses a folder split into another number of shards, or one whose jobs are still queued.
struct Plan {
  std::string dir, spec, sweep_script, merge_script;
  std::string cache_dir;          ///< the tasks' dataset cache (absolute); empty: none
  bool cache_from_state = false;  ///< cache_dir is the earlier submission's, not the options' default
  int shards = 0;
  std::vector<int> tasks;
  std::size_t cells = 0, done = 0;
};
Plan prepare(const Spec& spec, const std::string& out_dir, const Options& options);

/// The array script (task i runs shard i+1 of n) and the merge script of a plan.
std::string array_script(const Plan& plan, const Options& options);
std::string merge_script(const Plan& plan, const Options& options);

/// The sbatch command lines a plan needs ("{array}" stands for the array's job id in the merge's).
std::vector<std::vector<std::string>> sbatch_commands(const Plan& plan);

/// Submits the plan with sbatch (the array, then the merge depending on it) and records the job ids in
/// DIR/slurm/state. Returns {array job id (empty when every shard was complete), merge job id}.
std::pair<std::string, std::string> submit(const Plan& plan);

/// The status of the Slurm sweep in `dir` (its state file, its shard folders, squeue where it answers).
Status status(const std::string& dir);
/// Status as text: one summary line, one line per shard that is not complete, and what to do next.
std::string format_status(const Status& s);

/// Runs a program (PATH searched, no shell) and returns {exit code, stdout, stderr}; a program that cannot
/// be started is exit code 127 with the reason in stderr.
struct CommandResult {
  int exit_code = 0;
  std::string out, err;
};
CommandResult run_command(const std::vector<std::string>& argv);

/// `s` quoted for bash ('...' with embedded quotes escaped).
std::string shell_quote(const std::string& s);

}  // namespace mrio::sweep::slurm
