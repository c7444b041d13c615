#include "core/common/log.h"

#include <spdlog/spdlog.h>

#include <string>

#include "core/common/error.h"

namespace synergos::log {

void SetLevel(Level level) {
  static constexpr spdlog::level::level_enum kMap[] = {
      spdlog::level::trace, spdlog::level::debug, spdlog::level::info,
      spdlog::level::warn,  spdlog::level::err,   spdlog::level::off};
  spdlog::set_level(kMap[static_cast<int>(level)]);
}

Level ParseLevel(std::string_view name) {
  if (name == "trace") return Level::kTrace;
  if (name == "debug") return Level::kDebug;
  if (name == "info") return Level::kInfo;
  if (name == "warn") return Level::kWarn;
  if (name == "error") return Level::kError;
  if (name == "off") return Level::kOff;
  throw InvalidArgument("log_level", "expected one of trace, debug, info, warn, error, off; got '" +
                                         std::string(name) + "'");
}

void Debug(std::string_view message) { spdlog::debug("{}", message); }
void Info(std::string_view message) { spdlog::info("{}", message); }
void Warn(std::string_view message) { spdlog::warn("{}", message); }
void Error(std::string_view message) { spdlog::error("{}", message); }

}  // namespace synergos::log
