#pragma once
// Test inputs made from bytes: files written as given, gzip streams, and the message a
// reader's refusal carries. Shared by the reader tests (io, nifti, vdb guard, hostile files).
#include <bccvol/util/error.h>

#include <catch2/catch.hpp>
#include <zlib.h>

#include <fstream>
#include <functional>
#include <string>

namespace bcc::test {

inline void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
}

// What f's bcc::Error says; a marker when it throws none, so a check on the text fails.
inline std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no bcc::Error thrown)";
}

// A gzip stream (the wrapper NRRD's and NIfTI's .gz readers expect) of bytes.
inline std::string gzip(const std::string& bytes, int level = 6) {
    z_stream z{};
    REQUIRE(deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) == Z_OK);
    std::string out(deflateBound(&z, uLong(bytes.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    z.avail_in = uInt(bytes.size());
    z.next_out = reinterpret_cast<Bytef*>(&out[0]);
    z.avail_out = uInt(out.size());
    REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

}  // namespace bcc::test
