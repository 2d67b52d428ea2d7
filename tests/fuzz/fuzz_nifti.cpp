// libFuzzer target (make fuzz): the NIfTI reader (nifticlib's header parse and bccvol's checks
// and sample reader) over arbitrary bytes, as .nii and as .nii.gz, intact or damaged after the
// header (nifti_input.h says how the input selects which).
#include "nifti_input.h"

#include <bccvol/io/nifti.h>
#include <bccvol/util/error.h>
#include <bccvol/util/options.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const bool once = (bcc::set_options(bcc::LibraryOptions{std::uint64_t(256) << 20}), true);
    (void)once;
    const bcc::fuzz::NiftiInput in = bcc::fuzz::nifti_input(data, size);
    try {
        bcc::read_nifti_bytes(in.bytes.data(), in.bytes.size(), in.gz);
    } catch (const bcc::Error&) {
    }
    return 0;
}
