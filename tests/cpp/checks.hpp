// The check counter and report lines the C++ test programs share (raii_test, openmesh_harness).
//
//   checks::expect(condition, "what was checked");   // "ok   what" on stdout, or "FAIL what"
//   ...
//   return checks::summary();                        // end of main
//
// Header only, independent of cagecast: it counts and prints, nothing else.
#ifndef CAGECAST_TESTS_CHECKS_HPP
#define CAGECAST_TESTS_CHECKS_HPP

#include <cstdio>
#include <string>

namespace checks {

// Checks that failed so far.
inline int failures = 0;

// Records one check: prints "ok   WHAT" on stdout when it holds, otherwise "FAIL WHAT" on
// `failure_stream` (stdout keeps the lines in order; stderr sets failures apart) and counts it.
inline void expect(bool condition, const std::string& what, std::FILE* failure_stream = stdout) {
    if (condition) {
        std::printf("ok   %s\n", what.c_str());
    } else {
        std::fprintf(failure_stream, "FAIL %s\n", what.c_str());
        ++failures;
    }
}

// main's exit status once every check has run: 1 after "N check(s) failed" on stderr when any
// failed, else 0 after "all checks passed" on stdout.
inline int summary() {
    if (failures != 0) {
        std::fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    std::printf("all checks passed\n");
    return 0;
}

}  // namespace checks

#endif
