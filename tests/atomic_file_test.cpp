// Atomic outputs: whole or nothing, and no leftovers from killed writers.

#include "app/common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace cot {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cotransport-atomic-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void touch(const std::string& name) { std::ofstream(dir_ / name) << "x"; }
  fs::path dir_;
};

// The id of a process that has certainly ended: a child we waited for.
pid_t finished_process() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

TEST_F(AtomicFileTest, WritesWholeFilesAndLeavesNothingOnFailure) {
  write_text_atomically(dir_ / "a.json", "{}");
  std::ifstream in(dir_ / "a.json");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "{}");
  EXPECT_THROW(write_atomically(dir_ / "b.mp4",
                                [](const fs::path& temporary) {
                                  std::ofstream(temporary) << "half";
                                  throw std::runtime_error("encoder failed");
                                }),
               std::runtime_error);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // only a.json
}

TEST_F(AtomicFileTest, TextInPiecesIsWrittenWholeOrNotAtAll) {
  write_text_atomically(dir_ / "p.json", [](const TextSink& sink) {
    sink("{\"a\": ");
    sink(std::string(1 << 20, '1'));  // a megabyte, as a trajectory's frames are
    sink("}");
  });
  std::ifstream in(dir_ / "p.json");
  const std::string text(std::istreambuf_iterator<char>(in), {});
  EXPECT_EQ(text.size(), 6u + (1u << 20) + 1u);
  EXPECT_EQ(text.substr(0, 6), "{\"a\": ");
  // A producer that fails halfway leaves neither the file nor its temporary.
  EXPECT_THROW(write_text_atomically(dir_ / "q.json",
                                     [](const TextSink& sink) {
                                       sink("{\"half\": ");
                                       throw std::runtime_error("frames went bad");
                                     }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "q.json"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // p.json alone
}

TEST_F(AtomicFileTest, AnExclusiveWriteCreatesTheFileOnceAndLeavesNoTemporary) {
  EXPECT_TRUE(write_text_exclusively(dir_ / "state.json", "first"));
  EXPECT_FALSE(write_text_exclusively(dir_ / "state.json", "second"));
  std::ifstream in(dir_ / "state.json");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "first");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(AtomicFileTest, TemporaryKeepsTheExtensionAndIsHidden) {
  const fs::path t = create_temporary_for(dir_ / "run.mp4");
  EXPECT_EQ(t.parent_path(), dir_);
  EXPECT_EQ(t.extension(), ".mp4");
  EXPECT_EQ(t.filename().string()[0], '.');
  EXPECT_TRUE(fs::is_regular_file(t));
  EXPECT_NE(create_temporary_for(dir_ / "run.mp4"), t);  // each one new
}

// The probe's defect 6: temporaries had predictable names and were opened
// without O_EXCL, so a link planted under the name was written through.
TEST_F(AtomicFileTest, APlantedLinkIsNeverWrittenThrough) {
  const fs::path outside = dir_ / "outside.txt";
  std::ofstream(outside) << "precious";
  const std::string pid = std::to_string(::getpid());
  for (const std::string& name : {".run.partial-" + pid + ".json", ".run.partial-" + pid + "-x.json"})
    fs::create_symlink(outside, dir_ / name);
  write_text_atomically(dir_ / "run.json", "{}");
  std::ifstream in(outside);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "precious");
  std::ifstream run(dir_ / "run.json");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(run), {}), "{}");
  EXPECT_TRUE(fs::is_regular_file(dir_ / "run.json") && !fs::is_symlink(dir_ / "run.json"));
}

// The probe's defect 10: "cannot write file" gave no reason.
TEST_F(AtomicFileTest, AFailedWriteSaysWhy) {
  try {
    write_text_atomically(dir_ / "missing" / "run.json", "{}");
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

TEST_F(AtomicFileTest, RemovesOnlyTemporariesOfEndedProcesses) {
  const std::string dead = std::to_string(finished_process());
  const std::string alive = std::to_string(::getpid());
  touch(".run.partial-" + dead + ".mp4");
  touch(".run.encoding.partial-" + dead + ".mp4");
  touch(".run.partial-" + alive + ".json");  // a writer still at work
  touch("run.partial-" + dead + ".mp4");     // not hidden: not ours
  touch(".notes.partial-draft");             // no process id: not ours
  touch("run.mp4");
  EXPECT_EQ(remove_stale_temporaries(dir_), 2);
  EXPECT_FALSE(fs::exists(dir_ / (".run.partial-" + dead + ".mp4")));
  EXPECT_FALSE(fs::exists(dir_ / (".run.encoding.partial-" + dead + ".mp4")));
  for (const std::string& kept : {".run.partial-" + alive + ".json", "run.partial-" + dead + ".mp4",
                                  std::string(".notes.partial-draft"), std::string("run.mp4")})
    EXPECT_TRUE(fs::exists(dir_ / kept)) << kept;
  EXPECT_EQ(remove_stale_temporaries(dir_ / "missing"), 0);
}

}  // namespace
}  // namespace cot
