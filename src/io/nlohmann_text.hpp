#pragma once
/// Words for nlohmann::json values in error messages, for the reader that still uses nlohmann
/// (command streams): "wrong type: got a string (expected a number)".
#include <nlohmann/json.hpp>
#include <string_view>

namespace flowsculpt::io {

/// "null", "a boolean", "a number", "a string", "an array", "an object".
inline std::string_view json_type_name(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null:
      return "null";
    case T::boolean:
      return "a boolean";
    case T::number_integer:
    case T::number_unsigned:
    case T::number_float:
      return "a number";
    case T::string:
      return "a string";
    case T::array:
      return "an array";
    case T::object:
      return "an object";
    default:
      return "an unsupported value";  // binary or discarded: never from a parse of text
  }
}

}  // namespace flowsculpt::io
