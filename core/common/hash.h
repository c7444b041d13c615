#pragma once
#include <string>
#include <string_view>

namespace synergos {

/// SHA-256 of `bytes`, as 64 lower-case hex digits.
std::string Sha256Hex(std::string_view bytes);

/// Reads a whole file into a string.
/// @throws NotFound if the file cannot be opened.
std::string ReadFile(const std::string& path);

}  // namespace synergos
