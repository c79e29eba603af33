#include "safevln/core/output_path.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "safevln/core/error.h"

namespace safevln {
namespace {
namespace fs = std::filesystem;

class OutputPathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("safevln_output_path_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string P(const std::string& rel) const { return (root_ / rel).string(); }
  fs::path root_;
};

TEST_F(OutputPathTest, FreePathKeepsPreferredThenCountsUpBeforeTheExtension) {
  EXPECT_EQ(FreeOutputPath(P("a.png"), OutputKind::kFile), P("a.png"));
  std::ofstream(P("a.png")) << "x";
  EXPECT_EQ(FreeOutputPath(P("a.png"), OutputKind::kFile), P("a-2.png"));
  std::ofstream(P("a-2.png")) << "x";
  EXPECT_EQ(FreeOutputPath(P("a.png"), OutputKind::kFile), P("a-3.png"));
}

TEST_F(OutputPathTest, FreeDirectoryAppendsTheCounterAndIgnoresATrailingSlash) {
  fs::create_directories(P("run.v1"));
  EXPECT_EQ(FreeOutputPath(P("run.v1/"), OutputKind::kDirectory), P("run.v1-2"));
  EXPECT_EQ(FreeOutputPath(P("fresh"), OutputKind::kDirectory), P("fresh"));
}

TEST_F(OutputPathTest, WritableChecksKindAndAncestorWithoutCreatingAnything) {
  EXPECT_NO_THROW(CheckOutputWritable(P("x/y/z"), OutputKind::kDirectory, "--out"));
  EXPECT_FALSE(fs::exists(P("x")));
  std::ofstream(P("plain")) << "x";
  EXPECT_THROW(CheckOutputWritable(P("plain"), OutputKind::kDirectory, "--out"), InputError);
  EXPECT_THROW(CheckOutputWritable(P("plain/sub/f.png"), OutputKind::kFile, "--out"), InputError);
  fs::create_directories(P("dir"));
  try {
    CheckOutputWritable(P("dir"), OutputKind::kFile, "--out");
    FAIL() << "a directory was accepted as an output file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
    EXPECT_EQ(e.field(), "--out");
  }
}

TEST_F(OutputPathTest, UnwritableAncestorIsRefusedUnlessRoot) {
  fs::create_directories(P("ro"));
  chmod(P("ro").c_str(), 0500);
  if (geteuid() == 0) GTEST_SKIP() << "root writes everywhere";
  EXPECT_THROW(CheckOutputWritable(P("ro/out"), OutputKind::kDirectory, "--out"), InputError);
}

}  // namespace
}  // namespace safevln
