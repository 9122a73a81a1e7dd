#pragma once
/// What every fuzz target checks: libFuzzer's bytes as text, and that a read which fails says so
/// in one line that names the input. A check that does not hold aborts (libFuzzer keeps the
/// input as a finding).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace flowsculpt::fuzz {

/// The input as text (or bytes) for the parser under test.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Aborts unless `holds`: a property that every input must keep.
inline void require(bool holds) {
  if (!holds) {
    std::abort();
  }
}

/// Aborts unless `message` is one line (no '\n' or '\r') that starts with `prefix`.
inline void require_one_line(const std::string& message, std::string_view prefix) {
  require(message.find_first_of("\n\r") == std::string::npos && message.rfind(prefix, 0) == 0);
}

/// Whether the read `r` failed; its error must then be one line starting with `prefix`.
template <class T>
bool failed_in_one_line(const core::Result<T>& r, std::string_view prefix) {
  if (!r.ok()) {
    require_one_line(r.error().message, prefix);
  }
  return !r.ok();
}

/// The check of a text reader that has a writer: `parse(text, "fuzz.json")` gives a value or
/// one error line naming fuzz.json; a value written by `write` must read again (and, with
/// `compare`, come back equal). Returns the first read for the target's own checks.
template <class Parse, class Write>
auto round_trip(std::string_view text, Parse parse, Write write, bool compare = false) {
  auto r = parse(text, "fuzz.json");
  if (!failed_in_one_line(r, "fuzz.json:")) {
    auto again = parse(write(r.value()), "fuzz.json");
    require(again.ok());
    if constexpr (requires { again.value() == r.value(); }) {
      require(!compare || again.value() == r.value());
    }
  }
  return r;
}

}  // namespace flowsculpt::fuzz
