// libFuzzer target (make fuzz): the NRRD header parser and data reader over arbitrary bytes.
// Any bcc::Error is a refusal, as it should be; a crash, a leak, a hang or an allocation
// beyond -rss_limit_mb is a bug.
#include <bccvol/io/nrrd.h>
#include <bccvol/util/error.h>
#include <bccvol/util/options.h>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The budget the CLI would have under a 512 MiB limit: sizes the bytes can back but no
    // fuzzing machine should allocate are refused by the budget, not by the OOM killer.
    static const bool once = (bcc::set_options(bcc::LibraryOptions{std::uint64_t(256) << 20}), true);
    (void)once;
    try {
        bcc::read_nrrd_bytes(data, size);
    } catch (const bcc::Error&) {
    }
    return 0;
}
