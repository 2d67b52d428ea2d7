// libFuzzer target (make fuzz): FFTW wisdom as bccvol reads it (issue 17): the file's text,
// read by read_small_file, handed to FFTW's own parser with fftw(f)_import_wisdom_from_string.
// The first byte picks the precision. A parse that succeeds then plans a small transform, so
// that accepted wisdom is also used.
#include <bccvol/prefilter/real_grid.h>
#include <bccvol/util/error.h>

#include <fftw3.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1 || size > bcc::kMaxWisdomBytes) return 0;
    const bool single = data[0] & 1;
    const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
    if (bcc::import_fft_wisdom_text(single ? bcc::Precision::Single : bcc::Precision::Double, text)) {
        if (single) {
            float* x = fftwf_alloc_real(2 * 8 * 6 * 5);
            fftwf_plan p = fftwf_plan_dft_r2c_3d(5, 6, 8, x, reinterpret_cast<fftwf_complex*>(x), FFTW_ESTIMATE | FFTW_WISDOM_ONLY);
            if (p) fftwf_destroy_plan(p);
            fftwf_free(x);
            fftwf_forget_wisdom();
        } else {
            double* x = fftw_alloc_real(2 * 8 * 6 * 5);
            fftw_plan p = fftw_plan_dft_r2c_3d(5, 6, 8, x, reinterpret_cast<fftw_complex*>(x), FFTW_ESTIMATE | FFTW_WISDOM_ONLY);
            if (p) fftw_destroy_plan(p);
            fftw_free(x);
            fftw_forget_wisdom();
        }
    } else {
        fftw_forget_wisdom();
        fftwf_forget_wisdom();
    }
    return 0;
}
