// libFuzzer target (make fuzz): the option parsers that take structured text: lattice sizes
// (--size for cc and bcc), world boxes (--box), cameras (--lookat), --max-memory. The first
// byte picks the parser, the rest is the option's value.
#include <bccvol/lattice/lattice.h>
#include <bccvol/render/camera.h>
#include <bccvol/util/error.h>
#include <bccvol/util/memory_budget.h>
#include <bccvol/util/options.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const bool once = (bcc::set_options(bcc::LibraryOptions{std::uint64_t(256) << 20}), true);
    (void)once;
    if (size == 0) return 0;
    const std::string s(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        switch (data[0] % 5) {
            case 0: (void)bcc::parse_lattice_size(bcc::LatticeKind::CC, s, bcc::Box{}, int(data[0] / 5 % 4)); break;
            case 1: (void)bcc::parse_lattice_size(bcc::LatticeKind::BCC, s, bcc::Box{}, int(data[0] / 5 % 4)); break;
            case 2: (void)bcc::Box::parse(s); break;
            case 3: (void)bcc::parse_lookat(s, 30.0); break;
            case 4: (void)bcc::parse_memory_size(s); break;
        }
    } catch (const bcc::Error&) {
    }
    return 0;
}
