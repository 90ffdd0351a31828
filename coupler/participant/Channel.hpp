#pragma once
// One ZeroMQ socket carrying Envelope messages, one message per frame, with a deadline on
// every receive. The coupler binds a ROUTER; each participant connects a DEALER whose routing
// id is its role ("fluid" or "solid").
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "coupling.pb.h"

namespace zmq {
class context_t;
class socket_t;
}  // namespace zmq

namespace sphdem::coupling {

struct Received {
  std::string from;  // routing id of the sender (ROUTER side), empty on the DEALER side
  v1::Envelope envelope;
};

class Channel {
 public:
  enum class Kind { Router, Dealer };
  /// Router: binds `endpoint`. Dealer: connects to it with routing id `identity`.
  /// Throws CouplingError with the endpoint if binding fails (port in use, bad path).
  Channel(Kind kind, const std::string& endpoint, const std::string& identity = {});
  ~Channel();
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  /// Stamps protocol version and sequence number and sends. `to` is the routing id (Router).
  /// With `dontWait`, a full queue is an error instead of a wait (PeerError).
  void send(v1::Envelope& e, const std::string& to = {}, bool dontWait = false);
  /// Waits at most `timeout` for one message. Returns nullopt on timeout. Throws
  /// CouplingError on a frame that is not a valid Envelope (naming the sender and size).
  std::optional<Received> receive(std::chrono::milliseconds timeout);

  const std::string& endpoint() const { return endpoint_; }
  /// Bytes sent and received so far (payload).
  std::size_t bytesSent() const { return bytesSent_; }
  /// Seconds since the last send (for heartbeats).
  double secondsSinceSend() const;

 private:
  std::unique_ptr<zmq::context_t> context_;
  std::unique_ptr<zmq::socket_t> socket_;
  Kind kind_;
  std::string endpoint_;
  std::uint64_t sequence_ = 0;
  std::size_t bytesSent_ = 0;
  std::string buffer_;
  std::chrono::steady_clock::time_point lastSend_ = std::chrono::steady_clock::now();
};

/// Human-readable name of an Envelope's body ("InterfaceState", ...).
std::string bodyName(const v1::Envelope& e);

}  // namespace sphdem::coupling
