#pragma once
// Suspension is not death. A process stopped (Ctrl-Z, SIGSTOP of its group) and continued
// finds every deadline it was waiting on long past, although its peers, stopped with it, were
// silent only because nobody ran. The kernel sends SIGCONT when it continues; this counts them,
// and every wait that keeps a deadline on a peer (Participant, HubLink) starts its clock again
// when the count has changed. A peer that was really frozen while this process ran still
// misses its deadline: this process got no SIGCONT.
#include <cstdint>

namespace sphdem::coupling {

/// Installs the SIGCONT counter (once per process; a handler the host program had is called
/// after it). Safe to call from several threads and many times.
void watchForResume();

/// SIGCONTs received since watchForResume().
std::uint64_t resumeCount();

}  // namespace sphdem::coupling
