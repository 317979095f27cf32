#pragma once
// VTK XML output of the raw state, for ParaView, VisIt, Houdini's and Blender's VTK readers:
// the grid as image data (.vti: cell data on a (W+2) x (H+2) image, border ring included, like
// the .npy dumps), the particles as poly data (.vtp: one vertex per live particle, every
// attribute as point data), and a .pvd series per kind, so a run opens as one time series.
// Readers that take only unstructured grids (meshio) get the same data as .vtu files instead
// (VtkFormat::Unstructured): the grid as quad cells, the particles as vertex cells.
// Binary arrays are inline base64 with a UInt64 byte-count header; every file is written to a
// temporary name and renamed, and the .pvd files are rewritten after each frame, so a reader
// never sees half a file and a stopped run leaves a valid series. The writer is a small one of
// the XML format: no Debian package writes VTK XML from C++ without pulling in VTK itself.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "slosh/result.hpp"
#include "slosh/snapshot.hpp"

namespace slosh {

enum class VtkFormat {
    ImageAndPoly,   // grid_NNNNN.vti, particles_NNNNN.vtp, grid.pvd, particles.pvd
    Unstructured,   // grid_NNNNN.vtu, particles_NNNNN.vtu, grid.pvd, particles.pvd
};

// Arrays: u, v, pressure (when the grid has a velocity field), velocity (u, v, 0), dye0 ...
// dyeN-1; cell (i, j) of the snapshot is the VTK cell (i, j), origin (-h, -h), spacing h.
Result<bool> write_vtk_grid(const std::filesystem::path& path, const GridSnapshot& s, float cell_size, VtkFormat format);
// Points (x, y, 0); arrays: id (when the snapshot has ids), velocity, acceleration (when the
// snapshot has it) as (x, y, 0) vectors, mass, fluid (Int32), density, pressure.
Result<bool> write_vtk_particles(const std::filesystem::path& path, const ParticleSnapshot& s, VtkFormat format);

// A time series in one folder: "<dir>/grid_00042.vti" ... and the .pvd files naming them with
// their times. The folder is prepared (prepare_output_dir, with `overwrite`) on the first write.
class VtkSeries {
public:
    explicit VtkSeries(std::filesystem::path dir, VtkFormat format = VtkFormat::ImageAndPoly, bool overwrite = false);
    Result<bool> add_grid(int frame, double time, const GridSnapshot& s, float cell_size);
    Result<bool> add_particles(int frame, double time, const ParticleSnapshot& s);
    const std::filesystem::path& dir() const { return dir_; }

private:
    struct Entry {
        double time;
        std::string file;
    };
    Result<bool> prepare();
    Result<bool> add(std::vector<Entry>& series, const std::string& pvd, const std::string& file, double time,
                     const std::function<Result<bool>(const std::filesystem::path&)>& write);
    std::string file_name(const char* stem, int frame, const char* ext) const;
    std::filesystem::path dir_;
    VtkFormat format_;
    bool overwrite_, prepared_ = false;
    std::vector<Entry> grid_, particles_;
};

}  // namespace slosh
