#include "safevln/grid/movingai.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln {
namespace {

const std::string kData = std::string(SAFEVLN_SHARED_DATA) + "/movingai/";

// A temp file removed at scope exit.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& content)
      : path_("/tmp/safevln_grid_test_" + std::to_string(getpid()) + "_" + name) {
    WriteFileAtomic(path_, content);
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Expects an InputError whose file is `path` and whose message contains `needle`.
void ExpectInputError(const std::function<void()>& fn, const std::string& path,
                      const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "no InputError; expected one mentioning " << needle;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

const char kSmallMap[] =
    "type octile\nheight 3\nwidth 4\nmap\n"
    ".@T.\n"
    "GSWO\n"
    "....\n";

TEST(MovingAiMap, ParsesTerrainClasses) {
  const OccupancyGrid g = ParseMovingAiMap(kSmallMap, "small.map");
  ASSERT_EQ(g.width(), 4);
  ASSERT_EQ(g.height(), 3);
  const char* rows[] = {".@T.", "GSWO", "...."};
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const char c = rows[y][x];
      const bool passable = c == '.' || c == 'G' || c == 'S';
      EXPECT_EQ(g.Passable(x, y), passable) << "x=" << x << " y=" << y << " c=" << c;
    }
  }
}

TEST(MovingAiMap, ToleratesCrLfAndTrailingBlankLines) {
  const OccupancyGrid g =
      ParseMovingAiMap("type octile\r\nheight 2\r\nwidth 2\r\nmap\r\n.@\r\n@.\r\n\r\n", "crlf.map");
  EXPECT_EQ(g.CountBlocked(), 2u);
  EXPECT_TRUE(g.Passable(0, 0));
  EXPECT_TRUE(g.Passable(1, 1));
}

TEST(MovingAiMap, RealMapsHaveHeaderSizeAndBorder) {
  for (const auto& [name, w, h] :
       {std::tuple{"arena.map", 49, 49}, std::tuple{"maze-32-32-2.map", 32, 32},
        std::tuple{"room-32-32-4.map", 32, 32}}) {
    const OccupancyGrid g = ReadMovingAiMap(kData + name);
    EXPECT_EQ(g.width(), w) << name;
    EXPECT_EQ(g.height(), h) << name;
    // Blocked cells = obstacle characters after the 4 header lines, counted straight from text.
    const std::string text = ReadFileBytes(kData + name);
    size_t pos = 0;
    for (int i = 0; i < 4; ++i) pos = text.find('\n', pos) + 1;
    size_t obstacles = 0;
    for (size_t i = pos; i < text.size(); ++i) {
      obstacles += text[i] != '\0' && std::strchr("@OTW", text[i]) != nullptr;
    }
    EXPECT_EQ(g.CountBlocked(), obstacles) << name;
    EXPECT_GT(obstacles, 0u);
  }
}

TEST(MovingAiMap, BadInputNamesFileLineAndProblem) {
  struct Case {
    const char* name;
    std::string text;
    std::string needle;
  };
  const std::string header = "type octile\nheight 3\nwidth 4\nmap\n";
  const Case cases[] = {
      {"type", "type square\nheight 3\nwidth 4\nmap\n....\n....\n....\n", "line 1"},
      {"noheader", "....\n....\n", "type octile"},
      {"height", "type octile\nheight x\nwidth 4\nmap\n", "line 2"},
      {"width", "type octile\nheight 3\nwidth 0\nmap\n", "line 3"},
      {"mapkw", "type octile\nheight 3\nwidth 4\nmaps\n....\n", "line 4"},
      {"short", header + "....\n...\n....\n", "line 6: map row y=1: expected 4 characters, got 3"},
      {"long", header + "....\n....\n.....\n", "line 7: map row y=2: expected 4 characters, got 5"},
      {"fewrows", header + "....\n....\n", "expected 3 map rows, got 2"},
      {"manyrows", header + "....\n....\n....\n....\n", "line 8: more map rows"},
      {"char", header + "....\n..x.\n....\n", "line 6: column 2: unknown map character 'x'"},
      // A 30000^2 header without rows is refused before 0.9 GB of grid would be allocated.
      {"hugeheader", "type octile\nheight 30000\nwidth 30000\nmap\n",
       "expected 30000 map rows, got 0"},
      // 2^40 cells would overflow the grid's int cell index.
      {"overflow", "type octile\nheight 1048576\nwidth 1048576\nmap\n....\n", "exceeds the limit"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TempFile f(std::string(c.name) + ".map", c.text);
    ExpectInputError([&] { ReadMovingAiMap(f.path()); }, f.path(), c.needle);
  }
}

TEST(MovingAiScen, ParsesRealScenarioFile) {
  const OccupancyGrid g = ReadMovingAiMap(kData + "room-32-32-4.map");
  const auto scen = ReadMovingAiScenarios(kData + "room-32-32-4-even-1.scen", g);
  ASSERT_EQ(scen.size(), 130u);
  // First line of the file: 9 room-32-32-4.map 32 32 9 1 29 21 39.89949493
  EXPECT_EQ(scen[0].bucket, 9);
  EXPECT_EQ(scen[0].map_name, "room-32-32-4.map");
  EXPECT_EQ(scen[0].start, (Cell{9, 1}));
  EXPECT_EQ(scen[0].goal, (Cell{29, 21}));
  EXPECT_DOUBLE_EQ(scen[0].optimal_length, 39.89949493);
  EXPECT_EQ(scen[0].line, 2);
  for (const auto& s : scen) {
    EXPECT_TRUE(g.Passable(s.start));
    EXPECT_TRUE(g.Passable(s.goal));
  }
}

TEST(MovingAiScen, OnlyALastLineWithoutLineBreakIsUnterminated) {
  const OccupancyGrid g = ParseMovingAiMap(kSmallMap, "small.map");
  const std::string two = "version 1\n0 m 4 3 0 0 3 0 3\n0 m 4 3 0 0 3 0 3";
  const auto cut = ParseMovingAiScenarios(two, "cut.scen", g);
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_FALSE(cut[0].unterminated);
  EXPECT_TRUE(cut[1].unterminated);
  const auto whole = ParseMovingAiScenarios(two + "\n", "whole.scen", g);
  EXPECT_FALSE(whole[1].unterminated);
}

TEST(MovingAiScen, BadInputNamesFileLineAndProblem) {
  const OccupancyGrid g = ParseMovingAiMap(kSmallMap, "small.map");
  struct Case {
    const char* name;
    std::string text;
    std::string needle;
  };
  const Case cases[] = {
      {"version", "version 2\n0 m 4 3 0 0 3 0 3\n", "line 1"},
      {"noversion", "0 m 4 3 0 0 3 0 3\n", "expected \"version 1\""},
      {"fields", "version 1\n0 m 4 3 0 0 3 0\n", "line 2: expected 9 fields"},
      {"extra", "version 1\n0 m 4 3 0 0 3 0 3\n0 m 4 3 0 0 3 0 3 9\n", "line 3"},
      {"number", "version 1\n0 m 4 3 a 0 3 0 3\n", "line 2"},
      {"size", "version 1\n0 m 4 3 0 0 3 0 3\n0 m 5 3 0 0 3 0 3\n",
       "line 3: map size 5x3 disagrees with the map (4x3)"},
      {"outside", "version 1\n0 m 4 3 0 0 4 0 3\n", "line 2: goal (4, 0) lies outside the map"},
      {"negative", "version 1\n0 m 4 3 0 -1 3 0 3\n", "line 2: start (0, -1) lies outside"},
      {"blocked", "version 1\n\n0 m 4 3 1 0 3 0 3\n", "line 3: start (1, 0) is on a blocked cell"},
      {"water", "version 1\n0 m 4 3 0 0 2 1 3\n", "line 2: goal (2, 1) is on a blocked cell"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TempFile f(std::string(c.name) + ".scen", c.text);
    ExpectInputError([&] { ReadMovingAiScenarios(f.path(), g); }, f.path(), c.needle);
  }
}

}  // namespace
}  // namespace safevln
