// Readers for the MovingAI grid benchmark formats (https://movingai.com/benchmarks/formats.html).
//
// .map: "type octile", "height H", "width W", "map", then H rows of W characters.
// Passable: '.', 'G', 'S'. Blocked: '@', 'O', 'T' (trees), 'W' (water). Trees and water are
// blocked, as in the benchmark convention for octile maps, where the published optimal
// lengths treat only '.', 'G' and 'S' as traversable. Any other character is an error.
//
// .scen: "version 1", then one scenario per line, tab/space separated:
// bucket, map, map width, map height, start x, start y, goal x, goal y, optimal length.
// Coordinates are column x, row y, (0, 0) at the top-left character of the map.
//
// Malformed input throws safevln::InputError(file, "line N", problem). The header is checked
// against the rows that are really there before the grid is allocated, so a header claiming
// 40000 x 40000 cells costs nothing; maps above kMaxMovingAiCells are refused.
#pragma once

#include <string>
#include <vector>

#include "safevln/grid/occupancy_grid.h"

namespace safevln {

struct GridScenario {
  int bucket = 0;
  std::string map_name;
  int map_width = 0;
  int map_height = 0;
  Cell start;
  Cell goal;
  double optimal_length = 0.0;
  int line = 0;  // line number in the .scen file (1-based)
  // The last line of a file that does not end with a line break: maybe cut off (e.g. an
  // optimal length of 12.3 that was 12.34567890), so a mismatch there is bad input.
  bool unterminated = false;
};

inline constexpr long long kMaxMovingAiCells = 1LL << 30;  // cell indices stay within int

OccupancyGrid ReadMovingAiMap(const std::string& path);
// `file` names the source in error messages.
OccupancyGrid ParseMovingAiMap(const std::string& text, const std::string& file);

// Every scenario is checked against `map`: the map size given in the line must match, and start
// and goal must be inside the map on passable cells.
std::vector<GridScenario> ReadMovingAiScenarios(const std::string& path, const OccupancyGrid& map);
std::vector<GridScenario> ParseMovingAiScenarios(const std::string& text, const std::string& file,
                                                 const OccupancyGrid& map);

}  // namespace safevln
