#include "common/Log.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "common/Error.hpp"

namespace sphdem {

void setupLogging(const std::string& program, const std::string& level,
                  const std::string& logFile) {
  auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off")
    throw UserError("--log-level '" + level +
                    "' is not a level. Allowed: trace, debug, info, warn, error, off");
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!logFile.empty())
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(logFile, true));
  auto logger = std::make_shared<spdlog::logger>(program, sinks.begin(), sinks.end());
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

}  // namespace sphdem
