// The CLI's exit codes (docs/design.md §5), shared by the commands and the
// editor they start.
#pragma once

namespace formsim {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitContacts = 3;
constexpr int kExitGoalMissed = 4;  // run --strict: completed without contacts, goal not reached

}  // namespace formsim
