#include <bccvol/io/gzip_stream.h>
#include <bccvol/util/error.h>

#include <zlib.h>

#include <memory>
#include <vector>

namespace bcc {

InflateResult inflate_gzip(std::FILE* f, const std::function<bool(const unsigned char*, std::size_t)>& sink) {
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) throw Error("cannot start gzip decompression (zlib)");
    std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, &inflateEnd);
    std::vector<unsigned char> in(1 << 18), out(1 << 20);
    bool stream_end = false;
    for (;;) {
        if (z.avail_in == 0) {
            z.avail_in = uInt(std::fread(in.data(), 1, in.size(), f));
            z.next_in = in.data();
            if (z.avail_in == 0) return {InflateEnd::InputEnded, {}};
        }
        if (stream_end) {  // the next member continues the stream
            inflateReset(&z);
            stream_end = false;
        }
        z.next_out = out.data();
        z.avail_out = uInt(out.size());
        const uInt in_before = z.avail_in;
        const int rc = inflate(&z, Z_NO_FLUSH);
        if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR)
            return {InflateEnd::Corrupt, z.msg ? z.msg : zError(rc)};
        const std::size_t n = out.size() - z.avail_out;
        if (n == 0 && z.avail_in == in_before && rc != Z_STREAM_END) return {InflateEnd::Stuck, {}};
        if (!sink(out.data(), n)) return {InflateEnd::Stopped, {}};
        if (rc == Z_STREAM_END) stream_end = true;
    }
}

}  // namespace bcc
