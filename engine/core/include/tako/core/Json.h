#pragma once
/// core/Json: turning a JSON content file into a definition struct with precise
/// errors. A json::Reader walks one document; each json::Object reads fields into a
/// struct and remembers which keys it asked for, so finish() can report every
/// unknown field (with the nearest known name). Each error names the file and the
/// field's path ("kites[0].line_length_m") and says what was expected.
///
///   auto doc = json::parseFile(path);            // invalid JSON, NaN → error with line:column
///   json::Reader reader(*doc, path.string());
///   json::Object o = reader.root();
///   o.number("duration_s", def.durationS, json::Range::above(0));
///   o.optNumber("dt_s", def.dtS, json::Range::between(1e-4, 0.01));
///   TAKO_TRY(reader.finish());

#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tako::json {

using Json = nlohmann::json;
/// JSON that keeps keys in insertion order (for output people read).
using OrderedJson = nlohmann::ordered_json;

/// Parses a file. Errors: missing or unreadable file, invalid JSON (with line and
/// column), and NaN/Infinity literals (which JSON does not allow; named by field).
Result<Json> parseFile(const std::filesystem::path& path);
/// Parses text; `fileLabel` names it in errors.
Result<Json> parseText(std::string_view text, const std::string& fileLabel);

/// An allowed interval for a number.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool minExclusive = false;
  bool maxExclusive = false;

  static Range any() { return {}; }
  static Range atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
  static Range between(double lo, double hi) { return {lo, hi, false, false}; }
  bool contains(double x) const;
  /// "a number > 0", "a number in [1, 10]", …
  std::string describe() const;
};

/// A short description of a JSON value for error messages: `a string ("abc")`.
std::string describeValue(const Json& value);

class Reader;
class Object;

/// Any JSON value inside a document, with its path. Used for array items and for
/// fields that may take several forms (a name or an inline object).
class Value {
 public:
  Value(Reader& reader, const Json& value, std::string path) : m_reader(&reader), m_value(&value), m_path(std::move(path)) {}

  bool isObject() const { return m_value->is_object(); }
  bool isString() const { return m_value->is_string(); }
  bool isNumber() const { return m_value->is_number(); }
  bool isArray() const { return m_value->is_array(); }
  const Json& raw() const { return *m_value; }
  const std::string& path() const { return m_path; }

  /// The value as an object (records an error and returns nullopt otherwise).
  std::optional<Object> asObject() const;
  std::optional<double> asNumber(Range range = {}) const;
  std::optional<std::string> asString() const;
  /// Records an error at this value's path.
  void fail(const std::string& message) const;

 private:
  Reader* m_reader;
  const Json* m_value;
  std::string m_path;
};

/// One JSON object being read into a struct. Cheap to copy (a handle).
class Object {
 public:
  /// Required number, finite and inside `range`.
  void number(std::string_view key, double& out, Range range = {});
  /// Optional number; `out` keeps its default when absent. Returns whether present and valid.
  bool optNumber(std::string_view key, double& out, Range range = {});
  /// Required whole number in [lo, hi].
  void integer(std::string_view key, std::int64_t& out, std::int64_t lo, std::int64_t hi);
  bool optInteger(std::string_view key, std::int64_t& out, std::int64_t lo, std::int64_t hi);
  /// Optional unsigned 64-bit number (e.g. a seed).
  bool optUnsigned(std::string_view key, std::uint64_t& out);
  void string(std::string_view key, std::string& out);
  bool optString(std::string_view key, std::string& out);
  void boolean(std::string_view key, bool& out);
  bool optBoolean(std::string_view key, bool& out);
  /// A 3-vector written as [x, y, z], each component finite and inside `range`.
  void vec3(std::string_view key, Vec3& out, Range range = {});
  bool optVec3(std::string_view key, Vec3& out, Range range = {});

  /// A string that must be one of `options` (names listed in the error).
  template <class E>
  bool enumeration(std::string_view key, E& out, std::initializer_list<std::pair<const char*, E>> options, bool required = true);

  /// A nested object (required / optional).
  std::optional<Object> object(std::string_view key);
  std::optional<Object> optObject(std::string_view key);
  /// A field of any type (required / optional); nullopt when absent.
  std::optional<Value> value(std::string_view key);
  std::optional<Value> optValue(std::string_view key);
  /// Calls `each` for every item of an array field. Returns false when absent or not an array.
  bool array(std::string_view key, const std::function<void(const Value&, std::size_t)>& each,
             std::size_t minItems = 0, bool required = true);

  /// True when the key is present (and counts it as known).
  bool has(std::string_view key);
  /// Records an error at `key` (for checks across fields, e.g. "must be below max").
  void fail(std::string_view key, const std::string& message) const;
  /// The path of `key` in this object, e.g. "wind.speed_mps".
  std::string pathOf(std::string_view key) const;
  const std::string& path() const;
  Reader& reader() const { return *m_reader; }

 private:
  friend class Reader;
  friend class Value;
  Object(Reader& reader, std::size_t index) : m_reader(&reader), m_index(index) {}
  const Json* find(std::string_view key, bool required);
  Reader* m_reader;
  std::size_t m_index;
};

/// Walks one document and collects its errors.
class Reader {
 public:
  Reader(const Json& document, std::string file);
  /// A reader for a JSON object embedded in a larger file: paths in errors start at
  /// `basePath` (e.g. "kites[0].kite"), so they point into the file being read.
  Reader(const Json& document, std::string file, std::string basePath);

  /// The document's top level, which must be an object.
  std::optional<Object> root();
  /// Checks every object read for unknown fields, then returns the first error
  /// (with a count of the others) or success.
  Status finish();
  /// Records an error at `path`.
  void fail(const std::string& path, const std::string& message);
  const std::vector<Error>& errors() const { return m_errors; }
  bool hasErrors() const { return !m_errors.empty(); }
  const std::string& file() const { return m_file; }

 private:
  friend class Object;
  friend class Value;
  struct ObjectState {
    const Json* json;
    std::string path;
    std::set<std::string, std::less<>> known;
  };
  Object makeObject(const Json& json, std::string path);

  const Json* m_document;
  std::string m_file;
  std::string m_basePath;
  std::deque<ObjectState> m_objects;
  std::vector<Error> m_errors;
  bool m_finished = false;
};

// ---- template implementation ----

template <class E>
bool Object::enumeration(std::string_view key, E& out, std::initializer_list<std::pair<const char*, E>> options, bool required) {
  const Json* j = find(key, required);
  if (j == nullptr) return false;
  std::string names;
  for (const auto& [name, e] : options) {
    if (!names.empty()) names += ", ";
    names += '"';
    names += name;
    names += '"';
  }
  if (j->is_string()) {
    const auto& s = j->get_ref<const std::string&>();
    for (const auto& [name, e] : options) {
      if (s == name) {
        out = e;
        return true;
      }
    }
  }
  fail(key, "expected one of " + names + ", got " + describeValue(*j));
  return false;
}

}  // namespace tako::json
