#include "safevln/grid/movingai.h"

#include <cmath>
#include <new>
#include <sstream>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/printable.h"

namespace safevln {
namespace {

// Splits into lines, dropping a trailing '\r' (files edited on Windows).
std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::string LineField(size_t index) { return "line " + std::to_string(index + 1); }

bool IsBlank(const std::string& s) { return s.find_first_not_of(" \t") == std::string::npos; }

// Reads "<key> <int>" with the key required; returns the value.
int ParseHeaderInt(const std::string& line, const std::string& key, const std::string& file,
                   size_t index) {
  std::istringstream in(line);
  std::string k, rest;
  long long v = 0;
  if (!(in >> k) || k != key || !(in >> v) || (in >> rest)) {
    ThrowInput(file, LineField(index),
               "expected \"" + key + " <integer>\", got \"" + PrintableExcerpt(line) + "\"");
  }
  if (v <= 0 || v > (1 << 20)) {
    ThrowInput(file, LineField(index), key + " must be in 1.." + std::to_string(1 << 20));
  }
  return static_cast<int>(v);
}

// 0 = passable, 1 = blocked, -1 = not a map character.
int Terrain(char c) {
  switch (c) {
    case '.':
    case 'G':
    case 'S':
      return 0;
    case '@':
    case 'O':
    case 'T':
    case 'W':
      return 1;
    default:
      return -1;
  }
}

std::string Printable(char c) {
  if (c >= 32 && c < 127) return std::string("'") + c + "'";
  return "byte " + std::to_string(static_cast<unsigned char>(c));
}

void ParseMapRow(const std::string& row, int y, size_t index, const std::string& file,
                 OccupancyGrid* grid) {
  if (static_cast<int>(row.size()) != grid->width()) {
    ThrowInput(file, LineField(index),
               "map row y=" + std::to_string(y) + ": expected " + std::to_string(grid->width()) +
                   " characters, got " + std::to_string(row.size()));
  }
  for (int x = 0; x < grid->width(); ++x) {
    const int t = Terrain(row[x]);
    if (t < 0) {
      ThrowInput(file, LineField(index),
                 "column " + std::to_string(x) + ": unknown map character " + Printable(row[x]) +
                     " (expected one of . G S @ O T W)");
    }
    if (t == 1) grid->SetBlocked(x, y);
  }
}

// Rows are checked before this, so the size is backed by the file's own bytes; memory can still
// run out on a small machine, and the message must then say which file asked for it.
OccupancyGrid AllocateGrid(int width, int height, const std::string& file) {
  try {
    return OccupancyGrid(width, height);
  } catch (const std::bad_alloc&) {
    ThrowInput(
        file, "map",
        "out of memory for " + std::to_string(width) + " x " + std::to_string(height) + " cells");
  }
}

}  // namespace

OccupancyGrid ParseMovingAiMap(const std::string& text, const std::string& file) {
  const std::vector<std::string> lines = SplitLines(text);
  auto line_at = [&lines](size_t i) { return i < lines.size() ? lines[i] : std::string(); };
  {
    std::istringstream in(line_at(0));
    std::string type_key, type, rest;
    if (!(in >> type_key >> type) || type_key != "type" || (in >> rest)) {
      ThrowInput(file, LineField(0),
                 "expected \"type octile\", got \"" + PrintableExcerpt(line_at(0)) + "\"");
    }
    if (type != "octile") {
      ThrowInput(file, LineField(0), "unsupported map type \"" + type + "\" (expected octile)");
    }
  }
  const int height = ParseHeaderInt(line_at(1), "height", file, 1);
  const int width = ParseHeaderInt(line_at(2), "width", file, 2);
  std::string map_key, extra;
  std::istringstream map_line(line_at(3));
  map_line >> map_key;
  if (map_key != "map" || (map_line >> extra)) {
    ThrowInput(file, LineField(3),
               "expected \"map\", got \"" + PrintableExcerpt(line_at(3)) + "\"");
  }
  constexpr size_t kFirstRow = 4;
  if (static_cast<long long>(width) * height > kMaxMovingAiCells) {
    ThrowInput(file, LineField(2),
               "width x height = " + std::to_string(static_cast<long long>(width) * height) +
                   " cells exceeds the limit of " + std::to_string(kMaxMovingAiCells));
  }
  const size_t rows_present = lines.size() > kFirstRow ? lines.size() - kFirstRow : 0;
  if (rows_present < static_cast<size_t>(height)) {
    ThrowInput(
        file, LineField(lines.size()),
        "expected " + std::to_string(height) + " map rows, got " + std::to_string(rows_present));
  }
  OccupancyGrid grid = AllocateGrid(width, height, file);
  for (int y = 0; y < height; ++y) {
    const size_t index = kFirstRow + y;
    ParseMapRow(lines[index], y, index, file, &grid);
  }
  for (size_t i = kFirstRow + height; i < lines.size(); ++i) {
    if (!IsBlank(lines[i])) {
      ThrowInput(file, LineField(i),
                 "more map rows than height " + std::to_string(height) + " in the header");
    }
  }
  return grid;
}

OccupancyGrid ReadMovingAiMap(const std::string& path) {
  return ParseMovingAiMap(ReadFileBytes(path), path);
}

namespace {

GridScenario ParseScenarioLine(const std::string& line, size_t index, const std::string& file) {
  std::istringstream in(line);
  GridScenario s;
  std::string rest;
  if (!(in >> s.bucket >> s.map_name >> s.map_width >> s.map_height >> s.start.x >> s.start.y >>
        s.goal.x >> s.goal.y >> s.optimal_length) ||
      (in >> rest)) {
    ThrowInput(file, LineField(index),
               "expected 9 fields (bucket, map, width, height, start x, start y, goal x, goal y, "
               "optimal length), got \"" +
                   PrintableExcerpt(line) + "\"");
  }
  if (!std::isfinite(s.optimal_length) || s.optimal_length < 0) {
    ThrowInput(file, LineField(index), "optimal length must be finite and >= 0");
  }
  s.line = static_cast<int>(index + 1);
  return s;
}

void CheckScenarioAgainstMap(const GridScenario& s, const OccupancyGrid& map,
                             const std::string& file) {
  const std::string field = "line " + std::to_string(s.line);
  if (s.map_width != map.width() || s.map_height != map.height()) {
    ThrowInput(file, field,
               "map size " + std::to_string(s.map_width) + "x" + std::to_string(s.map_height) +
                   " disagrees with the map (" + std::to_string(map.width()) + "x" +
                   std::to_string(map.height()) + ")");
  }
  for (const auto& [name, c] : {std::pair{"start", s.start}, std::pair{"goal", s.goal}}) {
    const std::string where =
        std::string(name) + " (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
    if (!map.InBounds(c)) ThrowInput(file, field, where + " lies outside the map");
    if (!map.Passable(c)) ThrowInput(file, field, where + " is on a blocked cell");
  }
}

}  // namespace

std::vector<GridScenario> ParseMovingAiScenarios(const std::string& text, const std::string& file,
                                                 const OccupancyGrid& map) {
  const std::vector<std::string> lines = SplitLines(text);
  {
    std::istringstream in(lines.empty() ? std::string() : lines[0]);
    std::string key, rest;
    double version = 0;
    if (!(in >> key >> version) || key != "version" || (in >> rest)) {
      ThrowInput(file, LineField(0), "expected \"version 1\"");
    }
    if (version != 1.0) {
      ThrowInput(file, LineField(0), "unsupported scenario version (expected 1)");
    }
  }
  std::vector<GridScenario> scenarios;
  const bool ends_with_line_break = !text.empty() && text.back() == '\n';
  for (size_t i = 1; i < lines.size(); ++i) {
    if (IsBlank(lines[i])) continue;
    scenarios.push_back(ParseScenarioLine(lines[i], i, file));
    scenarios.back().unterminated = i + 1 == lines.size() && !ends_with_line_break;
    CheckScenarioAgainstMap(scenarios.back(), map, file);
  }
  return scenarios;
}

std::vector<GridScenario> ReadMovingAiScenarios(const std::string& path, const OccupancyGrid& map) {
  return ParseMovingAiScenarios(ReadFileBytes(path), path, map);
}

}  // namespace safevln
