#pragma once
/// Errors for untrusted input (files, command-line values, devices): a returned value, never an
/// exception across layers and never a crash. Bugs use FS_ASSERT instead.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <variant>

namespace flowsculpt::core {

/// A user-facing error: one line that names where (file:line, field or device) and what.
struct Error {
  std::string message;
};

/// Either a value or an Error (like Jolt's Result<T>). Check ok() before value().
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}            // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}        // NOLINT(google-explicit-constructor)
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

/// Result for operations that return nothing on success.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error e) : err_(std::move(e.message)), failed_(true) {}  // NOLINT
  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  Error error() const { return {err_}; }

 private:
  std::string err_;
  bool failed_ = false;
};

[[noreturn]] inline void assert_fail(const char* expr, const char* msg, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: internal error: %s (%s)\n", file, line, msg, expr);
  std::abort();
}

}  // namespace flowsculpt::core

/// Checks a programming invariant (never user input); active in every build type.
#define FS_ASSERT(expr, msg) \
  ((expr) ? (void)0 : ::flowsculpt::core::assert_fail(#expr, msg, __FILE__, __LINE__))
