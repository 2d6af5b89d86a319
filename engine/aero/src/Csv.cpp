#include "Csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace tako::aero::csv {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string lineLabel(int line, const std::string& column) {
  return "line " + std::to_string(line) + ", column " + column;
}

}  // namespace

Result<Table> read(const std::filesystem::path& path, const std::vector<std::string>& expected) {
  Table table;
  table.file = path.string();
  std::ifstream in(path);
  if (!in) return makeError(table.file, "", "cannot open the coefficient table");

  std::string raw;
  int lineNo = 0;
  bool haveHeader = false;
  while (std::getline(in, raw)) {
    ++lineNo;
    const std::string line = trim(raw);
    // Comments carry the sources; blank lines are layout.
    if (line.empty() || line.front() == '#') continue;
    const auto cells = split(line);
    if (!haveHeader) {
      // The header must name exactly the columns the model reads, so a swapped
      // column (cd before cl) cannot pass silently.
      if (cells != expected) {
        std::string want;
        for (const auto& c : expected) want += (want.empty() ? "" : ",") + c;
        return makeError(table.file, "line " + std::to_string(lineNo),
                         "expected the header \"" + want + "\", got \"" + line + "\"");
      }
      table.columns = cells;
      table.values.assign(cells.size(), {});
      haveHeader = true;
      continue;
    }
    if (cells.size() != expected.size()) {
      return makeError(table.file, "line " + std::to_string(lineNo),
                       "expected " + std::to_string(expected.size()) + " values, got " + std::to_string(cells.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& text = cells[c];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
        return makeError(table.file, lineLabel(lineNo, expected[c]), "expected a number, got \"" + text + "\"");
      }
      if (!std::isfinite(v)) {
        return makeError(table.file, lineLabel(lineNo, expected[c]), "expected a finite number, got \"" + text + "\"");
      }
      table.values[c].push_back(v);
    }
    table.lineOfRow.push_back(lineNo);
  }
  if (!haveHeader) return makeError(table.file, "", "the file is empty (expected a header and rows)");
  if (table.lineOfRow.size() < 2) return makeError(table.file, "", "expected at least two rows");
  return table;
}

Status checkUniformAxis(const Table& table, std::size_t column, double first, double last) {
  const auto& a = table.values[column];
  const std::string& name = table.columns[column];
  const double tol = 1e-9;
  if (std::abs(a.front() - first) > tol) {
    return makeError(table.file, lineLabel(table.lineOfRow.front(), name),
                     "the table must start at " + std::to_string(first) + ", got " + std::to_string(a.front()));
  }
  const double step = a[1] - a[0];
  for (std::size_t i = 1; i < a.size(); ++i) {
    const double d = a[i] - a[i - 1];
    // Strictly increasing first (the clearer message), then even spacing (no gaps).
    if (!(d > 0.0)) {
      return makeError(
          table.file, lineLabel(table.lineOfRow[i], name),
          "values must increase strictly (" + std::to_string(a[i]) + " after " + std::to_string(a[i - 1]) + ")");
    }
    if (std::abs(d - step) > tol * std::max(1.0, std::abs(step))) {
      return makeError(table.file, lineLabel(table.lineOfRow[i], name),
                       "uneven step (a gap?): " + std::to_string(d) + " after steps of " + std::to_string(step));
    }
  }
  if (std::abs(a.back() - last) > tol) {
    return makeError(table.file, lineLabel(table.lineOfRow.back(), name),
                     "the table must end at " + std::to_string(last) + ", got " + std::to_string(a.back()));
  }
  return Status::success();
}

}  // namespace tako::aero::csv
