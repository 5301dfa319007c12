// VTK frames for ParaView (VTK XML PolyData, ASCII):
//  - DIR/vtk/disks_STEP.vtp: a point per disk at its centre (z = 0; x
//    wrapped into the periodic cell), a vertex cell each; point data radius,
//    id, velocity (3 components), omega, theta, n_bonds (intact bonds of the
//    disk, walls included). Show with the "Point Gaussian" representation,
//    scale by radius.
//  - DIR/vtk/contacts_STEP.vtp: a line per contact (World::contacts()): from
//    disk i's centre to j's (for a periodic image, i + the branch vector, so
//    the segment may leave the cell), for a wall from the centre to the
//    contact point; cell data fn, ft (N/m), m (N), bonded, i, j.
//  - DIR/vtk/disks.pvd, contacts.pvd: the collections, with each frame's time.
// STEP is the world's step index. Each file is written whole and renamed.
#pragma once

#include <filesystem>
#include <vector>

#include "cemcd/world.hpp"
#include "run_book.hpp"

namespace cemcd::cli {

// The two .vtp files of the world as it is now.
void write_vtk_frame(const std::filesystem::path& out_dir, const World& world);
// The two .pvd collections listing `frames`.
void write_vtk_collections(const std::filesystem::path& out_dir, const std::vector<VtkFrame>& frames);
// A fresh run: removes the frames and collections an earlier run left in DIR/vtk.
void remove_vtk_files(const std::filesystem::path& out_dir);

}  // namespace cemcd::cli
