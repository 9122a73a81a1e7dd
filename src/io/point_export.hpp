#pragma once
/// Export of a 3D fluid sketch as a point cloud ([seed001 §4.6]: "an export option in the OBJ
/// file format" so sketches can be edited in a 3D modelling application), plus binary PLY.
/// docs/export.md describes both formats and what Blender 3.4 makes of them.
///
/// Only active particles (ParticleFlag::kActive) are written, in index order. Positions are
/// written as stored (metres, the sketch's own axes; no axis conversion). Files are written
/// through core::write_file_atomic: a reader never sees a half-written file.
#include <cstddef>
#include <string>

#include "core/error.hpp"
#include "sketch3d/particles.hpp"

namespace flowsculpt::io {

/// Number of active particles (what an export writes).
std::size_t count_active(const sketch3d::Particles& particles);

/// Wavefront OBJ text: a comment header, then one `v x y z r g b` line per active particle
/// (with `colors`; r, g, b = sRGB byte / 255 in [0, 1], the widely read per-vertex colour
/// extension; alpha is not representable) or `v x y z` (without). No faces. Numbers are
/// written in their shortest round-trip form, so parsing gives back the exact floats and
/// round(255·r) gives back the exact byte.
std::string to_obj(const sketch3d::Particles& particles, bool colors = true);

/// Binary little-endian PLY (format 1.0), one vertex element per active particle with
/// properties `float x, y, z; uchar red, green, blue, alpha; float age` (20 bytes each,
/// packed, in that order). The header ends with "end_header\n".
std::string to_ply(const sketch3d::Particles& particles);

/// Writes to_obj() to `path` atomically. Errors: `PATH: cannot write file: ...`.
core::Status export_obj(const std::string& path, const sketch3d::Particles& particles,
                        bool colors = true);

/// Writes to_ply() to `path` atomically. Errors: `PATH: cannot write file: ...`.
core::Status export_ply(const std::string& path, const sketch3d::Particles& particles);

}  // namespace flowsculpt::io
