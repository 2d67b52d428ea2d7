#pragma once
// The one zlib inflate loop: gzip data from a FILE's position on (concatenated members
// form one stream, as gzip and teem read them), handed to a sink chunk by chunk. The NRRD
// reader decodes through it and the memory-before-data check (input_file.h) counts through
// it, so both see exactly the same bytes.
#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>

namespace bcc {

enum class InflateEnd {
    Stopped,     // the sink asked for no more
    InputEnded,  // the compressed bytes ran out (a complete stream included)
    Corrupt,     // zlib refused the data (message: its reason)
    Stuck,       // input left, but zlib makes no progress: it would never end
};

struct InflateResult {
    InflateEnd end = InflateEnd::InputEnded;
    std::string message;  // zlib's reason for Corrupt
};

// `sink(bytes, n)` gets each decompressed chunk (up to 1 MiB) and returns whether it wants
// more. Throws bcc::Error only when zlib cannot start; everything else is the result.
InflateResult inflate_gzip(std::FILE* f, const std::function<bool(const unsigned char*, std::size_t)>& sink);

}  // namespace bcc
