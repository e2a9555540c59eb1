// Runs work in a forked child process under a wall-clock deadline. Used for
// library calls that cannot be interrupted (Ipopt's first factorisation, CBC's
// root node): the parent ends the child at the deadline, so the time limit
// holds whatever the library does, and a crash in it costs only that answer.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "solvers/solver.hpp"

namespace vp {

// Calls `work` in a child; its return value comes back when the child finishes
// before `deadline_s` (Termination time) or an external stop; nullopt otherwise.
std::optional<std::string> run_in_child(const Termination& term, double deadline_s,
                                        const std::function<std::string()>& work);

}  // namespace vp
