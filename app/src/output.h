#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace ge::app {

/// Prepares an output folder: creates it, refuses one that holds a finished result
/// (`marker`), and clears the leftovers of an interrupted run. Throws InputError.
void PrepareOutputDir(const std::filesystem::path& dir, const std::string& marker);

/// Writes the file whole or not at all: a temporary beside it, then a rename.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

/// A 64-bit value as 16 hex digits (JSON numbers lose precision past 2^53).
std::string Hex64(std::uint64_t value);

}  // namespace ge::app
