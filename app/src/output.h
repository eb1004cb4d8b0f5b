#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace ge::app {

/// Prepares an output folder: creates it, refuses one that holds a finished result
/// (`marker`), and clears the leftovers of an interrupted run. Throws InputError.
void PrepareOutputDir(const std::filesystem::path& dir, const std::string& marker);

/// Creates the output folder of a resumable command (study, optimize), keeping what it
/// holds; throws InputError when it cannot be made.
std::filesystem::path MakeOutputDir(const std::string& out);

/// Writes the file whole or not at all: a temporary beside it, then a rename. A write that
/// fails (a full disk) throws InputError naming the file and the reason.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace ge::app
