// Logging for the Halogen libraries above spu_jobs/ecs: one printf-style line per message on
// stderr, prefixed with the level. The level threshold comes from HALOGEN_LOG
// (debug|info|warning|error, default info) and is the only global state besides the stream.
#pragma once

namespace halogen {

enum class LogLevel { debug = 0, info = 1, warning = 2, error = 3 };

LogLevel log_threshold();
void log_message(LogLevel level, const char* fmt, ...) __attribute__((format(printf, 2, 3)));

}  // namespace halogen

#define HALOGEN_LOG_DEBUG(...) ::halogen::log_message(::halogen::LogLevel::debug, __VA_ARGS__)
#define HALOGEN_LOG_INFO(...) ::halogen::log_message(::halogen::LogLevel::info, __VA_ARGS__)
#define HALOGEN_LOG_WARN(...) ::halogen::log_message(::halogen::LogLevel::warning, __VA_ARGS__)
#define HALOGEN_LOG_ERROR(...) ::halogen::log_message(::halogen::LogLevel::error, __VA_ARGS__)
