#pragma once
// One exception type for every user-facing failure: its message is the one line the CLI
// prints ("expected ..., given ..."), so library code never prints errors itself.
#include <stdexcept>
#include <string>

namespace bcc {

struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A usage error (bad flag value, wrong combination): the CLI exits with 2 instead of 1.
struct UsageError : Error {
    using Error::Error;
};

}  // namespace bcc
