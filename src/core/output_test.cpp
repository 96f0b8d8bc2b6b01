#include "aploop/core/output.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop {
namespace {
namespace fs = std::filesystem;
using testing::ScopedCwd;
using testing::TempDir;

void touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, FailedWriteLeavesNothing) {
  const TempDir dir("atomic");
  const fs::path target = dir / "out.txt";
  EXPECT_THROW(write_atomically(target,
                                [](const fs::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw Error("writer failed");
                                }),
               Error);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir.path()));
  write_text_atomically(target, "whole");
  EXPECT_EQ(read_text_file(target), "whole");
  EXPECT_THROW(write_text_atomically(dir / "missing" / "x.txt", "a"), Error);
}

TEST(AtomicFile, RefusesToOverwriteAnInputOrAFolder) {
  const TempDir dir("atomic-input");
  touch(dir / "in.png", "original");
  const OutputRules rules{{dir / "in.png"}, false};
  EXPECT_NE(error_of([&] {
              write_text_atomically(dir / "in.png", "new", rules);
            }).find("is also an input"),
            std::string::npos);
  // Same file through another spelling.
  EXPECT_THROW(write_text_atomically(dir / "." / "in.png", "new", rules), Error);
  EXPECT_EQ(read_text_file(dir / "in.png"), "original");
  EXPECT_NE(error_of([&] { write_text_atomically(dir.path(), "new"); }).find("is a folder"),
            std::string::npos);
}

TEST(StagedFiles, AllOrNothing) {
  const TempDir dir("files");
  {
    StagedFiles files;
    touch(files.stage(dir / "a.txt"));
    (void)files.stage(dir / "b.txt");  // never written: the job failed
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
  StagedFiles files;
  touch(files.stage(dir / "a.txt"), "A");
  touch(files.stage(dir / "b.txt"), "B");
  EXPECT_THROW((void)files.stage(dir / "a.txt"), Error);  // named twice
  files.commit();
  EXPECT_EQ(read_text_file(dir / "a.txt"), "A");
  EXPECT_EQ(read_text_file(dir / "b.txt"), "B");
}

class OutputFolderTest : public ::testing::Test {
 protected:
  OutputFolderTest() : cwd_(root_ / "work" / "here") {}
  static fs::path make(const fs::path& p) {
    fs::create_directories(p);
    return p;
  }
  TempDir root_{"folders"};
  fs::path here_ = make(root_ / "work" / "here");
  ScopedCwd cwd_;
};

TEST_F(OutputFolderTest, RefusesTheCurrentFolderItsAncestorsAndRoot) {
  touch(here_ / "precious.txt");
  for (const char* bad : {".", "./", "..", "../..", "/", ""}) {
    for (bool overwrite : {false, true}) {
      EXPECT_THROW(check_output_folder(bad, {{}, overwrite}), Error) << bad;
      EXPECT_THROW(StagedFolder(bad, {{}, overwrite}), Error) << bad;
    }
  }
  EXPECT_THROW(check_output_folder(here_.parent_path(), {{}, true}), Error);
  EXPECT_THROW(check_output_folder("sub/../..", {{}, true}), Error);
  EXPECT_TRUE(fs::exists(here_ / "precious.txt"));
}

TEST_F(OutputFolderTest, RefusesHome) {
  const char* saved = std::getenv("HOME");
  const std::string saved_home = saved ? saved : "";
  const fs::path home = make(root_ / "home");
  ::setenv("HOME", home.c_str(), 1);
  EXPECT_NE(error_of([&] {
              check_output_folder(home, {{}, true});
            }).find("home folder"),
            std::string::npos);
  EXPECT_NO_THROW(check_output_folder(home / "out", {{}, true}));
  if (saved) {
    ::setenv("HOME", saved_home.c_str(), 1);
  } else {
    ::unsetenv("HOME");
  }
}

TEST_F(OutputFolderTest, RefusesTheInputAndItsAncestors) {
  const fs::path data = make(root_ / "data" / "clips");
  touch(data / "clip.avi");
  const OutputRules rules{{data / "clip.avi"}, true};
  EXPECT_THROW(check_output_folder(data / "clip.avi", rules), Error);
  EXPECT_NE(error_of([&] { check_output_folder(data, rules); }).find("is the input"),
            std::string::npos);
  EXPECT_THROW(check_output_folder(data.parent_path(), rules), Error);
  EXPECT_THROW(check_output_folder(data.string() + "/", rules), Error);  // trailing slash
  EXPECT_NO_THROW(check_output_folder(data / "results", rules));
  EXPECT_TRUE(fs::exists(data / "clip.avi"));
}

TEST_F(OutputFolderTest, OverwriteReplacesOnlyFoldersAploopWrote) {
  const fs::path foreign = make(here_ / "foreign");
  touch(foreign / "thesis.tex");
  for (bool overwrite : {false, true}) {
    EXPECT_THROW(StagedFolder(foreign, {{}, overwrite}), Error);
    EXPECT_THROW(StagedFolder("foreign/", {{}, overwrite}), Error);
  }
  EXPECT_NE(error_of([&] {
              check_output_folder(foreign, {{}, true});
            }).find("not a folder aploop"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(foreign / "thesis.tex"));

  {  // first run: a new folder
    StagedFolder out("result", {});
    touch(out.path() / "a.txt", "1");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(here_ / "result" / kOutputMarker));
  EXPECT_THROW(StagedFolder("result", {}), Error);  // exists, no --overwrite
  {  // second run with --overwrite, trailing slash: replaces it
    StagedFolder out("result/", {{}, true});
    touch(out.path() / "b.txt", "2");
    out.commit();
  }
  EXPECT_FALSE(fs::exists(here_ / "result" / "a.txt"));
  EXPECT_EQ(read_text_file(here_ / "result" / "b.txt"), "2");
  // Nothing else left in the working folder.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(here_)) ++entries;
  EXPECT_EQ(entries, 2u);  // foreign, result
}

TEST_F(OutputFolderTest, FailureLeavesNothingAndKeepsTheOldOutput) {
  {
    StagedFolder out("nested/deeper/result", {});
    touch(out.path() / "half.txt");
    // destroyed without commit: the job failed
  }
  EXPECT_FALSE(fs::exists(here_ / "nested"));
  {
    StagedFolder out("old", {});
    touch(out.path() / "v1.txt");
    out.commit();
  }
  {
    StagedFolder out("old", {{}, true});
    touch(out.path() / "v2.txt");
  }
  EXPECT_TRUE(fs::exists(here_ / "old" / "v1.txt"));
  EXPECT_FALSE(fs::exists(here_ / "old" / "v2.txt"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(here_)) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST_F(OutputFolderTest, AnEmptyFolderMayBeUsed) {
  make(here_ / "empty");
  StagedFolder out("empty", {});
  touch(out.path() / "a.txt");
  out.commit();
  EXPECT_TRUE(fs::exists(here_ / "empty" / "a.txt"));
}

TEST_F(OutputFolderTest, AFileIsNotAFolder) {
  touch(here_ / "notes.txt");
  EXPECT_THROW(check_output_folder("notes.txt", {{}, true}), Error);
  EXPECT_TRUE(fs::exists(here_ / "notes.txt"));
}

}  // namespace
}  // namespace aploop
