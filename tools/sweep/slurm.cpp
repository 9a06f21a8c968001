#include "tools/sweep/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "estimator/error.hpp"
#include "estimator/text_io.hpp"
#include "tools/progress/progress.hpp"

extern char** environ;

namespace mrio::sweep::slurm {

namespace fs = std::filesystem;

namespace {

constexpr int kDefaultMaxShards = 16;

/// `s` without leading and trailing whitespace, newlines included (a command's output, a one-line file).
std::string strip(std::string_view s) {
  const char* ws = " \t\r\n";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  return std::string(s.substr(b, s.find_last_not_of(ws) - b + 1));
}

std::string state_path(const std::string& dir) {
  return (fs::path(dir) / "slurm" / "state").string();
}
std::string shard_dir(const std::string& dir, int k) {
  return (fs::path(dir) / ("shard-" + std::to_string(k))).string();
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// DIR/slurm/state: "key value" lines.
struct State {
  std::string spec, array_job, merge_job;
  std::optional<std::string> cache;  ///< the tasks' dataset cache ("" for none); absent in older state files
  int shards = 0;
  double submitted = 0;
  std::size_t done_at_submission = 0;
};

State read_state(const std::string& dir) {
  const std::string path = state_path(dir);
  if (!fs::exists(path))
    throw Error(dir + ": not a Slurm sweep folder (no slurm/state; `mrio sweep SPEC --out " + dir +
                " --slurm` makes one)");
  State s;
  const std::string text = read_text_file(path);
  std::int64_t line_no = 0;
  for (const auto line : split(text, '\n')) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto sp = line.find(' ');
    if (sp == std::string_view::npos) throw ParseError(path, line_no, "expected 'key value'");
    const std::string key(line.substr(0, sp)), value(trim(line.substr(sp + 1)));
    std::int64_t n = 0;
    double d = 0;
    if (key == "spec") {
      s.spec = value;
    } else if (key == "cache") {
      s.cache = value == "none" ? std::string() : value;
    } else if (key == "array_job") {
      s.array_job = value;
    } else if (key == "merge_job") {
      s.merge_job = value;
    } else if (key == "shards") {
      if (to_int64(value, n) != NumberError::kNone || n < 1)
        throw ParseError(path, line_no, "shards '" + value + "' is not a positive integer");
      s.shards = static_cast<int>(n);
    } else if (key == "submitted") {
      if (to_double(value, d) != NumberError::kNone) throw ParseError(path, line_no, "submitted is not a number");
      s.submitted = d;
    } else if (key == "done_at_submission") {
      if (to_int64(value, n) != NumberError::kNone || n < 0)
        throw ParseError(path, line_no, "done_at_submission is not a count");
      s.done_at_submission = static_cast<std::size_t>(n);
    } else {
      throw ParseError(path, line_no, "unknown key '" + key + "'");
    }
  }
  if (s.spec.empty() || s.shards == 0) throw ParseError(path, 0, "needs 'spec' and 'shards'");
  return s;
}

void write_state(const std::string& dir, const State& s) {
  std::ostringstream o;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", s.submitted);
  o << "spec " << s.spec << "\nshards " << s.shards << "\narray_job " << s.array_job << "\nmerge_job " << s.merge_job
    << "\nsubmitted " << buf << "\ndone_at_submission " << s.done_at_submission << "\n";
  if (s.cache) o << "cache " << (s.cache->empty() ? std::string("none") : *s.cache) << "\n";
  const std::string path = state_path(dir), tmp = path + ".tmp";
  write_text_file(tmp, o.str());
  fs::rename(tmp, path);  // a reader never sees half a state
}

/// Cell ids shard k (1-based) of n owns, and those its folder holds already (a foreign spec is an Error).
struct ShardCells {
  std::size_t cells = 0, done = 0;
};
std::vector<ShardCells> count_cells(const Spec& spec, const std::string& dir, int n) {
  const auto sets = settings(spec);
  const std::string fp = spec_fingerprint(spec, sets);
  std::vector<ShardCells> out(static_cast<std::size_t>(n));
  std::vector<std::set<std::size_t>> owned(static_cast<std::size_t>(n));
  for (const auto& c : cells(spec, sets.size())) {
    const auto k = c.id % static_cast<std::size_t>(n);
    ++out[k].cells;
    owned[k].insert(c.id);
  }
  for (int k = 1; k <= n; ++k) {
    const std::string path = (fs::path(shard_dir(dir, k)) / "cells.csv").string();
    if (!fs::exists(path)) continue;
    const CellsFile f = read_cells(path);
    if (f.fingerprint != fp)
      throw Error(path + ": written by another spec than " + spec.file + " (fingerprint " + f.fingerprint +
                  ", the spec's " + fp + "); use another --out or remove it");
    std::set<std::size_t> ids;
    for (const auto& r : f.rows)
      if (owned[static_cast<std::size_t>(k - 1)].count(r.cell.id)) ids.insert(r.cell.id);
    out[static_cast<std::size_t>(k - 1)].done = ids.size();
  }
  return out;
}

/// squeue's state per job (array tasks as "ID_K"), or nullopt where squeue does not answer.
std::optional<std::map<std::string, std::string>> queue_states(const std::vector<std::string>& jobs) {
  std::string list;
  for (const auto& j : jobs)
    if (!j.empty()) list += (list.empty() ? "" : ",") + j;
  if (list.empty()) return std::map<std::string, std::string>{};
  const CommandResult r = run_command({"squeue", "--noheader", "--array", "--states=all", "--jobs=" + list,
                                       "--format=%i %T"});
  if (r.exit_code == 127) return std::nullopt;
  std::map<std::string, std::string> out;
  // A job the controller has forgotten (ended over MinJobAge ago) makes squeue fail: not queued.
  if (r.exit_code != 0) return r.err.find("Invalid job id") != std::string::npos ? std::optional(out) : std::nullopt;
  for (const auto line : split(r.out, '\n')) {
    const auto f = split(trim(line), ' ');
    if (f.size() >= 2 && !f[0].empty()) out[std::string(f[0])] = std::string(f[1]);
  }
  return out;
}

bool is_active(const std::string& queue_state) {
  static const std::set<std::string> kActive = {"PENDING",   "RUNNING",  "CONFIGURING", "COMPLETING", "SUSPENDED",
                                                "REQUEUED",  "RESIZING", "SIGNALING",   "STAGE_OUT",  "REQUEUE_HOLD",
                                                "REQUEUE_FED", "STOPPED"};
  return kActive.count(queue_state) > 0;
}

std::string last_line(const std::string& path) {
  if (!fs::exists(path)) return "";
  const std::string text = read_text_file(path);
  std::string last;
  for (const auto line : split(text, '\n')) {
    const auto t = trim(line);
    if (!t.empty()) last = std::string(t);
  }
  return last;
}

/// `#SBATCH` lines every job of the sweep shares.
std::string common_directives(const Options& o) {
  std::string s = "#SBATCH --cpus-per-task=" + std::to_string(std::max(1, o.cpus_per_task)) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  if (!o.mem.empty()) s += "#SBATCH --mem=" + o.mem + "\n";
  return s;
}

std::string task_list(const std::vector<int>& tasks) {
  std::string s;
  for (int t : tasks) s += (s.empty() ? "" : ",") + std::to_string(t);
  return s;
}

}  // namespace

bool Status::active() const {
  if (is_active(merge_queue_state)) return true;
  return std::any_of(shard.begin(), shard.end(), [](const ShardStatus& s) { return is_active(s.queue_state); });
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

CommandResult run_command(const std::vector<std::string>& argv) {
  CommandResult r;
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) throw Error(std::string("pipe: ") + std::strerror(errno));
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    throw Error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    r.exit_code = 127;
    r.err = argv[0] + ": cannot run: " + std::strerror(rc);
    return r;
  }
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sink[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sink[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (r.exit_code == 127 && r.err.empty()) r.err = argv[0] + ": not found";
  return r;
}

Plan prepare(const Spec& spec, const std::string& out_dir, const Options& o) {
  Plan p;
  p.dir = fs::absolute(out_dir).lexically_normal().string();
  p.spec = fs::absolute(spec.file).lexically_normal().string();
  p.cache_dir = o.cache_dir;
  const std::size_t total = cells(spec, settings(spec).size()).size();
  p.shards = o.array_size > 0 ? o.array_size : static_cast<int>(std::min<std::size_t>(total, kDefaultMaxShards));
  if (static_cast<std::size_t>(p.shards) > total)
    throw Error("--array-size " + std::to_string(p.shards) + ": the sweep has only " + std::to_string(total) +
                " cells (a task per cell at most)");
  if (fs::exists(state_path(p.dir))) {
    const State old = read_state(p.dir);
    if (o.array_size > 0 && old.shards != o.array_size)
      throw Error(p.dir + ": split into " + std::to_string(old.shards) + " shards by an earlier submission; resume with " +
                  "--array-size " + std::to_string(old.shards) + " (or use another --out)");
    p.shards = old.shards;
    // A resume without --cache or --no-cache reads the datasets the first submission stored.
    if (!o.cache_given && old.cache && *old.cache != p.cache_dir) {
      p.cache_dir = *old.cache;
      p.cache_from_state = true;
    }
    const auto q = queue_states({old.array_job, old.merge_job});
    if (q) {
      for (const auto& [job, state] : *q) {
        if (is_active(state))
          throw Error(p.dir + ": job " + job + " of the last submission is still " + state +
                      "; wait for it (mrio sweep-status " + p.dir + ") or scancel it before resubmitting");
      }
    }
  }
  const auto counts = count_cells(spec, p.dir, p.shards);
  for (int k = 0; k < p.shards; ++k) {
    const auto& c = counts[static_cast<std::size_t>(k)];
    p.cells += c.cells;
    p.done += c.done;
    if (c.done < c.cells) p.tasks.push_back(k);
  }
  fs::create_directories(fs::path(p.dir) / "slurm");
  p.sweep_script = (fs::path(p.dir) / "slurm" / "sweep.sbatch").string();
  p.merge_script = (fs::path(p.dir) / "slurm" / "merge.sbatch").string();
  write_text_file(p.sweep_script, array_script(p, o));
  write_text_file(p.merge_script, merge_script(p, o));
  return p;
}

std::string array_script(const Plan& p, const Options& o) {
  const std::string n = std::to_string(p.shards);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# " << p.spec << " as a Slurm job array: task i runs shard i+1 of " << n
    << " into DIR/shard-(i+1). Written by\n# `mrio sweep --slurm`; resubmitting with it reruns only missing cells.\n"
    << "#SBATCH --job-name=mrio-sweep\n"
    << "#SBATCH --array=0-" << p.shards - 1 << "\n"
    << "#SBATCH --output=" << p.dir << "/slurm/task-%a.log\n"
    << common_directives(o) << "set -u\n"
    << "k=$((SLURM_ARRAY_TASK_ID + 1))\n"
    << "dir=" << shell_quote(p.dir) << "/shard-$k\n"
    << "mkdir -p \"$dir\" && rm -f \"$dir/exit_status\"\n"
    << shell_quote(o.mrio) << " sweep " << shell_quote(p.spec) << " --out \"$dir\" --shard \"$k/" << n
    << "\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --quiet --no-figures "
    << (p.cache_dir.empty() ? std::string("--no-cache") : "--cache " + shell_quote(p.cache_dir)) << "\n"
    << "rc=$?\necho \"$rc\" > \"$dir/exit_status\"\nexit \"$rc\"\n";
  return s.str();
}

std::string merge_script(const Plan& p, const Options& o) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Joins the shards of " << p.spec << " into DIR/cells.csv, summary.md, report.md (mrio sweep-merge).\n"
    << "#SBATCH --job-name=mrio-sweep-merge\n"
    << "#SBATCH --output=" << p.dir << "/slurm/merge.log\n"
    << common_directives(o) << "shopt -s nullglob\n"
    << "files=(" << shell_quote(p.dir) << "/shard-*/cells.csv)\n"
    << "if [ ${#files[@]} -eq 0 ]; then echo 'no shard has written cells' >&2; exit 1; fi\n"
    << "exec " << shell_quote(o.mrio) << " sweep-merge \"${files[@]}\" --spec " << shell_quote(p.spec) << " --out "
    << shell_quote(p.dir) << "\n";
  return s.str();
}

std::vector<std::vector<std::string>> sbatch_commands(const Plan& p) {
  std::vector<std::vector<std::string>> out;
  if (!p.tasks.empty()) {
    out.push_back({"sbatch", "--parsable", "--array=" + task_list(p.tasks), p.sweep_script});
    out.push_back({"sbatch", "--parsable", "--dependency=afterany:{array}", p.merge_script});
  } else {
    out.push_back({"sbatch", "--parsable", p.merge_script});
  }
  return out;
}

std::pair<std::string, std::string> submit(const Plan& p) {
  State st;
  st.spec = p.spec;
  st.shards = p.shards;
  st.submitted = unix_now();
  st.done_at_submission = p.done;
  st.cache = p.cache_dir;
  auto sbatch = [&](std::vector<std::string> argv) {
    for (auto& a : argv) {
      const auto at = a.find("{array}");
      if (at != std::string::npos) a.replace(at, 7, st.array_job);
    }
    const CommandResult r = run_command(argv);
    if (r.exit_code == 127)
      throw Error("sbatch: cannot run it (" + r.err +
                  "): --slurm needs Slurm's client tools on PATH (Debian: slurm-client); --dry-run writes the scripts "
                  "without them");
    if (r.exit_code != 0)
      throw Error("sbatch " + argv.back() + " refused (exit " + std::to_string(r.exit_code) + "): " +
                  strip(r.err));
    // --parsable prints "jobid[;cluster]".
    const std::string id = strip(r.out.substr(0, r.out.find(';')));
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
      throw Error("sbatch " + argv.back() + ": unexpected answer '" + strip(r.out) + "'");
    return id;
  };
  const auto cmds = sbatch_commands(p);
  if (!p.tasks.empty()) {
    st.array_job = sbatch(cmds[0]);
    write_state(p.dir, st);  // recorded before the merge is submitted: a failure there still leaves the array watchable
    st.merge_job = sbatch(cmds[1]);
  } else {
    st.merge_job = sbatch(cmds[0]);
  }
  write_state(p.dir, st);
  return {st.array_job, st.merge_job};
}

Status status(const std::string& dir_in) {
  Status s;
  s.dir = fs::absolute(dir_in).lexically_normal().string();
  const State st = read_state(s.dir);
  s.spec = st.spec;
  s.shards = st.shards;
  s.array_job = st.array_job;
  s.merge_job = st.merge_job;
  s.submitted_unix_s = st.submitted;
  s.done_at_submission = st.done_at_submission;
  s.now_unix_s = unix_now();
  const Spec spec = read_spec(st.spec);
  const auto counts = count_cells(spec, s.dir, s.shards);
  std::vector<std::string> jobs = {st.array_job, st.merge_job};
  const auto q = queue_states(jobs);
  s.queue_known = q.has_value();
  if (q && !st.merge_job.empty()) {
    const auto it = q->find(st.merge_job);
    if (it != q->end()) s.merge_queue_state = it->second;
  }
  for (int k = 1; k <= s.shards; ++k) {
    ShardStatus sh;
    sh.index = k;
    sh.cells = counts[static_cast<std::size_t>(k - 1)].cells;
    sh.done = counts[static_cast<std::size_t>(k - 1)].done;
    s.cells += sh.cells;
    s.done += sh.done;
    const std::string exit_path = (fs::path(shard_dir(s.dir, k)) / "exit_status").string();
    if (fs::exists(exit_path)) {
      std::int64_t code = 0;
      if (to_int64(strip(read_text_file(exit_path)), code) == NumberError::kNone) sh.exit_status = static_cast<int>(code);
    }
    if (q && !st.array_job.empty()) {
      const auto it = q->find(st.array_job + "_" + std::to_string(k - 1));
      if (it != q->end()) sh.queue_state = it->second;
    }
    if (sh.done == sh.cells) {
      sh.state = "complete";
    } else if (sh.queue_state == "RUNNING" || sh.queue_state == "COMPLETING" || sh.queue_state == "CONFIGURING") {
      sh.state = "running";
    } else if (is_active(sh.queue_state)) {
      sh.state = "pending";
    } else if (sh.exit_status && *sh.exit_status != 0 && *sh.exit_status != 128 + 15 && *sh.exit_status != 128 + 9) {
      // A task's own failure. 143 and 137 are SIGTERM and SIGKILL from outside (scancel, a time limit, the OOM
      // killer): the task script may outlive its mrio by a moment and write that status; such a shard stopped.
      sh.state = "failed";
      sh.last_log_line = last_line((fs::path(s.dir) / "slurm" / ("task-" + std::to_string(k - 1) + ".log")).string());
    } else if (sh.done == 0 && !fs::exists(shard_dir(s.dir, k))) {
      sh.state = "not started";
    } else {
      sh.state = "stopped";  // cancelled, killed, timed out, or its node died
    }
    s.shard.push_back(std::move(sh));
  }
  const std::string merged = (fs::path(s.dir) / "cells.csv").string();
  if (fs::exists(merged)) {
    const CellsFile f = read_cells(merged);
    s.merged = f.rows.size() == s.cells;
  }
  return s;
}

std::string format_status(const Status& s) {
  std::map<std::string, int> by_state;
  for (const auto& sh : s.shard) ++by_state[sh.state];
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf, "sweep %s: %zu/%zu cells done (%.1f%%)", s.dir.c_str(), s.done, s.cells,
                s.cells ? 100.0 * static_cast<double>(s.done) / static_cast<double>(s.cells) : 100.0);
  o << buf << "; shards (" << s.shards << "):";
  for (const char* st : {"complete", "running", "pending", "failed", "stopped", "not started"})
    o << " " << by_state[st] << " " << st << (std::string(st) == "not started" ? "" : ",");
  o << "\n";
  const std::size_t new_cells = s.done > s.done_at_submission ? s.done - s.done_at_submission : 0;
  const double elapsed = s.now_unix_s - s.submitted_unix_s;
  if (s.active() && new_cells > 0 && elapsed > 0) {
    const double rate = static_cast<double>(new_cells) / elapsed;
    std::snprintf(buf, sizeof buf, "%.2f", rate);
    o << "rate " << buf << " cells/s since submission (" << cli::format_duration(elapsed)
      << " ago); ETA " << cli::format_duration(static_cast<double>(s.cells - s.done) / rate) << "\n";
  } else if (s.active()) {
    o << "submitted " << cli::format_duration(elapsed) << " ago; no cell finished since; ETA unknown\n";
  }
  for (const auto& sh : s.shard) {
    if (sh.state == "complete") continue;
    o << "  shard " << sh.index << "/" << s.shards << ": " << sh.state << ", " << sh.done << "/" << sh.cells << " cells";
    if (sh.state == "failed") o << ", exit " << *sh.exit_status << (sh.last_log_line.empty() ? "" : ": " + sh.last_log_line);
    o << "\n";
  }
  o << "merge";
  if (!s.merge_job.empty()) o << " job " << s.merge_job;
  if (!s.merge_queue_state.empty() && is_active(s.merge_queue_state)) {
    o << ": " << s.merge_queue_state << "\n";
  } else if (s.merged) {
    o << ": done, " << s.dir << "/cells.csv holds every cell (summary.md, report.md)\n";
  } else {
    o << ": not done\n";
  }
  if (!s.queue_known) o << "(squeue did not answer: queue states unknown)\n";
  const bool needs_resume = std::any_of(s.shard.begin(), s.shard.end(), [](const ShardStatus& sh) {
    return sh.state == "failed" || sh.state == "stopped" || sh.state == "not started";
  });
  if (!s.active() && (needs_resume || !s.merged))
    o << "resume (reruns only the missing cells): mrio sweep " << s.spec << " --out " << s.dir << " --slurm\n";
  return o.str();
}

}  // namespace mrio::sweep::slurm
