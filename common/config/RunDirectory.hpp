#pragma once
// Checking a run directory without touching it (--check): prepareRunDirectory() creates it; this
// only says whether it could.
#include <string>

#include "common/config/CaseSettings.hpp"

namespace sphdem::config {

/// The run directory prepareRunDirectory() would use, after checking that it could be created
/// and written: it exists as a writable directory, or its nearest existing ancestor is a
/// writable directory. Creates nothing. Throws IoError naming the path and what is wrong.
std::string checkRunDirectory(const OutputSettings& o, const CaseSettings& c,
                              const std::string& override);

/// The longest path a Unix socket takes (sockaddr_un::sun_path, less its terminating NUL).
std::size_t maxSocketPathLength();

/// Checks an endpoint as a ZeroMQ address the coupler can bind: "ipc://PATH" with PATH no longer
/// than a Unix socket allows, or "tcp://HOST:PORT" with a port 1-65535. Throws ConfigError
/// naming `where` ("case.toml: [coupling] endpoint").
void checkEndpointSyntax(const std::string& endpoint, const std::string& where);

}  // namespace sphdem::config
