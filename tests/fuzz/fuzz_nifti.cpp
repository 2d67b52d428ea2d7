// libFuzzer target (make fuzz): the NIfTI reader (nifticlib's header parse and bccvol's checks
// and sample reader) over arbitrary bytes; gzip-compressed input is read as .nii.gz.
#include <io/nifti.h>
#include <util/error.h>
#include <util/memory_budget.h>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const bool once = (bcc::set_memory_budget(std::uint64_t(256) << 20), true);
    (void)once;
    const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
    try {
        bcc::read_nifti_bytes(data, size, gz);
    } catch (const bcc::Error&) {
    }
    return 0;
}
