// libFuzzer target (make fuzz): the transfer-function parser (render --tf).
#include <bccvol/render/transfer_function.h>
#include <bccvol/util/error.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const bcc::TransferFunction tf =
            bcc::parse_transfer_function(std::string(reinterpret_cast<const char*>(data), size), "<fuzz>");
        (void)tf.table(16);
        (void)tf(tf.points.front().value - 1.0);
    } catch (const bcc::Error&) {
    }
    return 0;
}
