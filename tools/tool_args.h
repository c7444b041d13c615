#pragma once
// Command-line helpers shared by the tools (synergos-learn, synergos-recorded-task).

#include <cstdlib>
#include <string>

#include "core/common/error.h"

namespace synergos::tools {

/// The value after option argv[i] (advancing i). @throws InvalidArgument naming the option.
inline std::string NeedValue(int& i, int argc, char** argv) {
  if (i + 1 >= argc) throw InvalidArgument(argv[i], "expected a value");
  return argv[++i];
}

/// The directory in environment variable `env` when set and not empty, else `fallback`.
inline std::string DirFromEnv(const char* env, const char* fallback) {
  const char* value = std::getenv(env);
  return value != nullptr && *value != '\0' ? std::string(value) : std::string(fallback);
}

}  // namespace synergos::tools
