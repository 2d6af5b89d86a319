#pragma once
// A small CSV reader for the coefficient tables: a header line naming the columns,
// then rows of finite numbers; '#' lines and blank lines are comments. Errors name
// the file, the line and the column.

#include "tako/core/Result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace tako::aero::csv {

struct Table {
  std::string file;                         // the path, for error messages
  std::vector<std::string> columns;         // header names, in file order
  std::vector<std::vector<double>> values;  // values[column][row]
  std::vector<int> lineOfRow;               // 1-based file line of each row
};

// Reads `path`, requiring exactly the columns `expected` (in that order).
Result<Table> read(const std::filesystem::path& path, const std::vector<std::string>& expected);

// Checks that column `column` rises strictly in even steps from `first` to `last`
// (within 1e-9 of a step): monotonic, no gaps, the expected range.
Status checkUniformAxis(const Table& table, std::size_t column, double first, double last);

}  // namespace tako::aero::csv
