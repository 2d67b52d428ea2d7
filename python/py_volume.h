#pragma once
// What the Python module's Volume holds: the library's Volume and the name messages use for
// it (the path it was read from, or the name given to from_numpy). Shared between the
// module's files; Python owns it through a shared_ptr, so a coset array can keep it alive.
#include <bccvol/lattice/volume.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

namespace bcc::py {

namespace pyb = pybind11;

struct PyVolume {
    Volume v;
    std::string name;
};
using VolumePtr = std::shared_ptr<PyVolume>;

// The module's parts, each registering its functions and classes on m.
void add_volume(pyb::module_& m);
void add_operations(pyb::module_& m);

// Provenance of a volume written or made from Python: bccvol:version and bccvol:command
// (the interpreter's argv, as the CLI records its command line).
void stamp_provenance(Volume& v);

// "(2, 3)" for messages about array shapes.
std::string shape_string(const pyb::array& a);

}  // namespace bcc::py
