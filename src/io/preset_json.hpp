#pragma once
/// Preset files ([seed001 §4.6] "save and restore configurations as presets"): a small,
/// strict, human-editable JSON form of sketch3d::Preset — brush, modulations, fluid and
/// tool settings. docs/presets.md documents every key, unit, range and default.
///
/// Read by the strict positioned reader of every user-written file (core/json_reader.hpp).
/// Every error is one line, `FILE:LINE:COL: FIELD: what`, e.g.
///   presets/x.json:7:13: brush.size: must be in (0, 1] m, got 3
///   presets/x.json:4:5: brush.colour: unknown key (did you mean "color"?)
/// Lines and columns are 1-based (columns count code points). Unknown keys, keys given twice,
/// wrong types and out-of-range values are errors; missing keys take the defaults of
/// sketch3d::Preset. Parsing never throws.
#include <cstddef>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "sketch3d/preset.hpp"

namespace flowsculpt::io {

/// The largest preset file accepted [bytes] (1 MiB; real presets are about 1 KiB).
inline constexpr std::size_t kMaxPresetFileBytes = std::size_t{1} << 20;
/// The deepest nesting of arrays and objects accepted.
inline constexpr int kMaxPresetJsonDepth = 32;
/// The most JSON values (numbers, strings, arrays, ...) one file may hold; bounds memory (a
/// preset with every key and 16 modulations holds about 200).
inline constexpr std::size_t kMaxPresetJsonValues = std::size_t{1} << 16;
/// The format version written to and accepted from the "version" key.
inline constexpr int kPresetFormatVersion = 1;

/// Reads and validates the preset file at `path`. Errors name the file as given.
core::Result<sketch3d::Preset> load_preset(const std::string& path);

/// Parses and validates preset JSON from memory; `name_for_errors` starts every message.
core::Result<sketch3d::Preset> parse_preset(std::string_view text,
                                            const std::string& name_for_errors);

/// The preset as pretty-printed JSON with every key explicit (floats in their shortest
/// round-trip form), so that parse_preset(preset_to_json(p)) == p for every valid p.
std::string preset_to_json(const sketch3d::Preset& preset);

/// Validates (sketch3d::validate) and writes preset_to_json() to `path` through
/// core::write_file_atomic: the file is either replaced whole or left as it was. An invalid
/// preset is refused with `PATH: cannot save preset: FIELD: what`.
core::Status save_preset(const std::string& path, const sketch3d::Preset& preset);

}  // namespace flowsculpt::io
