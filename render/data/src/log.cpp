// See log.h. Lines are written with one fputs so concurrent workers do not interleave them.
#include "halogen/render/log.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace halogen {

LogLevel log_threshold() {
  static const LogLevel threshold = [] {
    const char* env = std::getenv("HALOGEN_LOG");
    if (!env) return LogLevel::info;
    if (std::strcmp(env, "debug") == 0) return LogLevel::debug;
    if (std::strcmp(env, "warning") == 0) return LogLevel::warning;
    if (std::strcmp(env, "error") == 0) return LogLevel::error;
    return LogLevel::info;
  }();
  return threshold;
}

void log_message(LogLevel level, const char* fmt, ...) {
  if (level < log_threshold()) return;
  static const char* const prefix[] = {"debug", "info", "warning", "error"};
  char line[2048];
  int n = std::snprintf(line, sizeof line, "halogen %s: ", prefix[static_cast<int>(level)]);
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(line + n, sizeof line - n - 1, fmt, args);
  va_end(args);
  std::size_t len = std::strlen(line);
  line[len] = '\n';
  line[len + 1] = '\0';
  std::fputs(line, stderr);
}

}  // namespace halogen
