#include "tako/core/Json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace tako::json {
namespace {

std::string formatNumber(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string joinPath(const std::string& base, std::string_view key) {
  if (base.empty()) return std::string(key);
  return base + "." + std::string(key);
}

// Levenshtein distance, for "did you mean" hints on unknown fields.
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Line and column (1-based) of a byte offset.
std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// The key whose value starts at or before `offset`: the last `"key" :` before it.
std::string keyBefore(std::string_view text, std::size_t offset) {
  std::size_t colon = text.rfind(':', std::min(offset, text.size() - 1));
  if (colon == std::string_view::npos) return {};
  std::size_t close = text.rfind('"', colon);
  if (close == std::string_view::npos || close == 0) return {};
  std::size_t open = text.rfind('"', close - 1);
  if (open == std::string_view::npos) return {};
  return std::string(text.substr(open + 1, close - open - 1));
}

// Tracks the path while parsing, to report duplicate keys (which nlohmann would
// otherwise resolve silently by keeping the last one).
struct PathTracker {
  struct Frame {
    bool isObject;
    std::set<std::string> keys;
    std::string key;
    long index = -1;
  };
  std::vector<Frame> frames;
  std::string duplicatePath;

  std::string path() const {
    std::string out;
    for (const Frame& f : frames) {
      if (f.isObject) {
        if (!f.key.empty()) out = joinPath(out, f.key);
      } else if (f.index >= 0) {
        // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
        out += '[';
        out += std::to_string(f.index);
        out += ']';
      }
    }
    return out;
  }
  void elementStarts() {
    if (!frames.empty() && !frames.back().isObject) ++frames.back().index;
  }
};

}  // namespace

bool Range::contains(double x) const {
  if (minExclusive ? !(x > min) : !(x >= min)) return false;
  if (maxExclusive ? !(x < max) : !(x <= max)) return false;
  return true;
}

std::string Range::describe() const {
  const bool hasMin = std::isfinite(min), hasMax = std::isfinite(max);
  if (!hasMin && !hasMax) return "a finite number";
  if (hasMin && !hasMax) return std::string("a number ") + (minExclusive ? "> " : ">= ") + formatNumber(min);
  if (!hasMin) return std::string("a number ") + (maxExclusive ? "< " : "<= ") + formatNumber(max);
  return std::string("a number in ") + (minExclusive ? "(" : "[") + formatNumber(min) + ", " + formatNumber(max) +
         (maxExclusive ? ")" : "]");
}

std::string describeValue(const Json& value) {
  std::string dumped = value.dump();
  if (dumped.size() > 40) dumped = dumped.substr(0, 37) + "...";
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean (" + dumped + ")";
    case Json::value_t::string: return "a string (" + dumped + ")";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "the number " + dumped;
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array of " + std::to_string(value.size());
    default: return dumped;
  }
}

Result<Json> parseText(std::string_view text, const std::string& fileLabel) {
  PathTracker tracker;
  auto callback = [&tracker](int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
        tracker.elementStarts();
        tracker.frames.push_back({true, {}, {}, -1});
        break;
      case E::array_start:
        tracker.elementStarts();
        tracker.frames.push_back({false, {}, {}, -1});
        break;
      case E::object_end:
      case E::array_end:
        if (!tracker.frames.empty()) tracker.frames.pop_back();
        break;
      case E::key: {
        PathTracker::Frame& top = tracker.frames.back();
        std::string key = parsed.get<std::string>();
        top.key = key;
        if (!top.keys.insert(key).second && tracker.duplicatePath.empty()) tracker.duplicatePath = tracker.path();
        break;
      }
      case E::value:
        tracker.elementStarts();
        break;
    }
    return true;
  };
  Json doc;
  try {
    doc = Json::parse(text.begin(), text.end(), callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const Json::parse_error& e) {
    const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, column] = lineColumn(text, offset);
    // Find the start of the offending token to recognise NaN / Infinity.
    std::size_t tokenStart = offset;
    while (tokenStart > 0 && (std::isalpha(static_cast<unsigned char>(text[tokenStart - 1])) || text[tokenStart - 1] == '-'))
      --tokenStart;
    std::string token;
    for (std::size_t i = tokenStart; i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '-'); ++i)
      token += text[i];
    std::string lower = token;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const std::string where = "line " + std::to_string(line) + ", column " + std::to_string(column);
    if (lower == "nan" || lower == "-nan" || lower == "infinity" || lower == "-infinity" || lower == "inf" || lower == "-inf") {
      return makeError(fileLabel, keyBefore(text, tokenStart),
                       "expected a finite number, got " + token + " (" + where + "; JSON has no NaN or infinity)");
    }
    std::string what = e.what();
    // nlohmann's text is "[json.exception.parse_error.101] parse error at line 3, column 5: ...": keep the reason.
    if (auto pos = what.find(": "); pos != std::string::npos) what = what.substr(pos + 2);
    if (auto pos = what.find(": "); pos != std::string::npos && what.rfind("syntax error", 0) == 0) what = what.substr(pos + 2);
    return makeError(fileLabel, "", "invalid JSON at " + where + ": " + what);
  } catch (const Json::out_of_range&) {
    // A number too large for a double (e.g. 1e999): the key being read names the field.
    return makeError(fileLabel, tracker.path(), "expected a finite number, got a number too large to represent");
  } catch (const Json::exception& e) {
    return makeError(fileLabel, tracker.path(), std::string("cannot read the JSON: ") + e.what());
  }
  if (!tracker.duplicatePath.empty())
    return makeError(fileLabel, tracker.duplicatePath, "field appears more than once; each field must be given once");
  return doc;
}

Result<Json> parseFile(const std::filesystem::path& path) {
  const std::string label = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return makeError(label, "", "file not found");
  if (std::filesystem::is_directory(path, ec)) return makeError(label, "", "expected a file, found a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(label, "", "cannot open the file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parseText(buffer.str(), label);
}

// ---- Value ----

std::optional<Object> Value::asObject() const {
  if (!m_value->is_object()) {
    fail("expected an object, got " + describeValue(*m_value));
    return std::nullopt;
  }
  return m_reader->makeObject(*m_value, m_path);
}

std::optional<double> Value::asNumber(Range range) const {
  if (!m_value->is_number()) {
    fail("expected " + range.describe() + ", got " + describeValue(*m_value));
    return std::nullopt;
  }
  const double x = m_value->get<double>();
  if (!std::isfinite(x) || !range.contains(x)) {
    fail("expected " + range.describe() + ", got " + formatNumber(x));
    return std::nullopt;
  }
  return x;
}

std::optional<std::string> Value::asString() const {
  if (!m_value->is_string()) {
    fail("expected a string, got " + describeValue(*m_value));
    return std::nullopt;
  }
  return m_value->get<std::string>();
}

void Value::fail(const std::string& message) const { m_reader->fail(m_path, message); }

// ---- Object ----

const std::string& Object::path() const { return m_reader->m_objects[m_index].path; }

std::string Object::pathOf(std::string_view key) const { return joinPath(path(), key); }

void Object::fail(std::string_view key, const std::string& message) const { m_reader->fail(pathOf(key), message); }

bool Object::has(std::string_view key) {
  auto& state = m_reader->m_objects[m_index];
  state.known.insert(std::string(key));
  return state.json->contains(key);
}

const Json* Object::find(std::string_view key, bool required) {
  auto& state = m_reader->m_objects[m_index];
  state.known.insert(std::string(key));
  auto it = state.json->find(key);
  if (it == state.json->end()) {
    if (required) fail(key, "missing required field");
    return nullptr;
  }
  return &*it;
}

bool Object::optNumber(std::string_view key, double& out, Range range) {
  const Json* j = find(key, false);
  if (j == nullptr) return false;
  if (auto x = Value(*m_reader, *j, pathOf(key)).asNumber(range)) {
    out = *x;
    return true;
  }
  return false;
}

void Object::number(std::string_view key, double& out, Range range) {
  if (find(key, true) != nullptr) optNumber(key, out, range);
}

bool Object::optInteger(std::string_view key, std::int64_t& out, std::int64_t lo, std::int64_t hi) {
  const Json* j = find(key, false);
  if (j == nullptr) return false;
  const std::string expected = "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!j->is_number()) {
    fail(key, "expected " + expected + ", got " + describeValue(*j));
    return false;
  }
  const double x = j->get<double>();
  if (!std::isfinite(x) || x != std::floor(x) || x < static_cast<double>(lo) || x > static_cast<double>(hi)) {
    fail(key, "expected " + expected + ", got " + j->dump());
    return false;
  }
  out = j->is_number_integer() ? j->get<std::int64_t>() : static_cast<std::int64_t>(x);
  return true;
}

void Object::integer(std::string_view key, std::int64_t& out, std::int64_t lo, std::int64_t hi) {
  if (find(key, true) != nullptr) optInteger(key, out, lo, hi);
}

bool Object::optUnsigned(std::string_view key, std::uint64_t& out) {
  const Json* j = find(key, false);
  if (j == nullptr) return false;
  if (j->is_number_unsigned()) {
    out = j->get<std::uint64_t>();
    return true;
  }
  if (j->is_number_integer() && j->get<std::int64_t>() >= 0) {
    out = static_cast<std::uint64_t>(j->get<std::int64_t>());
    return true;
  }
  fail(key, "expected a whole number >= 0, got " + describeValue(*j));
  return false;
}

bool Object::optString(std::string_view key, std::string& out) {
  const Json* j = find(key, false);
  if (j == nullptr) return false;
  if (!j->is_string()) {
    fail(key, "expected a string, got " + describeValue(*j));
    return false;
  }
  out = j->get<std::string>();
  return true;
}

void Object::string(std::string_view key, std::string& out) {
  if (find(key, true) != nullptr) optString(key, out);
}

bool Object::optBoolean(std::string_view key, bool& out) {
  const Json* j = find(key, false);
  if (j == nullptr) return false;
  if (!j->is_boolean()) {
    fail(key, "expected true or false, got " + describeValue(*j));
    return false;
  }
  out = j->get<bool>();
  return true;
}

void Object::boolean(std::string_view key, bool& out) {
  if (find(key, true) != nullptr) optBoolean(key, out);
}

bool Object::optVec3(std::string_view key, Vec3& out, Range range) {
  const Json* j = find(key, false);
  if (j == nullptr) return false;
  if (!j->is_array() || j->size() != 3) {
    fail(key, "expected [x, y, z] (3 numbers), got " + describeValue(*j));
    return false;
  }
  Vec3 v;
  bool good = true;
  for (std::size_t i = 0; i < 3; ++i) {
    auto x = Value(*m_reader, (*j)[i], pathOf(key) + "[" + std::to_string(i) + "]").asNumber(range);
    if (x) v[static_cast<Eigen::Index>(i)] = *x;
    else good = false;
  }
  if (good) out = v;
  return good;
}

void Object::vec3(std::string_view key, Vec3& out, Range range) {
  if (find(key, true) != nullptr) optVec3(key, out, range);
}

std::optional<Object> Object::optObject(std::string_view key) {
  const Json* j = find(key, false);
  if (j == nullptr) return std::nullopt;
  return Value(*m_reader, *j, pathOf(key)).asObject();
}

std::optional<Object> Object::object(std::string_view key) {
  if (find(key, true) == nullptr) return std::nullopt;
  return optObject(key);
}

std::optional<Value> Object::optValue(std::string_view key) {
  const Json* j = find(key, false);
  if (j == nullptr) return std::nullopt;
  return Value(*m_reader, *j, pathOf(key));
}

std::optional<Value> Object::value(std::string_view key) {
  if (find(key, true) == nullptr) return std::nullopt;
  return optValue(key);
}

bool Object::array(std::string_view key, const std::function<void(const Value&, std::size_t)>& each, std::size_t minItems,
                   bool required) {
  const Json* j = find(key, required);
  if (j == nullptr) return false;
  if (!j->is_array()) {
    fail(key, "expected an array, got " + describeValue(*j));
    return false;
  }
  if (j->size() < minItems) {
    fail(key, "expected at least " + std::to_string(minItems) + " item(s), got " + std::to_string(j->size()));
    return false;
  }
  const std::string base = pathOf(key);
  for (std::size_t i = 0; i < j->size(); ++i) each(Value(*m_reader, (*j)[i], base + "[" + std::to_string(i) + "]"), i);
  return true;
}

// ---- Reader ----

Reader::Reader(const Json& document, std::string file) : m_document(&document), m_file(std::move(file)) {}

Reader::Reader(const Json& document, std::string file, std::string basePath)
    : m_document(&document), m_file(std::move(file)), m_basePath(std::move(basePath)) {}

Object Reader::makeObject(const Json& json, std::string path) {
  m_objects.push_back({&json, std::move(path), {}});
  return Object(*this, m_objects.size() - 1);
}

std::optional<Object> Reader::root() {
  if (!m_document->is_object()) {
    fail(m_basePath, "expected a JSON object" + std::string(m_basePath.empty() ? " at the top level" : "") + ", got " +
                         describeValue(*m_document));
    return std::nullopt;
  }
  return makeObject(*m_document, m_basePath);
}

void Reader::fail(const std::string& path, const std::string& message) { m_errors.push_back(makeError(m_file, path, message)); }

Status Reader::finish() {
  if (!m_finished) {
    m_finished = true;
    for (const ObjectState& state : m_objects) {
      for (auto it = state.json->begin(); it != state.json->end(); ++it) {
        if (state.known.count(it.key()) != 0) continue;
        std::string message = "unknown field";
        std::string best;
        std::size_t bestDistance = 4;  // suggest only close names
        for (const std::string& k : state.known) {
          const std::size_t d = editDistance(it.key(), k);
          if (d < bestDistance) {
            bestDistance = d;
            best = k;
          }
        }
        if (!best.empty()) message += " (did you mean \"" + best + "\"?)";
        if (!state.known.empty()) {
          std::string names;
          for (const std::string& k : state.known) names += (names.empty() ? "" : ", ") + k;
          message += "; known fields here: " + names;
        }
        m_errors.push_back(makeError(m_file, joinPath(state.path, it.key()), message));
      }
    }
  }
  if (m_errors.empty()) return Status::success();
  Error first = m_errors.front();
  if (m_errors.size() > 1) first.message += " (and " + std::to_string(m_errors.size() - 1) + " more error(s) in this file)";
  return first;
}

}  // namespace tako::json
