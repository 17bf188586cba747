#pragma once
// World files: strict YAML reading (unknown keys, wrong types, NaN and out-of-range values
// are errors naming the file, line, field and value) and writing.

#include <string>

#include "activeslam/sim/world_spec.hpp"

namespace activeslam::sim {

/// Parses a world from YAML text. `source` names the text in error messages.
/// Checks every field on its own; see validate_world() for the checks across fields.
/// Throws WorldError.
WorldSpec parse_world_yaml(const std::string& yaml_text, const std::string& source);

/// Reads, parses and validates (validate_world) a world file. Throws WorldError.
WorldSpec load_world_file(const std::string& path);

/// Serialises a world to YAML that parse_world_yaml reads back to the same spec.
std::string world_to_yaml(const WorldSpec& world);

/// Resolves a --world argument: an existing path is taken as it is; a bare name
/// ("four_static" or "four_static.yaml") is looked up in the project's worlds/ folder
/// ($ACTIVESLAM_WORLDS_DIR, else the folder the build was configured with).
/// Throws WorldError if nothing is found.
std::string resolve_world_path(const std::string& name_or_path);

}  // namespace activeslam::sim
