// A Model as bytes and back: robodyn's versioned binary model format (docs/architecture.md,
// "Serialization").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "robodyn/model.hpp"

namespace robodyn {

/// The version that serialize writes and the only one deserialize reads. It is raised whenever
/// the layout changes (a field added, removed or read differently).
constexpr std::uint32_t model_format_version = 2;

/// `model` as bytes: the 8-byte magic "\x89robodyn", the format version (uint32), then every
/// field that is not derived from others, little-endian (doubles as their IEEE-754 bits, int32,
/// uint64 counts, strings as a uint64 length and their bytes). deserialize gives the same model
/// bit for bit, on any platform.
std::string serialize(const Model& model);

/// The model of serialize's bytes. Throws ModelError, saying what and where, for anything else:
/// another magic, an unknown version, truncated data, trailing bytes, counts that the remaining
/// bytes cannot hold (nothing is allocated for them), and a model the builders would refuse
/// (NaN or infinite values, bad rotations, axes, limits, names, tree order, frame bodies,
/// coordinate map, motors or friction). The derived fields (B_m, the coordinate names and limits
/// of a model without a map) are rebuilt by the builders.
Model deserialize(std::string_view bytes);

/// Writes serialize(model) to the file `path` (replaced if it exists). Throws ModelError when
/// the file cannot be written.
void save_model(const Model& model, const std::string& path);

/// The model saved by save_model in the file `path`. Throws ModelError when the file cannot be
/// read (missing, a directory, unreadable) or deserialize refuses its bytes.
Model load_model(const std::string& path);

}  // namespace robodyn
