#include "ParticipantTable.hpp"

namespace sphdem::coupling {

ParticipantTable::ParticipantTable() {
  for (Role r : kRoles) {
    ParticipantEntry& e = (*this)[r];
    e.role = r;
    e.routingId = roleName(r);
    e.name = roleName(r);
  }
}

std::optional<Role> ParticipantTable::roleOf(const std::string& id) const {
  for (const auto& e : rows_)
    if (e.routingId == id) return e.role;
  return std::nullopt;
}

bool ParticipantTable::allConnected() const {
  for (const auto& e : rows_)
    if (!e.connected) return false;
  return true;
}

const ParticipantEntry* ParticipantTable::firstWithout(bool ParticipantEntry::*capability) const {
  for (const auto& e : rows_)
    if (!(e.*capability)) return &e;
  return nullptr;
}

}  // namespace sphdem::coupling
