#pragma once
// A coupler in a thread and two participants in this process, on an ipc endpoint in a fresh
// temporary directory: the whole protocol runs for real over ZeroMQ, without the solvers.
#include <gtest/gtest.h>

#include <filesystem>
#include <future>
#include <string>

#include "Coupler.hpp"
#include "Participant.hpp"
#include "tests/support/TempDir.hpp"

namespace sphdem::coupling::testing {

class CouplerFixture : public ::testing::Test {
 protected:
  void SetUp() override { endpoint_ = "ipc://" + (dir_ / "c.ipc").string(); }

  CouplerOptions couplerOptions(std::uint64_t windows = 4, double timeout = 5.0) const {
    CouplerOptions o;
    o.endpoint = endpoint_;
    o.caseHash = "abc123";
    o.windowSize = 1e-3;
    o.endTime = 1e-3 * static_cast<double>(windows);
    o.timeoutSeconds = timeout;
    o.recordPath = (dir_ / "coupling.h5").string();
    o.recordMessages = true;
    return o;
  }
  ParticipantOptions participantOptions(Role role, double timeout = 5.0) const {
    ParticipantOptions o;
    o.name = role == Role::Fluid ? "test_fluid" : "test_solid";
    o.role = role;
    o.endpoint = endpoint_;
    o.caseHash = "abc123";
    o.timeoutSeconds = timeout;
    return o;
  }
  /// Starts the coupler; the future holds its exception, if any.
  std::future<void> startCoupler(CouplerOptions o) {
    return std::async(std::launch::async, [o] {
      Coupler c(o);
      c.run();
    });
  }
  /// The error message of a future's exception ("" if none).
  template <class T>
  static std::string errorOf(std::future<T>& f) {
    try {
      f.get();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }

  // A fixture object per test: each test has its own directory, removed after it.
  const testutil::TempDir tmp_{"sphdem_coupler"};
  const std::filesystem::path dir_ = tmp_.path();
  std::string endpoint_;
};

}  // namespace sphdem::coupling::testing
