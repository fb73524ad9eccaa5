// Run folders: names that would write elsewhere are refused, one process at a time holds the lock,
// temporary files of dead processes go, and staged output replaces the old only when committed.
#include "core/run_dir.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "core/io.h"
#include "tests/testing/error_of.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::core {
namespace {

namespace fs = std::filesystem;
using sixpack::testing::error_of;
using ::testing::HasSubstr;

class RunDirTest : public sixpack::testing::TempDirTest {};

// The pid of a process that has ended.
int dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST(RunDirectoryTest, NameMustBeAFolderUnderTheRoot) {
  EXPECT_EQ(run_directory("runs", "a", "run.name"), "runs/a");
  EXPECT_EQ(run_directory("runs", "camera/train/a", "run.name"), "runs/camera/train/a");
  for (const char* bad : {"", ".", "..", "a/../b", "/tmp/a", "a/"}) {
    EXPECT_THAT(error_of([&] { run_directory("runs", bad, "run.name"); }),
                HasSubstr(fmt::format("run.name: expected a folder name under runs (parts other "
                                      "than '', '.' and '..'), got '{}'",
                                      bad)));
  }
}

TEST_F(RunDirTest, ASecondLockIsRefusedUntilTheFirstIsReleased) {
  {
    const DirectoryLock first(dir.string());
    EXPECT_THAT(error_of([&] { DirectoryLock second(dir.string()); }),
                HasSubstr(dir.string() + ": another sixpack process is writing here"));
  }
  EXPECT_NO_THROW(DirectoryLock again(dir.string()));
  EXPECT_EQ(read_text(path(".lock")), "");  // a refused command changes nothing
}

TEST_F(RunDirTest, StaleTempsOfDeadProcessesAreRemovedOthersKept) {
  const int dead = dead_pid();
  const std::string stale_file = path(fmt::format("checkpoints/step_4.safetensors.tmp.{}.7", dead));
  const std::string stale_folder = path(fmt::format(".a.obj.tmp.{}.0", dead));
  const std::string ours = path(fmt::format("metrics.jsonl.tmp.{}.3", ::getpid()));
  const std::string lookalike = path(fmt::format("notes.tmp.{}", dead));
  for (const auto& file : {stale_file, ours, lookalike}) write_text_atomic(file, "x");
  write_text_atomic(stale_folder + "/a.obj", "x");
  EXPECT_EQ(remove_stale_temps(dir.string()), 2);
  EXPECT_FALSE(fs::exists(stale_file));
  EXPECT_FALSE(fs::exists(stale_folder));
  EXPECT_TRUE(fs::exists(ours));
  EXPECT_TRUE(fs::exists(lookalike));
}

TEST_F(RunDirTest, StagedOutputReplacesOnlyOnCommit) {
  write_text_atomic(path("report.md"), "old");
  write_text_atomic(path("poses/ours/scene_1_1.txt"), "old");
  write_text_atomic(path("kept.txt"), "old");
  {
    StagedOutput failed(dir.string());
    write_text_atomic(failed.path() + "/report.md", "new");
  }
  EXPECT_EQ(read_text(path("report.md")), "old");
  StagedOutput staged(dir.string());
  write_text_atomic(staged.path() + "/report.md", "new");
  write_text_atomic(staged.path() + "/poses/ours/scene_2_1.txt", "new");
  staged.commit();
  EXPECT_EQ(read_text(path("report.md")), "new");
  EXPECT_FALSE(fs::exists(path("poses/ours/scene_1_1.txt")));  // the folder is replaced whole
  EXPECT_EQ(read_text(path("poses/ours/scene_2_1.txt")), "new");
  EXPECT_EQ(read_text(path("kept.txt")), "old");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("report.md", "poses", "kept.txt"));
}

TEST_F(RunDirTest, RunFolderMadeHereGoesAgainUnlessKept) {
  const std::string run = path("runs/a");
  { const RunFolder folder(run); }
  EXPECT_FALSE(fs::exists(run));
  {
    RunFolder folder(run);
    folder.keep();
  }
  EXPECT_TRUE(fs::exists(run));
  write_text_atomic(run + "/config.yaml", "x");
  { const RunFolder existing(run); }  // not made here: left alone
  EXPECT_TRUE(fs::exists(run + "/config.yaml"));
}

}  // namespace
}  // namespace sixpack::core
