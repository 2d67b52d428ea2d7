#pragma once
// Volumes as OpenVDB files (docs/DESIGN.md §3). OpenVDB's headers stay inside vdb_file.cpp.
//
// CC: one FloatGrid "cc", voxel (i,j,k) at box.lo + (i,j,k) h. BCC: FloatGrids "primary"
// and "secondary", voxel (i,j,k) at box.lo + 2 (i,j,k) h, the secondary shifted by h
// (h = spec.step(), the doubled-grid step). Indices span [-pad, dims-1+pad], all active.
// File metadata: bccvol:lattice, bccvol:size, bccvol:box (strings), bccvol:pad (int32),
// and every Volume::meta entry as a string.
#include <lattice/volume.h>

#include <string>

namespace bcc {

// Atomic (temporary name, then rename); values are stored bit-exactly, NaN included.
void write_vdb(const Volume& v, const std::string& path);

// A bccvol file comes back exactly as written. A foreign file (no bccvol:lattice) gives its
// first FloatGrid as a CC volume over the grid's active bounding box, with bccvol:source =
// "vdb:PATH:GRID". Every failure, a damaged file included, is a one-line bcc::Error.
Volume read_vdb(const std::string& path);

}  // namespace bcc
