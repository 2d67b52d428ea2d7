#pragma once
// How the NIfTI fuzz target turns its input into a file's bytes (tests/fuzz/nifti/README.md),
// shared with the seed test (tests/test_hostile_files.cpp). Input that is gzip already (a seed
// .nii.gz) is used as it is; otherwise the first byte selects: even, the rest is a .nii; odd,
// the bytes after the next two are gzip-compressed here and damaged as byte 1 says, at the
// fraction byte 2 / 256 of the stream (issue 17: mutations of a compressed seed almost never
// pass zlib's header checks, mutations of the plain bytes reach nifticlib and the sample reader
// through znzlib's gzip path every time).
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bcc::fuzz {

enum class GzDamage { None, Crc, Cut, Flip };

struct NiftiInput {
    std::vector<std::uint8_t> bytes;
    bool gz = false;
    GzDamage damage = GzDamage::None;
};

inline std::vector<std::uint8_t> gzip_member(const std::uint8_t* plain, std::size_t n) {
    z_stream z{};
    if (deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return {};
    std::vector<std::uint8_t> out(deflateBound(&z, uLong(n)) + 32);
    z.next_in = const_cast<Bytef*>(plain);
    z.avail_in = uInt(n);
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    const int rc = deflate(&z, Z_FINISH);
    out.resize(rc == Z_STREAM_END ? z.total_out : 0);
    deflateEnd(&z);
    return out;
}

inline NiftiInput nifti_input(const std::uint8_t* data, std::size_t size) {
    NiftiInput r;
    if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) {
        r.bytes.assign(data, data + size);
        r.gz = true;
    } else if (size >= 3 && (data[0] & 1)) {
        r.gz = true;
        r.bytes = gzip_member(data + 3, size - 3);
        if (r.bytes.size() < 18) return r;
        const std::size_t at = r.bytes.size() * data[2] / 256;
        r.damage = GzDamage(data[1] % 4);
        switch (r.damage) {
            case GzDamage::None: break;
            case GzDamage::Crc: r.bytes[r.bytes.size() - 8] ^= 0x5a; break;
            case GzDamage::Cut: r.bytes.resize(at > 10 ? at : 10); break;
            case GzDamage::Flip: r.bytes[at] ^= std::uint8_t(1 + data[1] / 4); break;
        }
    } else if (size >= 1) {
        r.bytes.assign(data + 1, data + size);
    }
    return r;
}

}  // namespace bcc::fuzz
