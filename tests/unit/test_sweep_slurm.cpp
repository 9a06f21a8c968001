// mrio sweep --slurm without a cluster: the scripts, the resume plan, the state file and the status,
// with stand-ins for sbatch and squeue on PATH (tests/slurm_test.py runs the real thing).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "estimator/error.hpp"
#include "tools/sweep/slurm.hpp"
#include "tools/sweep/sweep.hpp"

namespace mrio::sweep::slurm {
namespace {

namespace fs = std::filesystem;

/// A fresh folder under the build tree.
std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(MRIO_BINARY_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void write_file(const fs::path& path, const std::string& text, bool executable = false) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::trunc) << text;
  if (executable) fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
}

/// PATH with `bin` first for the life of the object.
class PathPrefix {
 public:
  explicit PathPrefix(const std::string& bin) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    setenv("PATH", (bin + ":" + old_).c_str(), 1);
  }
  ~PathPrefix() { setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

/// Stand-ins: sbatch logs its arguments and answers job ids 101, 102, ...; squeue prints the file `queue`.
std::string fake_slurm(const std::string& dir) {
  const fs::path bin = fs::path(dir) / "bin";
  write_file(bin / "sbatch",
             "#!/bin/sh\necho \"$@\" >> '" + dir + "/sbatch.calls'\necho $((100 + $(wc -l < '" + dir +
                 "/sbatch.calls')))\n",
             true);
  write_file(bin / "squeue", "#!/bin/sh\ncat '" + dir + "/queue'\n", true);
  write_file(fs::path(dir) / "queue", "");
  return bin.string();
}

std::string read_file(const fs::path& f) {
  std::ifstream in(f);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// 3 settings x 2 seeds on the short default scenario.
Spec small_spec(const std::string& dir) {
  const std::string path = dir + "/spec.yaml";
  std::ofstream(path) << "scenarios: [" << MRIO_SOURCE_DIR
                      << "/scenarios/default_fast.yaml]\nseeds: [1, 2]\nparameters:\n"
                         "  association.max_value_m2: [0.09, 1.0]\n";
  return read_spec(path);
}

Options options() {
  Options o;
  o.array_size = 3;
  o.mrio = "/opt/my mrio/bin/mrio";  // a path that needs quoting
  o.partition = "short";
  o.time = "0:10:00";
  return o;
}

TEST(SweepSlurm, ShellQuotingSurvivesBash) {
  for (const std::string s : {"plain", "with space", "it's", "$HOME `id` \"q\" \\ *", "line\nbreak", ""}) {
    const CommandResult r = run_command({"bash", "-c", "printf %s " + shell_quote(s)});
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.out, s);
  }
  const CommandResult missing = run_command({"mrio-no-such-program"});
  EXPECT_EQ(missing.exit_code, 127);
  EXPECT_NE(missing.err.find("mrio-no-such-program"), std::string::npos);
  const CommandResult err = run_command({"bash", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(err.exit_code, 3);
  EXPECT_EQ(err.out, "out\n");
  EXPECT_EQ(err.err, "err\n");
}

TEST(SweepSlurm, APlanRunsOnlyTheShardsWithMissingCellsAndItsScriptsAreValidBash) {
  // GIVEN a sweep of 6 cells split 3 ways whose shard 2 already ran
  const std::string dir = fresh_dir("slurm_plan");
  const Spec spec = small_spec(dir);
  RunOptions ro;
  ro.progress = false;
  ro.shard_index = 1;
  ro.shard_count = 3;
  run(spec, dir + "/out/shard-2", ro);
  // WHEN it is prepared for submission
  const Plan p = prepare(spec, dir + "/out", options());
  // THEN only tasks 0 and 2 (shards 1 and 3) are to run, the array script covers every shard and is valid bash
  EXPECT_EQ(p.shards, 3);
  EXPECT_EQ(p.cells, 6u);
  EXPECT_EQ(p.done, 2u);
  EXPECT_EQ(p.tasks, (std::vector<int>{0, 2}));
  const std::string script = array_script(p, options());
  EXPECT_NE(script.find("#SBATCH --array=0-2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --time=0:10:00\n"), std::string::npos);
  EXPECT_NE(script.find("'/opt/my mrio/bin/mrio' sweep"), std::string::npos);
  EXPECT_NE(script.find("--shard \"$k/3\""), std::string::npos);
  for (const auto& f : {p.sweep_script, p.merge_script}) {
    const CommandResult syntax = run_command({"bash", "-n", f});
    EXPECT_EQ(syntax.exit_code, 0) << f << ": " << syntax.err;
  }
  const auto cmds = sbatch_commands(p);
  ASSERT_EQ(cmds.size(), 2u);
  EXPECT_EQ(cmds[0][2], "--array=0,2");
  EXPECT_EQ(cmds[1][2], "--dependency=afterany:{array}");
  // AND the script, run as Slurm would run task 2, runs shard 3 into its folder and records its exit status
  write_file(fs::path(dir) / "task.sh",
             "#!/bin/sh\nexport SLURM_ARRAY_TASK_ID=2\nexec bash '" + p.sweep_script + "'\n", true);
  Options real = options();
  real.mrio = MRIO_EXECUTABLE;
  std::ofstream(p.sweep_script, std::ios::trunc) << array_script(p, real);
  const CommandResult task = run_command({dir + "/task.sh"});
  EXPECT_EQ(task.exit_code, 0) << task.err;
  EXPECT_EQ(read_cells(dir + "/out/shard-3/cells.csv").rows.size(), 2u);
  std::ifstream exit_status(dir + "/out/shard-3/exit_status");
  int code = -1;
  exit_status >> code;
  EXPECT_EQ(code, 0);
  EXPECT_EQ(prepare(spec, dir + "/out", options()).tasks, (std::vector<int>{0}));
}

TEST(SweepSlurm, SubmissionRecordsItsJobsAndStatusNamesEachShardsState) {
  const std::string dir = fresh_dir("slurm_status");
  const Spec spec = small_spec(dir);
  const PathPrefix path(fake_slurm(dir));
  // GIVEN a submitted sweep (sbatch answers 101 for the array, 102 for the merge)
  const Plan p = prepare(spec, dir + "/out", options());
  const auto [array_job, merge_job] = submit(p);
  EXPECT_EQ(array_job, "101");
  EXPECT_EQ(merge_job, "102");
  std::ifstream calls_in(dir + "/sbatch.calls");
  std::string first, second;
  std::getline(calls_in, first);
  std::getline(calls_in, second);
  EXPECT_EQ(first, "--parsable --array=0,1,2 " + p.sweep_script);
  EXPECT_EQ(second, "--parsable --dependency=afterany:101 " + p.merge_script);
  // WHEN shard 1 is pending, shard 2 ran to the end, shard 3 failed, and the merge waits
  RunOptions ro;
  ro.progress = false;
  ro.shard_index = 1;
  ro.shard_count = 3;
  run(spec, dir + "/out/shard-2", ro);
  write_file(fs::path(dir) / "out/shard-3/exit_status", "1\n");
  write_file(fs::path(dir) / "out/slurm/task-2.log", "starting\nmrio sweep: error: boom\n\n");
  write_file(fs::path(dir) / "queue", "101_0 PENDING\n101_1 COMPLETED\n101_2 FAILED\n102 PENDING\n");
  // THEN the status says so, shard by shard
  Status s = status(dir + "/out");
  EXPECT_TRUE(s.queue_known);
  EXPECT_TRUE(s.active());
  EXPECT_EQ(s.cells, 6u);
  EXPECT_EQ(s.done, 2u);
  ASSERT_EQ(s.shard.size(), 3u);
  EXPECT_EQ(s.shard[0].state, "pending");
  EXPECT_EQ(s.shard[1].state, "complete");
  EXPECT_EQ(s.shard[2].state, "failed");
  std::string text = format_status(s);
  EXPECT_NE(text.find("2/6 cells done"), std::string::npos) << text;
  EXPECT_NE(text.find("shard 3/3: failed, 0/2 cells, exit 1: mrio sweep: error: boom"), std::string::npos) << text;
  EXPECT_NE(text.find("merge job 102: PENDING"), std::string::npos) << text;
  EXPECT_EQ(text.find("resume"), std::string::npos) << "no resume while jobs are queued: " << text;
  // AND a resubmission is refused while the jobs are queued, another split always
  EXPECT_THROW(prepare(spec, dir + "/out", options()), Error);
  Options four = options();
  four.array_size = 4;
  write_file(fs::path(dir) / "queue", "");
  try {
    prepare(spec, dir + "/out", four);
    ADD_FAILURE() << "another --array-size was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("split into 3 shards"), std::string::npos) << e.what();
  }
  // WHEN the queue has forgotten the jobs and shard 1's task was killed after its folder was made
  fs::create_directories(fs::path(dir) / "out/shard-1");
  s = status(dir + "/out");
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.shard[0].state, "stopped");
  text = format_status(s);
  EXPECT_NE(text.find("resume (reruns only the missing cells): mrio sweep " + p.spec + " --out " + p.dir + " --slurm"),
            std::string::npos)
      << text;
  EXPECT_EQ(prepare(spec, dir + "/out", options()).tasks, (std::vector<int>{0, 2}));
  // AND a task whose script outlived its mrio by a moment after scancel's SIGTERM (it wrote 143, 128 + 15) or
  // was SIGKILLed (137) stopped, it did not fail
  for (const char* code : {"143\n", "137\n"}) {
    write_file(fs::path(dir) / "out/shard-1/exit_status", code);
    EXPECT_EQ(status(dir + "/out").shard[0].state, "stopped") << code;
  }
}

TEST(SweepSlurm, AResubmissionReadsTheFirstSubmissionsCacheUnlessToldOtherwise) {
  const std::string dir = fresh_dir("slurm_cache");
  const Spec spec = small_spec(dir);
  const PathPrefix path(fake_slurm(dir));
  const std::string out = dir + "/out", shared = dir + "/shared cache";
  // GIVEN a sweep submitted with --cache naming a shared folder
  Options first = options();
  first.cache_dir = shared;
  first.cache_given = true;
  submit(prepare(spec, out, first));
  EXPECT_NE(read_file(fs::path(out) / "slurm/state").find("cache " + shared + "\n"), std::string::npos);
  // WHEN it is resubmitted without --cache (the options' default is OUT/datasets)
  Options again = options();
  again.cache_dir = out + "/datasets";
  const Plan p = prepare(spec, out, again);
  // THEN its tasks read the first submission's cache, and the plan says where it came from
  EXPECT_EQ(p.cache_dir, shared);
  EXPECT_TRUE(p.cache_from_state);
  EXPECT_NE(read_file(p.sweep_script).find("--cache '" + shared + "'"), std::string::npos) << read_file(p.sweep_script);
  // AND --no-cache or another --cache given on the resubmission wins
  Options none = options();
  none.cache_given = true;
  const Plan q = prepare(spec, out, none);
  EXPECT_EQ(q.cache_dir, "");
  EXPECT_FALSE(q.cache_from_state);
  EXPECT_NE(read_file(q.sweep_script).find("--no-cache"), std::string::npos);
  submit(q);
  EXPECT_NE(read_file(fs::path(out) / "slurm/state").find("cache none\n"), std::string::npos);
  EXPECT_EQ(prepare(spec, out, again).cache_dir, "") << "a recorded --no-cache is kept too";
}

TEST(SweepSlurm, ABadStateFileOrAPlainFolderIsNamed) {
  const std::string dir = fresh_dir("slurm_bad_state");
  try {
    status(dir);
    ADD_FAILURE() << "a folder without slurm/state has a status";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a Slurm sweep folder"), std::string::npos) << e.what();
  }
  write_file(fs::path(dir) / "slurm/state", "spec /x.yaml\nshards four\n");
  try {
    status(dir);
    ADD_FAILURE() << "a bad shard count was read";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(e.reason().find("shards 'four'"), std::string::npos) << e.what();
  }
  write_file(fs::path(dir) / "slurm/state", "spec /x.yaml\nshards 2\ncolour blue\n");
  EXPECT_THROW(status(dir), ParseError);
}

TEST(SweepSlurm, WithoutSbatchTheSubmissionSaysWhatIsMissing) {
  const std::string dir = fresh_dir("slurm_no_sbatch");
  const Spec spec = small_spec(dir);
  const Plan p = prepare(spec, dir + "/out", options());
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", (dir + "/empty").c_str(), 1);
  try {
    submit(p);
    ADD_FAILURE() << "submitted without sbatch";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("slurm-client"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--dry-run"), std::string::npos) << e.what();
  }
  setenv("PATH", saved.c_str(), 1);
}

}  // namespace
}  // namespace mrio::sweep::slurm
