#include "Channel.hpp"

#include <zmq.hpp>

#include "Protocol.hpp"

namespace sphdem::coupling {

std::string bodyName(const v1::Envelope& e) {
  switch (e.body_case()) {
    case v1::Envelope::kHello: return "Hello";
    case v1::Envelope::kWelcome: return "Welcome";
    case v1::Envelope::kState: return "InterfaceState";
    case v1::Envelope::kForces: return "InterfaceForces";
    case v1::Envelope::kStop: return "Stop";
    case v1::Envelope::kError: return "Error";
    case v1::Envelope::kHeartbeat: return "Heartbeat";
    case v1::Envelope::kGoodbye: return "Goodbye";
    case v1::Envelope::kCheckpointDone: return "CheckpointDone";
    case v1::Envelope::BODY_NOT_SET: return "an empty Envelope";
  }
  return "an unknown body";
}

Channel::Channel(Kind kind, const std::string& endpoint, const std::string& identity)
    : context_(std::make_unique<zmq::context_t>(1)), kind_(kind), endpoint_(endpoint) {
  socket_ = std::make_unique<zmq::socket_t>(
      *context_, kind == Kind::Router ? zmq::socket_type::router : zmq::socket_type::dealer);
  socket_->set(zmq::sockopt::linger, 1000);  // let a final Stop/Goodbye leave on close (bounded)
  try {
    if (kind == Kind::Router) {
      socket_->set(zmq::sockopt::router_mandatory, 1);  // sending to an unknown peer fails loudly
      socket_->bind(endpoint);
    } else {
      socket_->set(zmq::sockopt::routing_id, identity);
      socket_->connect(endpoint);
    }
  } catch (const zmq::error_t& e) {
    throw CouplingError("cannot " + std::string(kind == Kind::Router ? "bind" : "connect to") +
                        " endpoint '" + endpoint + "': " + e.what() +
                        (kind == Kind::Router
                             ? " (is another coupler running, or the port in use?)"
                             : ""));
  }
}

Channel::~Channel() = default;

void Channel::send(v1::Envelope& e, const std::string& to, bool dontWait) {
  e.set_protocol_version(kProtocolVersion);
  e.set_sequence(++sequence_);
  e.SerializeToString(&buffer_);
  try {
    const auto flags = dontWait ? zmq::send_flags::dontwait : zmq::send_flags::none;
    if (kind_ == Kind::Router) {
      if (!socket_->send(zmq::buffer(to), zmq::send_flags::sndmore | flags))
        throw zmq::error_t();  // EAGAIN: the peer's queue is full
    }
    if (!socket_->send(zmq::buffer(buffer_), flags)) throw zmq::error_t();
  } catch (const zmq::error_t& err) {
    throw PeerError("cannot send " + bodyName(e) + (to.empty() ? "" : " to the " + to) + ": " +
                    err.what() + (kind_ == Kind::Router ? " (is it still connected?)" : ""));
  }
  bytesSent_ += buffer_.size();
  lastSend_ = std::chrono::steady_clock::now();
}

double Channel::secondsSinceSend() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - lastSend_).count();
}

std::optional<Received> Channel::receive(std::chrono::milliseconds timeout) {
  zmq::pollitem_t item{socket_->handle(), 0, ZMQ_POLLIN, 0};
  if (zmq::poll(&item, 1, timeout) == 0) return std::nullopt;
  Received r;
  zmq::message_t frame;
  if (kind_ == Kind::Router) {
    (void)socket_->recv(frame, zmq::recv_flags::none);
    r.from = frame.to_string();
    // Drain every remaining frame: exactly one payload frame is allowed.
  }
  (void)socket_->recv(frame, zmq::recv_flags::none);
  bool extra = false;
  while (socket_->get(zmq::sockopt::rcvmore)) {
    zmq::message_t more;
    (void)socket_->recv(more, zmq::recv_flags::none);
    extra = true;
  }
  std::string who = r.from.empty() ? "the coupler" : "the " + r.from;
  if (extra) throw CouplingError("malformed message from " + who + ": more than one frame");
  if (!r.envelope.ParseFromArray(frame.data(), static_cast<int>(frame.size())))
    throw CouplingError("malformed message from " + who + ": " + std::to_string(frame.size()) +
                        " bytes that are not a valid Envelope");
  return r;
}

}  // namespace sphdem::coupling
