#pragma once
/// Cheap shape checks on a received WebSocket text message, before any JSON parsing: the
/// client forwards frames to the frame parser unparsed and only sorts out what is plainly not
/// a frame (docs/leap-websocket.md).
#include <cstdint>
#include <string_view>

namespace flowsculpt::input {

/// What a text message looks like from its first and last characters.
enum class MessageClass : std::uint8_t {
  kObject,     ///< starts with '{' and ends with '}' (JSON whitespace aside): a frame candidate
  kEvent,      ///< an object whose first key is "event": a service event, not a frame
  kNotObject,  ///< anything else (empty, an array, garbage): not a frame
};

/// Classifies `text` by looking at its ends only; O(1) apart from leading/trailing whitespace.
/// A kObject may still be malformed inside; the frame parser decides that.
inline MessageClass classify_message(std::string_view text) {
  auto is_ws = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  std::size_t b = 0;
  std::size_t e = text.size();
  while (b < e && is_ws(text[b])) ++b;
  while (e > b && is_ws(text[e - 1])) --e;
  if (e - b < 2 || text[b] != '{' || text[e - 1] != '}') return MessageClass::kNotObject;
  std::size_t k = b + 1;
  while (k < e && is_ws(text[k])) ++k;
  constexpr std::string_view kEventKey = "\"event\"";
  if (text.substr(k, kEventKey.size()) == kEventKey) return MessageClass::kEvent;
  return MessageClass::kObject;
}

}  // namespace flowsculpt::input
