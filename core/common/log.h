#pragma once
// The project's logging seam. spdlog is wrapped here once and included only from log.cc, so its
// (heavy) headers stay out of every other translation unit. Callers format with fmt or std::string.

#include <string_view>

namespace synergos::log {

enum class Level { kTrace, kDebug, kInfo, kWarn, kError, kOff };

void SetLevel(Level level);
/// Parses "trace", "debug", "info", "warn", "error" or "off".
/// @throws InvalidArgument for any other name.
Level ParseLevel(std::string_view name);

void Debug(std::string_view message);
void Info(std::string_view message);
void Warn(std::string_view message);
void Error(std::string_view message);

}  // namespace synergos::log
