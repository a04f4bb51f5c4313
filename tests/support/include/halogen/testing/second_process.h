// Determinism across processes, as the replay suite checks it (tests/replays/determinism.sh):
// a test computes its result, then runs itself again in a child process (this test binary,
// filtered to this one test) and compares the two. Another process has another address-space
// layout (ASLR), another clock and another heap, so anything that leaks addresses, time or
// allocation order into a result shows up, which two runs in one process can hide. Used by the
// determinism tests of tests/scripts, tests/gameplay and tests/sandbox. CPU only.
#pragma once

#include <string>

namespace halogen::testing {

// In the test's own process: runs the current test in a child process, with the extra
// environment variable `env` ("NAME=value", or empty) if given, and returns the `result` the
// child passed to this same call; a child that fails, or passes nothing, is a test failure
// (and "" is returned). In the child (the variable HALOGEN_SECOND_PROCESS_RESULT names the file):
// writes `result` there and returns it, so the child's comparisons hold trivially.
std::string result_of_a_second_process(const std::string& result, const std::string& env = "");

// Whether this process is the child of result_of_a_second_process.
bool in_second_process();

}  // namespace halogen::testing
