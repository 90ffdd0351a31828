#pragma once
// The exit codes every program and script of the project uses (README, "Exit codes").
namespace sphdem {

enum ExitCode : int {
  kSuccess = 0,
  kRunFailure = 1,    // the run itself failed: a blow-up (NumericalError), an I/O fault mid-run
  kInputError = 2,    // the input is wrong: command line, case file, a file it names (UserError)
  kPeerFailure = 3,   // the other side of a coupled run: dead, silent past its deadline, stopped
                      // us, or sent a message that breaks the protocol (coupling::CouplingError)
  kCheckFailed = 4,   // ran to the end, but a check did not pass: a validation target missed, a
                      // regression against the baseline, a replay that differs from its record
};

}  // namespace sphdem
