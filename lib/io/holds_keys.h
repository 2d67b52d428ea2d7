#pragma once
// Volume::holds as the `bccvol:*` keys of a file (docs/formats.md): the one place that
// knows the keys' names and text, for every writer and reader that stores metadata.
#include <bccvol/lattice/holds.h>

#include <map>
#include <string>

namespace bcc {

// Replaces the keys that say what a volume holds by h's: bccvol:coefficients always
// (`samples` or the kernel), then the method's keys, each only where it was recorded.
void put_holds_keys(const Holds& h, std::map<std::string, std::string>& meta);

// Removes every key put_holds_keys writes from `meta` and returns what they say. Older files
// read back: no bccvol:prefilter_method but FFT keys is the FFT prefilter, keys beside
// `samples` described nothing and are dropped, a method this version does not know is kept
// as text. Throws bcc::Error (the key, expected, found) for a number that is not one.
Holds take_holds_keys(std::map<std::string, std::string>& meta);

// The keys alone, for what shows them (info, the Python module's meta).
std::map<std::string, std::string> holds_keys(const Holds& h);

}  // namespace bcc
