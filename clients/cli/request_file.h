#pragma once
// Request files: a request message written in the protobuf JSON mapping (field names in
// snake_case or lowerCamelCase, enums by name), or the same tree in YAML when this build has
// libyaml (`YamlSupported()`).

#include <google/protobuf/message.h>

#include <nlohmann/json.hpp>
#include <string>

namespace synergos::cli {

/// The whole file; UsageError naming `what` (the flag) when it cannot be read.
std::string ReadFile(const std::string& path, const std::string& what);

/// True when this build reads YAML files (libyaml found at build time).
bool YamlSupported();

/// Parses a JSON file, or a YAML file (`.yaml`, `.yml`), into a JSON tree. UsageError on failure.
nlohmann::json LoadDocument(const std::string& path, const std::string& what);

/// Fills `message` from a document tree (protobuf JSON mapping; unknown fields are errors).
void JsonToMessage(const nlohmann::json& doc, google::protobuf::Message* message, const std::string& what);

/// LoadDocument then JsonToMessage: a request file into its request message.
void LoadRequestFile(const std::string& path, google::protobuf::Message* message, const std::string& what);

}  // namespace synergos::cli
