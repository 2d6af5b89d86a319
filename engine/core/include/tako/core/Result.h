#pragma once
/// core/Result: errors that name the file, the field and what was expected, and a
/// Result<T> that carries either a value or such an error. Bad files and bad input
/// return these; programmer errors are asserts. No exceptions cross module APIs.

#include <cassert>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace tako {

/// A user-facing error: where it happened and what was expected.
struct Error {
  std::string file;     ///< the file (or source label such as "<scenario>"); may be empty
  std::string field;    ///< the field's path inside it, e.g. "kites[0].line_length_m"; may be empty
  std::string message;  ///< what was wrong and what was expected

  /// "file: field: message", leaving out the parts that are empty.
  std::string describe() const;
};

/// Makes an Error (a shorthand that reads well at the call site).
inline Error makeError(std::string file, std::string field, std::string message) {
  return Error{std::move(file), std::move(field), std::move(message)};
}

/// Either a T or an Error.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : m_data(std::move(value)) {}          // NOLINT: implicit by design
  Result(Error error) : m_data(std::move(error)) {}      // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(m_data); }
  explicit operator bool() const { return ok(); }

  T& value() & { assert(ok()); return std::get<T>(m_data); }
  const T& value() const& { assert(ok()); return std::get<T>(m_data); }
  T&& value() && { assert(ok()); return std::get<T>(std::move(m_data)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { assert(!ok()); return std::get<Error>(m_data); }

 private:
  std::variant<T, Error> m_data;
};

/// Success or an Error, with no value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : m_error(std::move(error)) {}  // NOLINT: implicit by design
  static Status success() { return {}; }

  bool ok() const { return !m_error.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { assert(!ok()); return *m_error; }

 private:
  std::optional<Error> m_error;
};

}  // namespace tako

/// Propagates a failed Status or Result from an expression returning one.
#define TAKO_TRY(expr)                                  \
  do {                                                  \
    auto&& takoTryResult_ = (expr);                     \
    if (!takoTryResult_.ok()) return takoTryResult_.error(); \
  } while (false)
