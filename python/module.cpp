// The Python module `bccvol` (docs/DESIGN.md §python): the library's volumes, kernels and
// operations for numpy, nothing reimplemented. Errors cross as Python exceptions with the
// CLI's one-line messages: bcc::UsageError as ValueError, bcc::Error as bccvol.Error.
#include "py_volume.h"

#include <bccvol_version.h>
#include <bccvol/util/error.h>

// At global scope, as pybind11 asks of PYBIND11_MODULE.
PYBIND11_MODULE(bccvol, m) {
    using namespace bcc;
    using namespace bcc::py;
    m.doc() = R"doc(
bccvol: volume data on the body-centered cubic lattice, from Python.

read/from_numpy give a Volume (cosets as numpy views), Volume.reconstruct evaluates a
kernel at world points, and resample, prefilter, prefilter_report and eval are the CLI's
commands in process. kernels() and functions() are the registries. Data errors raise
bccvol.Error, usage errors ValueError, with the CLI's messages.
)doc";
    m.attr("__version__") = BCCVOL_VERSION;
    static pyb::exception<Error> error(m, "Error");
    error.doc() = "A data error: the file, the volume or what it holds (bcc::Error); the CLI's one-line message.";
    pyb::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const UsageError& e) {  // before Error: UsageError is one
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const Error& e) {
            error(e.what());
        }
    });
    add_volume(m);
    add_operations(m);
}
