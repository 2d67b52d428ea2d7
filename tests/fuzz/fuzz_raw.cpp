// libFuzzer target (make fuzz): the raw layout parser (--dims/--type/--spacing/--endian) and
// the sample decoder. Input: four option values, one a line, then the file's bytes.
#include <bccvol/io/raw.h>
#include <bccvol/util/error.h>
#include <bccvol/util/options.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const bool once = (bcc::set_options(bcc::LibraryOptions{std::uint64_t(256) << 20}), true);
    (void)once;
    const std::string in(reinterpret_cast<const char*>(data), size);
    std::string field[4];
    std::size_t at = 0;
    for (auto& f : field) {
        const std::size_t nl = in.find('\n', at);
        if (nl == std::string::npos) return 0;
        f = in.substr(at, nl - at);
        at = nl + 1;
    }
    try {
        const bcc::RawLayout l = bcc::parse_raw_layout(field[0], field[1], field[2], field[3]);
        bcc::read_raw_bytes(data + at, size - at, l);
    } catch (const bcc::Error&) {  // UsageError is one too
    }
    return 0;
}
