#pragma once
// Volumes as OpenVDB files (docs/DESIGN.md §files). OpenVDB's headers stay inside vdb_file.cpp.
//
// CC: one FloatGrid "cc", voxel (i,j,k) at box.lo + (i,j,k) h. BCC: FloatGrids "primary"
// and "secondary", voxel (i,j,k) at box.lo + 2 (i,j,k) h, the secondary shifted by h
// (h = spec.step(), the doubled-grid step). Indices span [-pad, dims-1+pad], all active.
// File metadata: bccvol:lattice, bccvol:size, bccvol:box (strings), bccvol:pad (int32),
// and every Volume::meta entry as a string.
#include <bccvol/io/write_options.h>
#include <bccvol/lattice/volume.h>

#include <map>
#include <memory>
#include <string>

namespace bcc {

// Atomic (temporary name, then rename); values are stored bit-exactly, NaN included.
std::uint64_t write_vdb(const Volume& v, const std::string& path, const WriteOptions& o = {});

// A bccvol file comes back exactly as written. A foreign file (no bccvol:lattice) gives its
// first FloatGrid as a CC volume over the grid's active bounding box, with bccvol:source =
// "vdb:PATH:GRID". Every failure, a damaged file included, is a one-line bcc::Error: OpenVDB
// parses the file in a child process (lib/io/vdb_guard.h), so a file that crashes it cannot
// touch this process's heap.
Volume read_vdb(const std::string& path);

// A foreign grid whose active voxels fill under 1/16 of their bounding box is not a lattice
// volume and is refused, unless LibraryOptions::vdb_densify (util/options.h, the CLI's
// --densify): then the box is read densely, inactive voxels taking the tree's value.

// A VDB file parsed by OpenVDB *in this process* and validated before any dense array is
// allocated: unique grid names, the grids' active voxels counted and bounded in 64 bits
// (tiles included), against bccvol's metadata or, for a foreign grid, against the fill rule,
// and the dense size against the memory budget. OpenVDB 10.0 can corrupt the heap on a
// damaged file, so untrusted files are opened with this only in the guarded reader's child
// (and by fuzzers and tests, which want to see the crash).
class VdbFile {
public:
    VdbFile(const std::string& path, bool densify);  // throws bcc::Error
    ~VdbFile();
    VdbFile(const VdbFile&) = delete;
    VdbFile& operator=(const VdbFile&) = delete;

    const LatticeSpec& spec() const;
    const std::map<std::string, std::string>& meta() const;  // what Volume::meta gets
    // Coset c's stored samples of the stored z slices [z0, z1) (0 is the first, at -pad), x
    // fastest, into out (stored_dims x * y * (z1 - z0) floats).
    void copy_slab(int c, int z0, int z1, float* out) const;
    int first_z(int c) const;  // the voxel index of stored slice 0 (-pad in a bccvol file)

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// VdbFile into a Volume, all in this process: what the guarded reader's child does.
Volume read_vdb_unguarded(const std::string& path, bool densify);

}  // namespace bcc
